// One arithmetic instruction as GLSL, shared by the per-stage and fused emitters so that both
// engines run the same statements (bit-identical registers).
#pragma once

#include <cstdint>

#include "asm/program.h"
#include "codegen/glsl_writer.h"
#include "profile/profile.h"

namespace ps1x::codegen {

bool IsArithmeticOpcode(Opcode op);

// A bound, for every value the profile's registers can hold, on the largest magnitude the
// instruction's exact numerator and its rounding numerator reach in glsl/ops.glsl and
// round.glsl; -1 where there is none (bem, the float profile). Below 2^31 the instruction runs
// on one 32-bit int per component (ps_nop_*, ps_nround) instead of limbs (ps_wide): the same
// integers, fewer operations.
int64_t NarrowBound(const Instruction& ins, int version, const Profile& profile);
bool UsesNarrowInts(const Instruction& ins, int version, const Profile& profile);

// Emits, as one block, the instruction's sources (docs/arithmetic.md steps 2-3), operation (4),
// shift and rounding (5-6), _sat and range clamp (7-8), and the write mask (9) into the local
// `<dst>_out` (vec4), adding saturated + 2 clipped of the written channels to the local ivec4
// `flags`. Sources are read from locals named after the registers (ivec4 counts, vec4 reals
// under `float`); bem reads `<BumpUniformName(n)>_value`.
void EmitArithmeticInstruction(GlslWriter* w, const Instruction& ins, int version,
                               const Profile& profile);

}  // namespace ps1x::codegen
