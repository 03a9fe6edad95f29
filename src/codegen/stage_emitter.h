// The multipass engine's per-stage programs: one fragment shader per stage (one
// instruction, a co-issued pair, or one texture instruction), written on the glsl/ helpers in
// docs/arithmetic.md order, reading the register textures it needs and writing the registers
// it changes.
#pragma once

#include <string>
#include <vector>

#include "asm/program.h"
#include "codegen/glsl_writer.h"
#include "codegen/texture_emitter.h"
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
  // Texture stages (codegen/texture_emitter.h names): TC(k) float textures TexcoordSampler(k);
  // stage images ImageSampler(m) with ImageUniform(m, "size" / "mode" / "signed"); texbem
  // matrices BumpEnvUniform(m) and texbeml LuminanceUniform(m) as floats.
  std::vector<int> texcoords;
  std::vector<int> images;
  std::vector<int> bumpenv;
  std::vector<int> luminance;
  // gl_FragData[i] is outputs[i]'s new value, every channel (unwritten ones copied).
  std::vector<Register> outputs;
  // gl_FragData[flags_output]: per channel, 1 saturated + 2 clipped, for written channels;
  // -1 when statistics were not asked for (docs/design.md decision 10).
  int flags_output = -1;
  // texkill / depth stages: the state texture kStateSampler (killed, depth, has depth, 0) is
  // read, and its new value is gl_FragData[state_output]; -1 when the stage does not touch it.
  int state_output = -1;
};

struct StageShader {
  std::string fragment;  // complete text, FragmentPrelude(profile) included
  StageInterface io;
};

// Expects a validated program and a stage of its plan (arithmetic or texture). false and a
// reason for an instruction it cannot emit.
// `keys` (optional): the sampler state baked into texture stages (texture_emitter.h).
// `statistics` false: no flags output, only the registers (and the state) the stage writes.
bool EmitStage(const Program& program, const Stage& stage, const Profile& profile, StageShader* out,
               std::string* why, const SamplerKeys* keys = nullptr, bool statistics = true);

// Shared with the fused emitter: the uniform declarations of `io`'s inputs (registers,
// constants, bem, TC, images, texbem, state), and main()'s first statements reading them into
// locals named after them (codegen/names.h).
void DeclareInputs(GlslWriter* w, const StageInterface& io);
void ReadInputs(GlslWriter* w, const StageInterface& io, const Profile& profile);

}  // namespace ps1x::codegen
