// GLSL names mirror the asm (CONTRIBUTING.md style rule 6): r0, t1, c3, v0 for the registers'
// values, ps_r0 for the sampler of a register texture, ps_c3 for a constant's uniform.
#pragma once

#include <string>

#include "asm/program.h"

namespace ps1x::codegen {

std::string RegisterName(const Register& reg);  // "r0"
std::string SamplerName(const Register& reg);   // "ps_r0"
std::string UniformName(const Register& reg);   // "ps_c3"
std::string BumpUniformName(int stage);         // "ps_bem1": bem's matrix of stage n
// Texture stages (codegen/texture_emitter.h).
std::string TexcoordName(int k);     // "tc2": the local holding TC(2) (reals)
std::string TexcoordSampler(int k);  // "ps_tc2": the float texture of TC(2)
std::string ImageSampler(int m);     // "ps_image1": stage 1's texels (gl/texel_image.h TexelStack)
// vec4 uniforms of stage m's image: "ps_image1_size" (W, H, D, faces), "_mode" (wrap, bilinear,
// type, 0), "_signed" (1 where the channel is signed).
std::string ImageUniform(int m, const char* what);
std::string BumpEnvUniform(int m);    // "ps_bumpenv1": (M00, M01, M10, M11) as floats
std::string LuminanceUniform(int m);  // "ps_lum1": (LSCALE, LOFFSET, 0, 0)
// The per-pixel state texture beside the registers: (killed, depth, has depth, 0).
inline constexpr char kStateSampler[] = "ps_state";

}  // namespace ps1x::codegen
