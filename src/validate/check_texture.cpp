// Texture-instruction rules (docs/hardware.md 5.1, 5.2, 12): no write masks (but 1.4 texld and
// texcrd), no instruction modifiers, no source modifiers except the allowed _bx2 (and 1.4's
// _dz/_dw, checked in check_phase.cpp); in 1.1-1.3 the source register is lower than the
// destination; texm3x2/texm3x3 sequences are consecutive with one source; a t# read by
// texbem/texbeml is read again only by texbem/texbeml.
#include <fmt/format.h>

#include "validate/channels.h"
#include "validate/context.h"

namespace ps1x::validate {

namespace {

bool IsTexture(const Instruction& ins) {
  return Info(ins.op).kind == OpKind::kTexture;
}

bool IsBem(Opcode op) {
  return op == Opcode::kTexbem || op == Opcode::kTexbeml;
}

// D9-SMOD signed-scale page: _bx2 on the t# source of texm3x2* and texm3x3* in 1.1; of any tex*
// but texreg2ar, texreg2gb, texbem and texbeml in 1.2/1.3.
bool AllowsBx2(Opcode op, int version) {
  static constexpr Opcode kMatrixOps[] = {
      Opcode::kTexm3x2pad, Opcode::kTexm3x2tex, Opcode::kTexm3x2depth, Opcode::kTexm3x3pad,
      Opcode::kTexm3x3tex, Opcode::kTexm3x3,    Opcode::kTexm3x3spec,  Opcode::kTexm3x3vspec};
  static constexpr Opcode kNoBx2[] = {Opcode::kTexreg2ar, Opcode::kTexreg2gb, Opcode::kTexbem,
                                      Opcode::kTexbeml};
  if (version >= 14) return false;
  if (version == 11) {
    for (Opcode m : kMatrixOps)
      if (m == op) return true;
    return false;
  }
  for (Opcode m : kNoBx2)
    if (m == op) return false;
  return true;
}

void CheckForm(Checker& c, const Instruction& ins) {
  bool coords = ins.op == Opcode::kTexld || ins.op == Opcode::kTexcrd;
  if (ins.dst && ins.dst->mask != kMaskAll && !coords)
    c.Report(Rule::kTextureMask, Or(ins.dst->mask_loc, ins.dst->loc),
             fmt::format("expected no write mask on {} (it writes the whole register), found {}",
                         Info(ins.op).name, MaskName(ins.dst->mask)));
  if (ins.shift != 0 || ins.saturate)
    c.Report(Rule::kTextureInstrModifier, Or(ins.modifier_loc, ins.loc),
             fmt::format("expected no instruction modifier on texture instruction {}, found {}",
                         Info(ins.op).name,
                         ins.saturate && ins.shift == 0 ? "_sat"
                         : ins.shift > 0                ? fmt::format("_x{}", 1 << ins.shift)
                                                        : fmt::format("_d{}", 1 << -ins.shift)));
  for (size_t s = 0; s < ins.srcs.size(); ++s) {
    const Source& src = ins.srcs[s];
    uint8_t allowed = 0;
    if (coords)
      allowed = kModDz | kModDw;  // placement rules: V052
    else if (s == 0 && AllowsBx2(ins.op, c.version))
      allowed = kModBx2;
    uint8_t bad = src.mods & static_cast<uint8_t>(~allowed);
    if (bad == 0) continue;
    c.Report(Rule::kTextureSourceModifier, Or(src.modifier_loc, src.loc),
             fmt::format("expected {} on the source of {} in {}, found a source modifier",
                         allowed == kModBx2 ? "no modifier but _bx2"
                         : coords           ? "no modifier but _dz/_dw"
                                            : "no modifier",
                         Info(ins.op).name, c.VersionName()));
  }
}

// 1.1-1.3: the source stage must be lower than the destination (section 5 notation).
void CheckOrder(Checker& c, const Instruction& ins) {
  if (!ins.dst) return;
  for (const Source& s : ins.srcs)
    if (s.reg.file == RegFile::kTexture && s.reg.index >= ins.dst->reg.index)
      c.Report(Rule::kTextureOrder, s.loc,
               fmt::format("expected a source register lower than the destination {}, found {}",
                           Name(ins.dst->reg), Name(s.reg)));
}

bool IsPad(Opcode op) {
  return op == Opcode::kTexm3x2pad || op == Opcode::kTexm3x3pad;
}
bool Is3x2Final(Opcode op) {
  return op == Opcode::kTexm3x2tex || op == Opcode::kTexm3x2depth;
}
bool Is3x3Final(Opcode op) {
  return op == Opcode::kTexm3x3tex || op == Opcode::kTexm3x3 || op == Opcode::kTexm3x3spec ||
         op == Opcode::kTexm3x3vspec;
}

// Checks that row k (k = 1.. rows-1) of a matrix sequence starting at `start` is the right
// instruction with destination t(m+k) and the same source t(n). Returns false after reporting.
bool CheckRow(Checker& c, size_t start, size_t k, size_t rows, bool is3x3) {
  const Instruction& head = c.At(start);
  const char* seq = is3x3 ? "texm3x3pad, texm3x3pad, texm3x3tex/texm3x3/texm3x3spec/texm3x3vspec"
                          : "texm3x2pad, texm3x2tex/texm3x2depth";
  size_t i = start + k;
  bool last = k + 1 == rows;
  if (i >= c.size() || !(last ? (is3x3 ? Is3x3Final(c.At(i).op) : Is3x2Final(c.At(i).op))
                              : c.At(i).op == Opcode::kTexm3x3pad)) {
    c.Report(
        Rule::kMatrixSequence, i < c.size() ? c.At(i).loc : head.loc,
        fmt::format("expected the sequence {}, found {}", seq,
                    i < c.size() ? std::string(Info(c.At(i).op).name) : "the end of the shader"));
    return false;
  }
  const Instruction& row = c.At(i);
  if (head.dst && row.dst && row.dst->reg.index != head.dst->reg.index + static_cast<int>(k)) {
    c.Report(Rule::kMatrixSequence, row.dst->loc,
             fmt::format("expected destination t{} (consecutive after {}), found {}",
                         head.dst->reg.index + static_cast<int>(k), Name(head.dst->reg),
                         Name(row.dst->reg)));
    return false;
  }
  if (!head.srcs.empty() && !row.srcs.empty() && row.srcs[0].reg != head.srcs[0].reg) {
    c.Report(Rule::kMatrixSequence, row.srcs[0].loc,
             fmt::format("expected the sequence's source {}, found {}", Name(head.srcs[0].reg),
                         Name(row.srcs[0].reg)));
    return false;
  }
  return true;
}

void CheckMatrixSequences(Checker& c) {
  for (size_t i = 0; i < c.size(); ++i) {
    Opcode op = c.At(i).op;
    if (IsPad(op)) {
      bool is3x3 = op == Opcode::kTexm3x3pad;
      size_t rows = is3x3 ? 3 : 2;
      size_t k = 1;
      while (k < rows && CheckRow(c, i, k, rows, is3x3)) ++k;
      if (k == rows) {
        i += rows - 1;
      } else {
        // Skip the mismatching row when it is itself a matrix op: it was reported already.
        size_t bad = i + k;
        bool matrix = bad < c.size() &&
                      (IsPad(c.At(bad).op) || Is3x2Final(c.At(bad).op) || Is3x3Final(c.At(bad).op));
        i = matrix ? bad : bad - 1;
      }
    } else if (Is3x2Final(op) || Is3x3Final(op)) {
      c.Report(Rule::kMatrixSequence, c.At(i).loc,
               fmt::format("expected {} after {}, found {} without them", Info(op).name,
                           Is3x2Final(op) ? "texm3x2pad" : "two texm3x3pad", Info(op).name));
    }
  }
}

// D9-texbem: a t(n) read by texbem/texbeml may be read later only by texbem/texbeml.
void CheckBemReuse(Checker& c) {
  std::vector<Register> bem_sources;
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    for (const Operand& op : RegisterReads(ins, c.version)) {
      if (op.reg.file != RegFile::kTexture) continue;
      bool was_bem_source = false;
      for (const Register& r : bem_sources) was_bem_source = was_bem_source || r == op.reg;
      if (IsBem(ins.op)) {
        if (!was_bem_source) bem_sources.push_back(op.reg);
      } else if (was_bem_source) {
        c.Report(Rule::kBemReuse, op.loc,
                 fmt::format("expected {} (read by texbem/texbeml) to be read only by "
                             "texbem/texbeml afterwards, found a read by {}",
                             Name(op.reg), Info(ins.op).name));
      }
    }
    // A rewrite of the register ends the rule's scope.
    if (ins.dst && !IsBem(ins.op) && Info(ins.op).kind == OpKind::kArith)
      for (size_t k = 0; k < bem_sources.size(); ++k)
        if (bem_sources[k] == ins.dst->reg && ins.dst->mask == kMaskAll)
          bem_sources.erase(bem_sources.begin() + static_cast<long>(k--));
  }
}

}  // namespace

void CheckTexture(Checker& c) {
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    if (!IsTexture(ins)) continue;
    CheckForm(c, ins);
    if (c.version < 14) CheckOrder(c, ins);
  }
  if (c.version < 14) {
    CheckMatrixSequences(c);
    CheckBemReuse(c);
  }
}

}  // namespace ps1x::validate
