// The multipass engine's per-stage programs (issue 4): one fragment shader per arithmetic stage
// (one instruction or a co-issued pair), written on the glsl/ helpers in docs/arithmetic.md
// order, reading the register textures it needs and writing the registers it changes.
#pragma once

#include <string>
#include <vector>

#include "asm/program.h"
#include "profile/profile.h"
#include "validate/plan.h"

namespace ps1x::codegen {

// What the engine binds for a stage's program.
struct StageInterface {
  // Register textures read, sampler SamplerName(reg): the sources, plus every written
  // register whose unwritten channels must be kept. Values are counts (reals under `float`).
  std::vector<Register> textures;
  // Constants read: uniform vec4 UniformName(c#) holding the constant's counts (reals under
  // `float`), already clamped and quantized by the caller (docs/arithmetic.md "Inputs").
  std::vector<Register> constants;
  // bem: uniform vec4 BumpUniformName(n) with (m00, m01, m10, m11) as grid counts (reals under
  // `float`) for stage n = the destination register number.
  std::vector<int> bump_stages;
  // gl_FragData[i] is outputs[i]'s new value, every channel (unwritten ones copied).
  std::vector<Register> outputs;
  // gl_FragData[flags_output]: per channel, 1 saturated + 2 clipped, for written channels.
  int flags_output = -1;
};

struct StageShader {
  std::string fragment;  // complete text, FragmentPrelude(profile) included
  StageInterface io;
};

// Expects a validated program and a stage of its plan. false and a reason for a stage it
// cannot emit (texture stages are not emitted yet).
bool EmitArithmeticStage(const Program& program, const Stage& stage, const Profile& profile,
                         StageShader* out, std::string* why);

}  // namespace ps1x::codegen
