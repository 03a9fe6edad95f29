# The run contract (`ps1x run` flags -> ShaderInputs) as a library: the CLI and golden cases use it.
ps1x_module(run ps1x_image ps1x_common CLI11::CLI11 fmt::fmt glm::glm)
