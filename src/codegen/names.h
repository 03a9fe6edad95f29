// GLSL names mirror the asm (style.md rule 6): r0, t1, c3, v0 for the registers' values,
// ps_r0 for the sampler of a register texture, ps_c3 for a constant's uniform.
#pragma once

#include <string>

#include "asm/program.h"

namespace ps1x::codegen {

std::string RegisterName(const Register& reg);  // "r0"
std::string SamplerName(const Register& reg);   // "ps_r0"
std::string UniformName(const Register& reg);   // "ps_c3"
std::string BumpUniformName(int stage);         // "ps_bem1": bem's matrix of stage n

}  // namespace ps1x::codegen
