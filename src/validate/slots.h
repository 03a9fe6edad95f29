// Instruction counting (docs/hardware.md section 3): shared by the slot checks and the
// staging report.
#pragma once

#include <vector>

#include "validate/context.h"
#include "validate/validate.h"

namespace ps1x::validate {

struct InstructionCost {
  int arith = 0;
  int texture = 0;
};

// Slots of instruction i: a co-issued second half is free, cmp/dp4 cost 2 in 1.2/1.3, bem 2,
// texbeml 1 texture + 1 arithmetic; def, phase and nop cost nothing.
InstructionCost CostOf(const Checker& c, size_t i);

// One row per phase present (1.4 with a marker: phases 1 and 2; otherwise phase 2 alone).
std::vector<PhaseSlots> CountSlots(const Checker& c);

}  // namespace ps1x::validate
