ps1x_module(profile ps1x_common ps1x_asm nlohmann_json::nlohmann_json)
