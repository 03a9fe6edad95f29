#include "codegen/instruction_emitter.h"

#include <fmt/format.h>

#include <algorithm>

#include "codegen/names.h"

namespace ps1x::codegen {

namespace {

// Opcode -> helper suffix (glsl/ops.glsl ps_op_*, glsl/float.glsl ps_fop_*), one row per
// arithmetic opcode of ps1x-reference.md 4.
struct OpRow {
  Opcode op;
  const char* helper;
};
constexpr OpRow kOps[] = {
    {Opcode::kAdd, "add"}, {Opcode::kSub, "sub"}, {Opcode::kMul, "mul"}, {Opcode::kMad, "mad"},
    {Opcode::kLrp, "lrp"}, {Opcode::kMov, "mov"}, {Opcode::kCnd, "cnd"}, {Opcode::kCmp, "cmp"},
    {Opcode::kDp3, "dp3"}, {Opcode::kDp4, "dp4"}, {Opcode::kBem, "bem"},
};

const char* OpHelper(Opcode op) {
  for (const OpRow& row : kOps)
    if (row.op == op) return row.helper;
  return nullptr;
}

// Replicate selector -> swizzle (ps1x-reference.md 6.4).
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

// The order of docs/arithmetic.md (see instruction_emitter.h).
void EmitArithmeticInstruction(GlslWriter* w, const Instruction& ins, int version,
                               const Profile& profile) {
  const bool quantized = !profile.IsFloat();
  w->Comment(ins.text);
  w->Open("");
  const size_t n = std::min<size_t>(ins.srcs.size(), 3);
  for (size_t i = 0; i < n; ++i) {
    const Source& src = ins.srcs[i];
    // ps.1.1-1.3 cnd tests r0.a for every component (ps1x-reference.md 4): replicate it.
    const bool cnd_alpha = ins.op == Opcode::kCnd && version < 14 && i == 0;
    const char* swizzle = cnd_alpha ? ".aaaa" : Swizzle(src.selector);
    if (quantized)
      w->Line("ivec4 h{} = ps_source({}{}, {});", i, RegisterName(src.reg), swizzle,
              ModifierArgs(src.mods));
    else
      w->Line("vec4 s{} = ps_fsource({}{}, {});", i, RegisterName(src.reg), swizzle,
              ModifierArgs(src.mods));
  }
  // ps1x-reference.md 11.1: a co-issued rgb cnd of ps.1.1-1.3 returns src1 whatever the
  // condition (the reference's choice, docs/arithmetic.md "Values the spec leaves undefined").
  const bool cnd_src1 =
      ins.op == Opcode::kCnd && version < 14 && ins.coissue && ins.dst->mask != kMaskA;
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
    w->Line("ps_wide n = ps_op_{}({});", helper, args);
    w->Line("ivec4 clipped = ivec4(0);");
    w->Line("ivec4 k = ps_clamp_range(ps_saturate(ps_round(n, {}, {}), {}, saturated), clipped);",
            up, down, Bool(ins.saturate));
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
