#include "codegen/instruction_emitter.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>

#include "codegen/names.h"
#include "validate/channels.h"

namespace ps1x::codegen {

namespace {

// Bounds on the magnitudes of an operation's sources (half-steps after modifiers) -> bound on
// |N| of its exact result over Q = W^2 (glsl/ops.glsl), W = 2D; -1 where none exists.
using Bounds = std::array<int64_t, 3>;
using BoundFn = int64_t (*)(const Bounds& b, int64_t w);

// Opcode -> helper suffix (glsl/ops.glsl ps_op_* and ps_nop_*, glsl/float.glsl ps_fop_*) and
// the bound on |N|, one row per arithmetic opcode of docs/hardware.md 4, each bound read off
// the helper's formula.
struct OpRow {
  Opcode op;
  const char* helper;
  BoundFn bound;
};
constexpr OpRow kOps[] = {
    {Opcode::kAdd, "add", [](const Bounds& b, int64_t w) { return (b[0] + b[1]) * w; }},
    {Opcode::kSub, "sub", [](const Bounds& b, int64_t w) { return (b[0] + b[1]) * w; }},
    {Opcode::kMul, "mul", [](const Bounds& b, int64_t) { return b[0] * b[1]; }},
    {Opcode::kMad, "mad", [](const Bounds& b, int64_t w) { return b[0] * b[1] + b[2] * w; }},
    {Opcode::kLrp, "lrp",
     [](const Bounds& b, int64_t w) { return b[0] * b[1] + (w + b[0]) * b[2]; }},
    {Opcode::kMov, "mov", [](const Bounds& b, int64_t w) { return b[0] * w; }},
    {Opcode::kCnd, "cnd", [](const Bounds& b, int64_t w) { return std::max(b[1], b[2]) * w; }},
    {Opcode::kCmp, "cmp", [](const Bounds& b, int64_t w) { return std::max(b[1], b[2]) * w; }},
    {Opcode::kDp3, "dp3", [](const Bounds& b, int64_t) { return 3 * b[0] * b[1]; }},
    {Opcode::kDp4, "dp4", [](const Bounds& b, int64_t) { return 4 * b[0] * b[1]; }},
    // The bump matrix is not clamped (docs/arithmetic.md step 4): no bound, always wide.
    {Opcode::kBem, "bem", [](const Bounds&, int64_t) { return int64_t{-1}; }},
};

const OpRow* FindOp(Opcode op) {
  for (const OpRow& row : kOps)
    if (row.op == op) return &row;
  return nullptr;
}

const char* OpHelper(Opcode op) {
  const OpRow* row = FindOp(op);
  return row ? row->helper : nullptr;
}

// docs/arithmetic.md step 3 on magnitudes: |h| of a source after its modifiers, for any value
// a register can hold under the profile (every register holds counts inside its range).
int64_t SourceBound(uint8_t mods, const Profile& p) {
  const int64_t d = p.grid_denominator;
  int64_t b = 2 * std::max(std::abs(int64_t{p.range_min}), std::abs(int64_t{p.range_max}));
  if (mods & kModInvert) b = 2 * d + b;
  if (mods & kModBias) b = b + d;
  if (mods & kModBx2) b = 2 * (b + d);
  if (mods & kModX2) b = 2 * b;
  return b;  // negation keeps the magnitude
}

// Replicate selector -> swizzle (docs/hardware.md 6.4).
const char* Swizzle(Selector s) {
  switch (s) {
    case Selector::kNone: return "";
    case Selector::kR: return ".rrrr";
    case Selector::kG: return ".gggg";
    case Selector::kB: return ".bbbb";
    case Selector::kA: return ".aaaa";
  }
  return "";
}

const char* Bool(bool b) {
  return b ? "true" : "false";
}

std::string MaskLiteral(uint8_t mask) {
  return fmt::format("bvec4({}, {}, {}, {})", Bool(mask & kMaskR), Bool(mask & kMaskG),
                     Bool(mask & kMaskB), Bool(mask & kMaskA));
}

// The modifier arguments of ps_source / ps_fsource, in glsl/modifiers.glsl's order.
std::string ModifierArgs(uint8_t mods) {
  return fmt::format("{}, {}, {}, {}, {}", Bool(mods & kModInvert), Bool(mods & kModBias),
                     Bool(mods & kModBx2), Bool(mods & kModX2), Bool(mods & kModNegate));
}

}  // namespace

bool IsArithmeticOpcode(Opcode op) {
  return OpHelper(op) != nullptr;
}

int64_t NarrowBound(const Instruction& ins, int version, const Profile& profile) {
  const OpRow* row = FindOp(ins.op);
  if (!row || profile.IsFloat()) return -1;
  // The co-issued rgb cnd of ps.1.1-1.3 is a mov of src1 (EmitArithmeticInstruction).
  const bool cnd_src1 = validate::CndReturnsSrc1(ins, version);
  Bounds b{};
  const size_t first = cnd_src1 ? 1 : 0;
  for (size_t i = first; i < ins.srcs.size() && i - first < b.size(); ++i)
    b[i - first] = SourceBound(ins.srcs[i].mods, profile);
  const int64_t w = 2 * int64_t{profile.grid_denominator};
  const int64_t n = cnd_src1 ? b[0] * w : row->bound(b, w);
  if (n < 0) return -1;
  // round.glsl ps_nround: the numerator, plus one divisor for ps_floor_div's (q + 1) d.
  const int64_t up = ins.shift > 0 ? int64_t{1} << ins.shift : 1;
  const int64_t down = ins.shift < 0 ? int64_t{1} << -ins.shift : 1;
  return profile.rounding == Rounding::kNearest ? 2 * up * n + 2 * down * w + 4 * down * w
                                                : up * n + 2 * down * w;
}

bool UsesNarrowInts(const Instruction& ins, int version, const Profile& profile) {
  const int64_t bound = NarrowBound(ins, version, profile);
  if (bound < 0 || bound >= (int64_t{1} << 31)) return false;
  // glsl/int.glsl ps_floor_div divides by a reciprocal: exact while the quotient stays below
  // 2^20. ps_nround divides by 4 down W (nearest) or 2 down W (truncate), down >= 1.
  const int64_t divisor = (profile.rounding == Rounding::kNearest ? 4 : 2) * 2 *
                          int64_t{profile.grid_denominator} *
                          (ins.shift < 0 ? int64_t{1} << -ins.shift : 1);
  return bound / divisor < (int64_t{1} << 20);
}

// The order of docs/arithmetic.md (see instruction_emitter.h).
void EmitArithmeticInstruction(GlslWriter* w, const Instruction& ins, int version,
                               const Profile& profile) {
  const bool quantized = !profile.IsFloat();
  w->Comment(ins.text);
  w->Open("");
  const size_t n = std::min<size_t>(ins.srcs.size(), 3);
  // A co-issued rgb cnd of ps.1.1-1.3 returns src1: its condition is not read (nor bound).
  const bool cnd_src1 = validate::CndReturnsSrc1(ins, version);
  for (size_t i = cnd_src1 ? 1 : 0; i < n; ++i) {
    const Source& src = ins.srcs[i];
    // ps.1.1-1.3 cnd tests r0.a for every component (docs/hardware.md 4): replicate it.
    const bool cnd_alpha = ins.op == Opcode::kCnd && version < 14 && i == 0;
    const char* swizzle = cnd_alpha ? ".aaaa" : Swizzle(src.selector);
    if (quantized)
      w->Line("ivec4 h{} = ps_source({}{}, {});", i, RegisterName(src.reg), swizzle,
              ModifierArgs(src.mods));
    else
      w->Line("vec4 s{} = ps_fsource({}{}, {});", i, RegisterName(src.reg), swizzle,
              ModifierArgs(src.mods));
  }
  const char* helper = cnd_src1 ? "mov" : OpHelper(ins.op);
  std::string args;
  const size_t first = cnd_src1 ? 1 : 0, last = cnd_src1 ? 2 : n;
  for (size_t i = first; i < last; ++i)
    args += fmt::format("{}{}{}", i == first ? "" : ", ", quantized ? "h" : "s", i);
  if (ins.op == Opcode::kBem) args += ", " + BumpUniformName(ins.dst->reg.index) + "_value";
  const int up = ins.shift > 0 ? 1 << ins.shift : 1;
  const int down = ins.shift < 0 ? 1 << -ins.shift : 1;
  const std::string out = RegisterName(ins.dst->reg) + "_out";
  w->Line("ivec4 saturated = ivec4(0);");
  if (quantized) {
    // One 32-bit int per component where the bound allows it, limbs (ps_wide) elsewhere.
    const bool narrow = UsesNarrowInts(ins, version, profile);
    w->Line(narrow ? "ivec4 n = ps_nop_{}({});" : "ps_wide n = ps_op_{}({});", helper, args);
    w->Line("ivec4 clipped = ivec4(0);");
    w->Line("ivec4 k = ps_clamp_range(ps_saturate({}(n, {}, {}), {}, saturated), clipped);",
            narrow ? "ps_nround" : "ps_round", up, down, Bool(ins.saturate));
    w->Line("{} = ps_write_mask({}, k, {});", out, out, MaskLiteral(ins.dst->mask));
    w->Line("flags += (saturated + 2 * clipped) * ivec4({});", MaskLiteral(ins.dst->mask));
  } else {
    w->Line("vec4 v = ps_fresult(ps_fop_{}({}), {}.0, {}.0, {}, saturated);", helper, args, up,
            down, Bool(ins.saturate));
    w->Line("{} = ps_write_mask({}, v, {});", out, out, MaskLiteral(ins.dst->mask));
    w->Line("flags += saturated * ivec4({});", MaskLiteral(ins.dst->mask));
  }
  w->Close();
}

}  // namespace ps1x::codegen
