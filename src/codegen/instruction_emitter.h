// One arithmetic instruction as GLSL, shared by the per-stage and fused emitters so that both
// engines run the same statements (issue 4: bit-identical registers).
#pragma once

#include "asm/program.h"
#include "codegen/glsl_writer.h"
#include "profile/profile.h"

namespace ps1x::codegen {

bool IsArithmeticOpcode(Opcode op);

// Emits, as one block, the instruction's sources (docs/arithmetic.md steps 2-3), operation (4),
// shift and rounding (5-6), _sat and range clamp (7-8), and the write mask (9) into the local
// `<dst>_out` (vec4), adding saturated + 2 clipped of the written channels to the local ivec4
// `flags`. Sources are read from locals named after the registers (ivec4 counts, vec4 reals
// under `float`); bem reads `<BumpUniformName(n)>_value`.
void EmitArithmeticInstruction(GlslWriter* w, const Instruction& ins, int version,
                               const Profile& profile);

}  // namespace ps1x::codegen
