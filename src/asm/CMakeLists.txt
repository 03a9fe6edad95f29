ps1x_module(asm ps1x_common)
