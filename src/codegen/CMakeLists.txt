# GLSL emitters: per-stage programs from the Plan, built on the glsl/ helpers.
ps1x_module(codegen ps1x_gl ps1x_validate ps1x_asm ps1x_profile fmt::fmt)
