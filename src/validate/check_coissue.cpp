// Co-issue (docs/hardware.md 6.6): `+` joins an arithmetic instruction to the one before; one
// half writes the vector pipe (.rgb) and the other the scalar pipe (.a); dp4 and bem use both
// pipes; a dot product cannot be the scalar-only half (D80).
#include <fmt/format.h>

#include "validate/context.h"

namespace ps1x::validate {

namespace {
// 1.1-1.3 pair exactly .rgb with .a; 1.4 probably any rgb subset (UNCONFIRMED, section 6.6).
bool IsVectorMask(uint8_t mask, int version) {
  return version >= 14 ? (mask != 0 && (mask & kMaskA) == 0) : mask == kMaskRgb;
}
}  // namespace

void CheckCoissue(Checker& c) {
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    if (!ins.coissue) continue;
    if (!c.IsSecondHalf(i)) {
      std::string found = i == 0                ? "it on the first instruction"
                          : c.At(i - 1).coissue ? "a third instruction in one pair"
                                                : fmt::format("'+{}' after '{}'", Info(ins.op).name,
                                                              Info(c.At(i - 1).op).name);
      if (Info(ins.op).kind != OpKind::kArith) found = fmt::format("'+' on {}", Info(ins.op).name);
      c.Report(Rule::kCoissueStart, ins.loc,
               fmt::format("expected '+' to pair an arithmetic instruction with the arithmetic "
                           "instruction before it, found {}",
                           found));
      continue;
    }
    const Instruction& first = c.At(static_cast<size_t>(c.pair_first[i]));
    for (const Instruction* half : {&first, &ins})
      if (half->op == Opcode::kDp4 || half->op == Opcode::kBem)
        c.Report(Rule::kNoCoissue, half->loc,
                 fmt::format("expected an instruction that uses one pipe in a co-issued pair, "
                             "found {} (it uses both)",
                             Info(half->op).name));
    if (!first.dst || !ins.dst) continue;
    uint8_t a = first.dst->mask, b = ins.dst->mask;
    bool ok =
        (IsVectorMask(a, c.version) && b == kMaskA) || (a == kMaskA && IsVectorMask(b, c.version));
    if (!ok) {
      c.Report(Rule::kCoissueMasks, Or(ins.dst->mask_loc, ins.dst->loc),
               fmt::format("expected one half to write {} and the other .a, found {} and {}",
                           c.version >= 14 ? "only r, g, b channels" : ".rgb", MaskName(a),
                           MaskName(b)));
      continue;
    }
    const Instruction& scalar = a == kMaskA ? first : ins;
    if (scalar.op == Opcode::kDp3)
      c.Report(Rule::kDp3ScalarHalf, scalar.loc,
               "expected dp3 as the vector (.rgb) half of a pair, found it as the .a half");
  }
}

}  // namespace ps1x::validate
