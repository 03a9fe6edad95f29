// Availability and order (docs/hardware.md 3 and 12: version line, defs first, texture block
// before arithmetic block per phase, one phase marker) and register operands (section 1).
#include <fmt/format.h>

#include "validate/context.h"

namespace ps1x::validate {

void CheckStructure(Checker& c) {
  bool seen_other = false;  // any instruction other than def so far
  bool seen_arith = false;  // an arithmetic instruction in the current phase
  bool seen_phase = false;
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    const OpcodeInfo& info = Info(ins.op);
    if (c.version < info.min_version || c.version > info.max_version)
      c.Report(
          Rule::kOpVersion, ins.loc,
          fmt::format("expected an instruction of {}, found {} (ps.1.{}-1.{} only)",
                      c.VersionName(), info.name, info.min_version % 10, info.max_version % 10));
    switch (info.kind) {
      case OpKind::kDef:
        if (seen_other)
          c.Report(Rule::kDefPosition, ins.loc,
                   "expected def before every other instruction, found it after one");
        break;
      case OpKind::kPhase:
        if (seen_phase)
          c.Report(Rule::kPhaseTwice, ins.loc,
                   "expected at most one phase marker, found a second one");
        seen_phase = true;
        seen_arith = false;
        seen_other = true;
        break;
      case OpKind::kTexture:
        if (seen_arith)
          c.Report(Rule::kTextureAfterArith, ins.loc,
                   fmt::format("expected texture instructions before arithmetic ones{}, found {} "
                               "after an arithmetic instruction",
                               c.version >= 14 ? " in each phase" : "", info.name));
        seen_other = true;
        break;
      case OpKind::kArith:
        seen_arith = true;
        seen_other = true;
        break;
      case OpKind::kNop: seen_other = true; break;
    }
  }
}

namespace {

void CheckRange(Checker& c, const Register& r, SourceLoc loc) {
  static constexpr Rule kRangeRule[] = {Rule::kTempRange, Rule::kTextureRange, Rule::kConstRange,
                                        Rule::kColorRange};
  static constexpr char kLetter[] = {'r', 't', 'c', 'v'};
  int count = RegisterCount(c.limits, r.file);
  if (r.index >= 0 && r.index < count) return;
  char l = kLetter[static_cast<int>(r.file)];
  c.Report(
      kRangeRule[static_cast<int>(r.file)], loc,
      fmt::format("expected {}0..{}{} in {}, found {}", l, l, count - 1, c.VersionName(), Name(r)));
}

// Allowed register files of an instruction's destination and sources, as bits of RegFile.
constexpr unsigned Bit(RegFile f) {
  return 1u << static_cast<int>(f);
}
constexpr unsigned kR = Bit(RegFile::kTemp), kT = Bit(RegFile::kTexture), kC = Bit(RegFile::kConst),
                   kV = Bit(RegFile::kColor);

std::string FileList(unsigned bits) {
  static constexpr const char* kNames[] = {"r#", "t#", "c#", "v#"};
  std::string s;
  for (int f = 0; f < 4; ++f)
    if (bits & (1u << f)) s += fmt::format("{}{}", s.empty() ? "" : " or ", kNames[f]);
  return s;
}

struct OperandFiles {
  unsigned dst = 0;
  unsigned src = 0;   // every source
  unsigned src1 = 0;  // second source where it differs (texm3x3spec's eye vector)
};

// Sections 2.3-2.4 and 5: which register files each kind of operand may name. ps.1.4
// arithmetic on t# is the phase rule V049, so t# is allowed here and reported there.
OperandFiles FilesFor(const Instruction& ins, int version) {
  const OpcodeInfo& info = Info(ins.op);
  if (info.kind == OpKind::kDef) return {kC, 0, 0};
  if (info.kind == OpKind::kArith) return {kR | kT, kR | kT | kC | kV, kR | kT | kC | kV};
  if (version < 14) {
    if (ins.op == Opcode::kTexm3x3spec) return {kT, kT, kC};
    return {kT, kT, kT};
  }
  if (ins.op == Opcode::kTexld) return {kR, kR | kT, kR | kT};
  if (ins.op == Opcode::kTexkill) return {kR | kT, 0, 0};
  if (ins.op == Opcode::kTexdepth) return {kR, 0, 0};
  return {kR, kT, kT};  // texcrd
}

}  // namespace

void CheckRegisters(Checker& c) {
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    OperandFiles files = FilesFor(ins, c.version);
    if (ins.dst) {
      CheckRange(c, ins.dst->reg, ins.dst->loc);
      if (!(files.dst & Bit(ins.dst->reg.file)))
        c.Report(Rule::kOperandFile, ins.dst->loc,
                 fmt::format("expected {} as the destination of {}, found {}", FileList(files.dst),
                             Info(ins.op).name, Name(ins.dst->reg)));
    }
    for (size_t s = 0; s < ins.srcs.size(); ++s) {
      const Source& src = ins.srcs[s];
      CheckRange(c, src.reg, src.loc);
      unsigned allowed = s == 1 ? files.src1 : files.src;
      if (!(allowed & Bit(src.reg.file)))
        c.Report(Rule::kOperandFile, src.loc,
                 fmt::format("expected {} as source {} of {}, found {}", FileList(allowed), s + 1,
                             Info(ins.op).name, Name(src.reg)));
    }
  }
}

}  // namespace ps1x::validate
