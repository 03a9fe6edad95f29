// Rules of single arithmetic instructions (docs/hardware.md 4, 12): 1.1-1.3 cnd tests exactly
// r0.a; 1.2/1.3 cmp may not write one of its sources; bem writes .rg, only in phase 1, once.
#include <fmt/format.h>

#include "validate/context.h"

namespace ps1x::validate {

void CheckOps(Checker& c) {
  int bem_count = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    if (ins.op == Opcode::kCnd && !c.limits.cnd_any_condition && !ins.srcs.empty()) {
      const Source& s0 = ins.srcs[0];
      bool is_r0a = s0.reg == Register{RegFile::kTemp, 0} && s0.selector == Selector::kA &&
                    s0.mods == 0 && s0.swizzle == TexSwizzle::kNone;
      if (!is_r0a)
        c.Report(Rule::kCndSource, s0.loc,
                 fmt::format("expected r0.a as the condition of cnd in {}, found {}{}{}",
                             c.VersionName(), s0.mods ? "modified " : "", Name(s0.reg),
                             s0.selector == Selector::kA      ? ".a"
                             : s0.selector == Selector::kB    ? ".b"
                             : s0.selector == Selector::kNone ? ""
                                                              : " with a selector"));
    }
    if (ins.op == Opcode::kCmp && c.version < 14 && ins.dst)
      for (const Source& s : ins.srcs)
        if (s.reg == ins.dst->reg) {
          c.Report(Rule::kCmpDest, s.loc,
                   fmt::format("expected cmp's destination {} to differ from its sources in {}, "
                               "found {} as a source",
                               Name(ins.dst->reg), c.VersionName(), Name(s.reg)));
          break;
        }
    if (ins.op != Opcode::kBem) continue;
    if (ins.dst && ins.dst->mask != (kMaskR | kMaskG))
      c.Report(Rule::kBemMask, Or(ins.dst->mask_loc, ins.dst->loc),
               fmt::format("expected bem to write .rg, found {}", MaskName(ins.dst->mask)));
    if (c.phase_of[i] != 1)
      c.Report(Rule::kBemPhase, ins.loc,
               c.phase_marker < 0
                   ? std::string("expected bem in phase 1 (before a phase marker), found a shader "
                                 "without phase (all phase 2)")
                   : std::string("expected bem in phase 1, found it after the phase marker"));
    if (++bem_count == 2)
      c.Report(Rule::kBemTwice, ins.loc, "expected at most one bem per shader, found a second");
  }
}

}  // namespace ps1x::validate
