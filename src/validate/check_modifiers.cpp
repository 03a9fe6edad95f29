// Instruction and source modifiers (docs/hardware.md 6.2, 6.3, 2.1): _x8 _d4 _d8 are 1.4 only;
// invert stands alone; negate may join one of _bias/_bx2/_x2; source _x2 is 1.4 only; modifiers
// on constants fail in 1.4 and are undefined (a warning) in 1.1-1.3; _dz/_dw belong to texld and
// texcrd. Texture-instruction sources are checked in check_texture.cpp.
#include <fmt/format.h>

#include "validate/context.h"

namespace ps1x::validate {

namespace {

std::string ShiftName(int shift) {
  return shift > 0 ? fmt::format("_x{}", 1 << shift) : fmt::format("_d{}", 1 << -shift);
}

std::string ModifierNames(uint8_t mods) {
  static constexpr std::pair<uint8_t, const char*> kNames[] = {
      {kModNegate, "-"}, {kModInvert, "1-"}, {kModBias, "_bias"}, {kModBx2, "_bx2"},
      {kModX2, "_x2"},   {kModDz, "_dz"},    {kModDw, "_dw"}};
  std::string s;
  for (const auto& [bit, name] : kNames)
    if (mods & bit) s += fmt::format("{}{}", s.empty() ? "" : " ", name);
  return s;
}

void CheckSource(Checker& c, const Instruction& ins, const Source& s) {
  SourceLoc at = Or(s.modifier_loc, s.loc);
  if (s.mods == 0) return;
  if ((s.mods & kModInvert) && s.mods != kModInvert)
    c.Report(Rule::kInvertAlone, at,
             fmt::format("expected 1-x alone, found it combined: {}", ModifierNames(s.mods)));
  int scales = ((s.mods & kModBias) != 0) + ((s.mods & kModBx2) != 0) + ((s.mods & kModX2) != 0);
  if (scales > 1)
    c.Report(Rule::kScaleConflict, at,
             fmt::format("expected at most one of _bias, _bx2, _x2, found {}",
                         ModifierNames(s.mods & (kModBias | kModBx2 | kModX2))));
  if ((s.mods & kModX2) && !c.limits.source_x2)
    c.Report(Rule::kSourceX2, at,
             fmt::format("expected _bias, _bx2, - or 1- in {}, found source modifier _x2 (ps.1.4 "
                         "only)",
                         c.VersionName()));
  if (s.mods & (kModDz | kModDw))
    c.Report(Rule::kDivideModifier, at,
             fmt::format("expected _dz/_dw only on a ps.1.4 texld or texcrd source, found {} on {}",
                         ModifierNames(s.mods & (kModDz | kModDw)), Info(ins.op).name));
  if (s.reg.file == RegFile::kConst) {
    if (c.version >= 14)
      c.Report(Rule::kConstModifier14, at,
               fmt::format("expected no source modifier on {} in ps.1.4, found {}", Name(s.reg),
                           ModifierNames(s.mods)));
    else
      c.Report(Rule::kConstModifier, at,
               fmt::format("expected no source modifier on {} (undefined in {}), found {}",
                           Name(s.reg), c.VersionName(), ModifierNames(s.mods)));
  }
}

}  // namespace

void CheckModifiers(Checker& c) {
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    OpKind kind = Info(ins.op).kind;
    SourceLoc at = Or(ins.modifier_loc, ins.loc);
    if (kind == OpKind::kArith) {
      if (ins.shift < c.limits.min_shift || ins.shift > c.limits.max_shift)
        c.Report(Rule::kInstructionModifier, at,
                 fmt::format("expected {} in {}, found {}",
                             c.version >= 14 ? "_x2 _x4 _x8 _d2 _d4 _d8 _sat" : "_x2 _x4 _d2 _sat",
                             c.VersionName(), ShiftName(ins.shift)));
      for (const Source& s : ins.srcs) CheckSource(c, ins, s);
    } else if (kind != OpKind::kTexture && (ins.shift != 0 || ins.saturate)) {
      c.Report(Rule::kInstructionModifier, at,
               fmt::format("expected no instruction modifier on {}, found {}", Info(ins.op).name,
                           ins.shift != 0 ? ShiftName(ins.shift) : "_sat"));
    }
  }
}

}  // namespace ps1x::validate
