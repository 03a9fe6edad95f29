// Slot limits (docs/hardware.md 1 and 3): 8 arithmetic and 4 texture slots in 1.1-1.3, 8 and 6
// per phase in 1.4; at most 3 cmp and 4 dp4 in 1.2/1.3 (D9-cmp, D9-dp4).
#include <fmt/format.h>

#include "validate/slots.h"

namespace ps1x::validate {

InstructionCost CostOf(const Checker& c, size_t i) {
  const Instruction& ins = c.At(i);
  InstructionCost cost;
  switch (Info(ins.op).kind) {
    case OpKind::kArith:
      if (c.IsSecondHalf(i)) break;
      cost.arith = ins.op == Opcode::kCmp   ? c.limits.cmp_cost
                   : ins.op == Opcode::kDp4 ? c.limits.dp4_cost
                   : ins.op == Opcode::kBem ? 2
                                            : 1;
      break;
    case OpKind::kTexture:
      cost.texture = 1;
      if (ins.op == Opcode::kTexbeml) cost.arith = 1;
      break;
    case OpKind::kDef:
    case OpKind::kPhase:
    case OpKind::kNop: break;
  }
  return cost;
}

std::vector<PhaseSlots> CountSlots(const Checker& c) {
  std::vector<PhaseSlots> rows;
  if (c.phase_marker >= 0)
    rows.push_back({1, {0, c.limits.arith_slots}, {0, c.limits.texture_slots}});
  rows.push_back({2, {0, c.limits.arith_slots}, {0, c.limits.texture_slots}});
  for (size_t i = 0; i < c.size(); ++i) {
    InstructionCost cost = CostOf(c, i);
    PhaseSlots& row = rows[c.phase_of[i] == 1 ? 0 : rows.size() - 1];
    row.arith.used += cost.arith;
    row.texture.used += cost.texture;
  }
  return rows;
}

void CheckSlots(Checker& c) {
  int arith[3] = {0, 0, 0}, texture[3] = {0, 0, 0};
  bool arith_reported[3] = {false, false, false}, texture_reported[3] = {false, false, false};
  int cmp = 0, dp4 = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    int ph = c.phase_of[i];
    InstructionCost cost = CostOf(c, i);
    arith[ph] += cost.arith;
    texture[ph] += cost.texture;
    std::string where = c.version >= 14 ? fmt::format(" in phase {}", ph) : "";
    if (arith[ph] > c.limits.arith_slots && !arith_reported[ph]) {
      arith_reported[ph] = true;
      c.Report(
          Rule::kArithSlots, ins.loc,
          fmt::format("expected at most {} arithmetic slots{} in {}, found {} with this {}",
                      c.limits.arith_slots, where, c.VersionName(), arith[ph], Info(ins.op).name));
    }
    if (texture[ph] > c.limits.texture_slots && !texture_reported[ph]) {
      texture_reported[ph] = true;
      c.Report(Rule::kTextureSlots, ins.loc,
               fmt::format("expected at most {} texture slots{} in {}, found {} with this {}",
                           c.limits.texture_slots, where, c.VersionName(), texture[ph],
                           Info(ins.op).name));
    }
    if (ins.op == Opcode::kCmp && c.limits.max_cmp > 0 && ++cmp == c.limits.max_cmp + 1)
      c.Report(Rule::kCmpCount, ins.loc,
               fmt::format("expected at most {} cmp in {}, found a {}th", c.limits.max_cmp,
                           c.VersionName(), cmp));
    if (ins.op == Opcode::kDp4 && c.limits.max_dp4 > 0 && ++dp4 == c.limits.max_dp4 + 1)
      c.Report(Rule::kDp4Count, ins.loc,
               fmt::format("expected at most {} dp4 in {}, found a {}th", c.limits.max_dp4,
                           c.VersionName(), dp4));
  }
}

}  // namespace ps1x::validate
