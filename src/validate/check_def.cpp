// def values (docs/hardware.md 2.1, 4): D3D documents [-1,1]; real hardware clamps larger
// values (WINE-T9), so anything outside is a warning that says what the shader will see.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "validate/context.h"

namespace ps1x::validate {

void CheckDefs(Checker& c) {
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    if (ins.op != Opcode::kDef) continue;
    for (size_t k = 0; k < 4; ++k) {
      float v = ins.def_values[k];
      if (v >= -1.0f && v <= 1.0f) continue;
      float clamped = std::isnan(v) ? 0.0f : std::clamp(v, -1.0f, 1.0f);
      c.Report(Rule::kDefRange, Or(ins.def_locs[k], ins.loc),
               fmt::format("expected a value in [-1, 1], found {}; clamped to {}", v, clamped));
    }
  }
}

}  // namespace ps1x::validate
