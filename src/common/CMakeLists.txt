ps1x_module(common fmt::fmt glm::glm)
