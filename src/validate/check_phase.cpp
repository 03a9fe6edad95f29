// ps.1.4 rules (docs/hardware.md 2.2, 2.4, 2.5, 5.2, 12): v# in phase 2 only; arithmetic never
// touches t#; texld from r# is a phase-2 dependent read; _dz at most twice and only on such a
// source, _dw only on a t#.xyw source; one of .xyz/.xyw per t#; texdepth on r5, after the
// phase marker; a texture instruction's r# destination once per phase (ATI_fs, assumed).
#include <fmt/format.h>

#include <array>

#include "validate/context.h"

namespace ps1x::validate {

namespace {

void CheckCoordinates(Checker& c, size_t i, std::array<int, 8>& selection, int& dz_count) {
  const Instruction& ins = c.At(i);
  for (const Source& s : ins.srcs) {
    SourceLoc mod_at = Or(s.modifier_loc, s.loc);
    if (s.reg.file == RegFile::kTemp && ins.op == Opcode::kTexld && c.phase_of[i] == 1 &&
        c.phase_marker >= 0)
      c.Report(Rule::kDependentPhase, s.loc,
               fmt::format("expected a t# source for texld in phase 1, found {} (dependent reads "
                           "are phase 2 only)",
                           Name(s.reg)));
    if (s.mods & kModDz) {
      if (++dz_count == 3)
        c.Report(Rule::kDzCount, mod_at,
                 "expected _dz/_db at most twice per shader, found a third");
      if (ins.op != Opcode::kTexld || s.reg.file != RegFile::kTemp)
        c.Report(Rule::kDivideSource, mod_at,
                 fmt::format("expected _dz only on the r# source of texld, found it on {} of {}",
                             Name(s.reg), Info(ins.op).name));
    }
    if (s.mods & kModDw) {
      if (s.reg.file != RegFile::kTexture || s.swizzle != TexSwizzle::kXyw)
        c.Report(Rule::kDivideSource, mod_at,
                 fmt::format("expected _dw only on a t#.xyw source, found {}{}", Name(s.reg),
                             s.swizzle == TexSwizzle::kXyw   ? ".xyw"
                             : s.swizzle == TexSwizzle::kXyz ? ".xyz"
                                                             : ""));
    }
    if (s.reg.file != RegFile::kTexture || s.reg.index < 0 || s.reg.index >= 8) continue;
    int sel = s.swizzle == TexSwizzle::kXyw ? 2 : 1;  // none means .xyz (section 5.2)
    int& seen = selection[static_cast<size_t>(s.reg.index)];
    if (seen == 0) {
      seen = sel;
    } else if (seen != sel) {
      c.Report(Rule::kCoordSelection, Or(s.selector_loc, s.loc),
               fmt::format("expected {} read as {} as before, found {}", Name(s.reg),
                           seen == 2 ? ".xyw" : ".xyz", sel == 2 ? ".xyw" : ".xyz"));
    }
  }
}

}  // namespace

void CheckPhase(Checker& c) {
  if (c.version < 14) return;
  std::array<int, 8> selection{};  // per t#: 0 unseen, 1 .xyz, 2 .xyw
  int dz_count = 0;
  std::array<std::array<bool, 8>, 3> texture_dest{};  // [phase][r#]
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    OpKind kind = Info(ins.op).kind;
    int phase = c.phase_of[i];
    if (kind == OpKind::kArith) {
      if (ins.dst && ins.dst->reg.file == RegFile::kTexture)
        c.Report(Rule::kArithTexture14, ins.dst->loc,
                 fmt::format("expected an r# destination in ps.1.4 arithmetic, found {} (t# are "
                             "read-only coordinates)",
                             Name(ins.dst->reg)));
      for (const Source& s : ins.srcs) {
        if (s.reg.file == RegFile::kTexture)
          c.Report(Rule::kArithTexture14, s.loc,
                   fmt::format("expected r#, c# or v# in ps.1.4 arithmetic, found {} (only "
                               "texld, texcrd and texkill read t#)",
                               Name(s.reg)));
      }
    }
    if (phase == 1 && c.phase_marker >= 0)
      for (const Source& s : ins.srcs)
        if (s.reg.file == RegFile::kColor)
          c.Report(
              Rule::kColorPhase1, s.loc,
              fmt::format("expected v# reads in phase 2 only, found {} in phase 1", Name(s.reg)));
    if (kind != OpKind::kTexture) continue;
    CheckCoordinates(c, i, selection, dz_count);
    if (ins.op == Opcode::kTexdepth) {
      if (ins.dst && ins.dst->reg != Register{RegFile::kTemp, 5})
        c.Report(Rule::kTexdepthRegister, ins.dst->loc,
                 fmt::format("expected texdepth r5, found texdepth {}", Name(ins.dst->reg)));
      if (phase != 2 || c.phase_marker < 0)
        c.Report(Rule::kTexdepthPhase, ins.loc,
                 c.phase_marker < 0
                     ? "expected texdepth after a phase marker, found a shader "
                       "without phase"
                     : "expected texdepth after the phase marker, found it in phase 1");
    }
    if ((ins.op == Opcode::kTexld || ins.op == Opcode::kTexcrd) && ins.dst &&
        ins.dst->reg.file == RegFile::kTemp && ins.dst->reg.index >= 0 && ins.dst->reg.index < 8) {
      bool& used =
          texture_dest[static_cast<size_t>(phase)][static_cast<size_t>(ins.dst->reg.index)];
      if (used)
        c.Report(Rule::kTextureDestTwice, ins.dst->loc,
                 fmt::format("expected {} as the destination of one texture instruction per phase, "
                             "found a second in phase {}",
                             Name(ins.dst->reg), phase));
      used = true;
    }
  }
}

}  // namespace ps1x::validate
