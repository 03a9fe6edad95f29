// Write masks and source selectors per version (docs/hardware.md 6.4, 6.5): 1.1-1.3 write
// .rgba, .rgb or .a (cnd included, DXBC) and replicate only .a, or .b when writing .a alone;
// dp3 there writes .rgb or .rgba; 1.4 takes any mask and .r .g .b .a. No arbitrary swizzles.
#include <fmt/format.h>

#include "validate/context.h"

namespace ps1x::validate {

namespace {

constexpr const char* kSelectorName[] = {"", ".r", ".g", ".b", ".a"};

bool LegacyMask(uint8_t mask) {
  return mask == kMaskAll || mask == kMaskRgb || mask == kMaskA;
}

void CheckArithmetic(Checker& c, const Instruction& ins) {
  if (ins.dst && c.version < 14 && !LegacyMask(ins.dst->mask))
    c.Report(Rule::kWriteMask, Or(ins.dst->mask_loc, ins.dst->loc),
             fmt::format("expected write mask .rgba, .rgb or .a in {}, found {}", c.VersionName(),
                         MaskName(ins.dst->mask)));
  if (ins.dst && c.version < 14 && ins.op == Opcode::kDp3 && ins.dst->mask != kMaskRgb &&
      ins.dst->mask != kMaskAll && LegacyMask(ins.dst->mask))
    c.Report(Rule::kDp3Mask, Or(ins.dst->mask_loc, ins.dst->loc),
             fmt::format("expected dp3 to write .rgb or .rgba in {}, found {}", c.VersionName(),
                         MaskName(ins.dst->mask)));
  for (const Source& s : ins.srcs) {
    SourceLoc at = Or(s.selector_loc, s.loc);
    if (s.swizzle != TexSwizzle::kNone) {
      c.Report(Rule::kSelector, at,
               fmt::format("expected a replicate selector on an arithmetic source, found {}",
                           s.swizzle == TexSwizzle::kXyz ? ".xyz" : ".xyw"));
      continue;
    }
    if (c.version >= 14 || s.selector == Selector::kNone || s.selector == Selector::kA) continue;
    if (s.selector == Selector::kB) {
      if (ins.dst && ins.dst->mask != kMaskA)
        c.Report(Rule::kBlueSelector, at,
                 fmt::format("expected .b only in an instruction writing .a alone in {}, found it "
                             "with write mask {}",
                             c.VersionName(), MaskName(ins.dst->mask)));
      continue;
    }
    c.Report(Rule::kSelector, at,
             fmt::format("expected .a or .b selectors in {}, found {}", c.VersionName(),
                         kSelectorName[static_cast<int>(s.selector)]));
  }
}

void CheckTextureSources(Checker& c, const Instruction& ins) {
  bool coords = ins.op == Opcode::kTexld || ins.op == Opcode::kTexcrd;
  for (const Source& s : ins.srcs) {
    SourceLoc at = Or(s.selector_loc, s.loc);
    if (s.selector != Selector::kNone) {
      c.Report(Rule::kSelector, at,
               fmt::format("expected no replicate selector on a source of {}, found {}",
                           Info(ins.op).name, kSelectorName[static_cast<int>(s.selector)]));
    } else if (s.swizzle != TexSwizzle::kNone && !coords) {
      c.Report(Rule::kSelector, at,
               fmt::format("expected no selector on a source of {}, found {}", Info(ins.op).name,
                           s.swizzle == TexSwizzle::kXyz ? ".xyz" : ".xyw"));
    } else if (s.swizzle == TexSwizzle::kXyw && s.reg.file == RegFile::kTemp) {
      // A dependent read uses r#.xyz (section 5.2).
      c.Report(Rule::kSelector, at,
               fmt::format("expected .xyz (or nothing) on the r# source of {}, found .xyw",
                           Info(ins.op).name));
    }
  }
}

}  // namespace

void CheckMasks(Checker& c) {
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    switch (Info(ins.op).kind) {
      case OpKind::kArith: CheckArithmetic(c, ins); break;
      case OpKind::kTexture: CheckTextureSources(c, ins); break;
      case OpKind::kDef:
        if (ins.dst && ins.dst->mask != kMaskAll)
          c.Report(Rule::kWriteMask, Or(ins.dst->mask_loc, ins.dst->loc),
                   fmt::format("expected def to write the full c# (no mask), found {}",
                               MaskName(ins.dst->mask)));
        break;
      case OpKind::kPhase:
      case OpKind::kNop: break;
    }
  }
}

}  // namespace ps1x::validate
