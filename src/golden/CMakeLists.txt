ps1x_module(golden ps1x_run ps1x_scene ps1x_engine ps1x_image ps1x_reference ps1x_validate ps1x_profile
  ps1x_asm ps1x_common OpenImageIO::OpenImageIO fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11)
