// Texture instructions as GLSL (issue 4: texture stages are passes too), shared by the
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

namespace ps1x::codegen {

// What one instruction reads, for binding (design.md decision 4: only what is used).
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
struct SamplerKey {
  bool wrap = false;
  bool linear = false;
  int type = 0;  // 0 = 2D, 1 = cube, 2 = volume (glsl/sampling.glsl ps_sample)
};
using SamplerKeys = std::array<SamplerKey, 6>;

bool IsTextureOpcode(Opcode op);

// Whether the instruction writes a register that a stage image shows (the reference's rule:
// arithmetic and texture instructions with a destination, except texkill and the depth ops).
bool WritesRegister(const Instruction& ins);
// The channels it writes: the mask for arithmetic and ps.1.4; all for ps.1.1-1.3 texture ops.
uint8_t WrittenMask(const Instruction& ins, int version);

// Adds what instruction `index` reads to `io` (no duplicates).
void CollectInstructionIo(const Program& program, int index, InstructionIo* io);

// Emits instruction `index` (a texture instruction) as one block: reads the locals named in
// its InstructionIo, writes `<dst>_out` (vec4) through its mask, adds 2 per clipped written
// channel to the local ivec4 `flags`, and updates the local vec4 `state` (x killed, y depth,
// z has depth).
void EmitTextureInstruction(GlslWriter* w, const Program& program, int index,
                            const Profile& profile, const SamplerKeys* keys = nullptr);

}  // namespace ps1x::codegen
