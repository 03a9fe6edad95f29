// The ps.1.x instruction set as one table (CONTRIBUTING.md style rule 3): one row per opcode, in
// the order of docs/hardware.md sections 4 and 5. Versions are written as 10*major+minor digits: 11
// = ps.1.1.
#pragma once

#include <optional>
#include <string_view>

namespace ps1x {

enum class OpKind {
  kArith,    // arithmetic instruction: counts an arithmetic slot (section 4)
  kTexture,  // texture-addressing instruction: counts a texture slot (section 5)
  kDef,      // def c#, f0, f1, f2, f3: zero slots
  kPhase,    // ps.1.4 phase marker: zero slots
  kNop,      // nop: zero slots
};

// What an instruction does with its destination: the one statement of "writes a register",
// "kills" and "is a depth op" that the validator, the planner and every engine ask.
enum class OpEffect {
  kRegister,  // writes its destination register (a stage image shows it)
  kKill,      // texkill: tests its register or coordinate and may discard the pixel
  kDepth,     // texdepth / texm3x2depth: writes the pixel's depth, not a register
  kNone,      // def, phase, nop
};

// clang-format off
// X(enum, mnemonic, kind, sources, has_dst, min_version, max_version, effect)
// `sources` counts register operands after the destination (def's four floats are not sources).
#define PS1X_OPCODES(X)                                                                           \
  /* section 4: arithmetic */                                                                     \
  X(kAdd, "add", kArith, 2, true, 11, 14, kRegister)                                              \
  X(kSub, "sub", kArith, 2, true, 11, 14, kRegister)                                              \
  X(kMul, "mul", kArith, 2, true, 11, 14, kRegister)                                              \
  X(kMad, "mad", kArith, 3, true, 11, 14, kRegister)                                              \
  X(kLrp, "lrp", kArith, 3, true, 11, 14, kRegister)                                              \
  X(kMov, "mov", kArith, 1, true, 11, 14, kRegister)                                              \
  X(kCnd, "cnd", kArith, 3, true, 11, 14, kRegister)                                              \
  X(kCmp, "cmp", kArith, 3, true, 12, 14, kRegister)                                              \
  X(kDp3, "dp3", kArith, 2, true, 11, 14, kRegister)                                              \
  X(kDp4, "dp4", kArith, 2, true, 12, 14, kRegister)                                              \
  X(kBem, "bem", kArith, 2, true, 14, 14, kRegister)                                              \
  X(kNop, "nop", kNop, 0, false, 11, 14, kNone)                                                   \
  X(kDef, "def", kDef, 0, true, 11, 14, kNone)                                                    \
  X(kPhase, "phase", kPhase, 0, false, 14, 14, kNone)                                             \
  /* section 5.1: ps.1.1-1.3 texture addressing */                                                \
  X(kTex, "tex", kTexture, 0, true, 11, 13, kRegister)                                            \
  X(kTexcoord, "texcoord", kTexture, 0, true, 11, 13, kRegister)                                  \
  X(kTexkill, "texkill", kTexture, 0, true, 11, 14, kKill)                                        \
  X(kTexbem, "texbem", kTexture, 1, true, 11, 13, kRegister)                                      \
  X(kTexbeml, "texbeml", kTexture, 1, true, 11, 13, kRegister)                                    \
  X(kTexreg2ar, "texreg2ar", kTexture, 1, true, 11, 13, kRegister)                                \
  X(kTexreg2gb, "texreg2gb", kTexture, 1, true, 11, 13, kRegister)                                \
  X(kTexreg2rgb, "texreg2rgb", kTexture, 1, true, 12, 13, kRegister)                              \
  X(kTexm3x2pad, "texm3x2pad", kTexture, 1, true, 11, 13, kRegister)                              \
  X(kTexm3x2tex, "texm3x2tex", kTexture, 1, true, 11, 13, kRegister)                              \
  X(kTexm3x2depth, "texm3x2depth", kTexture, 1, true, 13, 13, kDepth)                             \
  X(kTexm3x3pad, "texm3x3pad", kTexture, 1, true, 11, 13, kRegister)                              \
  X(kTexm3x3tex, "texm3x3tex", kTexture, 1, true, 11, 13, kRegister)                              \
  X(kTexm3x3, "texm3x3", kTexture, 1, true, 12, 13, kRegister)                                    \
  X(kTexm3x3spec, "texm3x3spec", kTexture, 2, true, 11, 13, kRegister)                            \
  X(kTexm3x3vspec, "texm3x3vspec", kTexture, 1, true, 11, 13, kRegister)                          \
  X(kTexdp3, "texdp3", kTexture, 1, true, 12, 13, kRegister)                                      \
  X(kTexdp3tex, "texdp3tex", kTexture, 1, true, 12, 13, kRegister)                                \
  /* section 5.2: ps.1.4 texture instructions (texkill above serves both) */                      \
  X(kTexld, "texld", kTexture, 1, true, 14, 14, kRegister)                                        \
  X(kTexcrd, "texcrd", kTexture, 1, true, 14, 14, kRegister)                                      \
  X(kTexdepth, "texdepth", kTexture, 0, true, 14, 14, kDepth)
// clang-format on

enum class Opcode {
#define PS1X_OPCODE_ENUM(e, name, kind, nsrc, dst, vmin, vmax, effect) e,
  PS1X_OPCODES(PS1X_OPCODE_ENUM)
#undef PS1X_OPCODE_ENUM
};

struct OpcodeInfo {
  Opcode op;
  std::string_view name;
  OpKind kind;
  int num_sources;
  bool has_dst;
  int min_version;
  int max_version;
  OpEffect effect;
};

const OpcodeInfo& Info(Opcode op);
inline bool IsKillOp(Opcode op) {
  return Info(op).effect == OpEffect::kKill;
}
inline bool IsDepthOp(Opcode op) {
  return Info(op).effect == OpEffect::kDepth;
}
// Case-insensitive lookup of a mnemonic; nullopt when unknown.
std::optional<Opcode> LookupOpcode(std::string_view mnemonic);
// All rows, in table order.
const OpcodeInfo* OpcodeTable(int* count);

}  // namespace ps1x
