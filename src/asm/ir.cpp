#include "asm/program.h"

namespace ps1x {

namespace {
bool SameSource(const Source& a, const Source& b) {
  return a.reg == b.reg && a.mods == b.mods && a.selector == b.selector && a.swizzle == b.swizzle;
}
bool SameInstruction(const Instruction& a, const Instruction& b) {
  if (a.op != b.op || a.coissue != b.coissue || a.shift != b.shift || a.saturate != b.saturate)
    return false;
  if (a.dst.has_value() != b.dst.has_value()) return false;
  if (a.dst && (a.dst->reg != b.dst->reg || a.dst->mask != b.dst->mask)) return false;
  if (a.srcs.size() != b.srcs.size()) return false;
  for (size_t i = 0; i < a.srcs.size(); ++i)
    if (!SameSource(a.srcs[i], b.srcs[i])) return false;
  return a.op != Opcode::kDef || a.def_values == b.def_values;
}
}  // namespace

size_t PhaseBoundary(const Program& p) {
  for (size_t i = 0; i < p.instructions.size(); ++i)
    if (p.instructions[i].op == Opcode::kPhase) return i;
  return p.instructions.size();
}

bool WritesRegister(const Instruction& ins) {
  return ins.dst && Info(ins.op).effect == OpEffect::kRegister;
}

uint8_t WrittenMask(const Instruction& ins, int version) {
  if (!WritesRegister(ins)) return 0;
  return version >= 14 || Info(ins.op).kind == OpKind::kArith ? ins.dst->mask
                                                              : static_cast<uint8_t>(kMaskAll);
}

bool SameIr(const Program& a, const Program& b) {
  if (!(a.version == b.version) || a.instructions.size() != b.instructions.size()) return false;
  for (size_t i = 0; i < a.instructions.size(); ++i)
    if (!SameInstruction(a.instructions[i], b.instructions[i])) return false;
  return true;
}

}  // namespace ps1x
