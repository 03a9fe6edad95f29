ps1x_module(validate ps1x_common ps1x_asm ps1x_profile)
