// Texture instructions as GLSL (texture stages are passes too), shared by the
// per-stage and fused emitters. Each opcode is emitted as the statements of
// src/reference/interpreter.cpp RunTexture in the same order, on the glsl/ helpers
// (texture_ops.glsl, sampling.glsl), so that every float operation is the reference's.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "asm/program.h"
#include "codegen/glsl_writer.h"
#include "profile/profile.h"
#include "reference/execution_plan.h"

namespace ps1x::codegen {

// What one instruction reads, for binding (docs/design.md decision 4: only what is used).
struct InstructionIo {
  std::vector<Register> registers;  // register values read: locals RegisterName(reg)
  std::vector<Register> constants;  // constants read: locals RegisterName(c#)
  std::vector<int> texcoords;       // TC(k): locals TexcoordName(k) (vec4 reals)
  std::vector<int> images;          // stage images sampled (ImageSampler(m) and its uniforms)
  std::vector<int> bumpenv;         // texbem/texbeml: BumpEnvUniform(m)
  std::vector<int> luminance;       // texbeml: LuminanceUniform(m)
  std::vector<int> bem;             // arithmetic bem: BumpUniformName(n)
  bool state = false;               // reads and writes the local `state` (kill, depth)
};

// A stage's sampler state written into the program text as the `mode` of ps_sample, so that
// the compiler drops the paths this state does not take (bilinear, cube, volume: most of a
// texture stage's code, and of its JIT time on llvmpipe). Part of the program's text, hence of
// its cache key. Without keys the program reads ImageUniform(m, "mode").
// `projected` (D3DTTFF_PROJECTED, reference/execution_plan.h StageInputs) is baked in the same
// way: `tex` divides its coordinate in the text.
struct SamplerKey {
  bool wrap = false;
  bool linear = false;
  int type = 0;       // 0 = 2D, 1 = cube, 2 = volume (glsl/sampling.glsl ps_sample)
  int projected = 0;  // 0, or the coordinate count whose last one divides the others
};
using SamplerKeys = std::array<SamplerKey, 6>;

// ps_sample's texture type number.
int SamplerType(TextureType type);
// The key of one resolved stage.
SamplerKey KeyOf(const StageInputs& stage);

bool IsTextureOpcode(Opcode op);

// Adds what instruction `index` reads to `io` (no duplicates).
void CollectInstructionIo(const Program& program, int index, InstructionIo* io);

// Emits instruction `index` (a texture instruction) as one block: reads the locals named in
// its InstructionIo, writes `<dst>_out` (vec4) through its mask, adds 2 per clipped written
// channel to the local ivec4 `flags`, and updates the local vec4 `state` (x killed, y depth,
// z has depth).
void EmitTextureInstruction(GlslWriter* w, const Program& program, int index,
                            const Profile& profile, const SamplerKeys* keys = nullptr);

}  // namespace ps1x::codegen
