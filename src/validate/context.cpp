#include "validate/context.h"

#include <fmt/format.h>

namespace ps1x::validate {

Checker::Checker(const Program& p, const VersionLimits& l, const Profile& prof)
    : program(p), limits(l), profile(prof), version(p.version.Number()) {
  size_t n = p.instructions.size();
  phase_of.assign(n, 2);
  pair_first.assign(n, -1);
  for (size_t i = 0; i < n; ++i)
    if (p.instructions[i].op == Opcode::kPhase) {
      phase_marker = static_cast<int>(i);
      break;
    }
  // A shader without `phase` is all phase 2 (docs/hardware.md 2.5).
  if (phase_marker >= 0)
    for (size_t i = 0; i < static_cast<size_t>(phase_marker); ++i) phase_of[i] = 1;
  for (size_t i = 1; i < n; ++i) {
    const Instruction& ins = p.instructions[i];
    const Instruction& prev = p.instructions[i - 1];
    if (ins.coissue && Info(ins.op).kind == OpKind::kArith &&
        Info(prev.op).kind == OpKind::kArith && !prev.coissue)
      pair_first[i] = static_cast<int>(i - 1);
  }
}

int Checker::Partner(size_t i) const {
  if (i + 1 < size() && pair_first[i + 1] == static_cast<int>(i)) return static_cast<int>(i + 1);
  return -1;
}

std::string Checker::VersionName() const {
  return fmt::format("ps.1.{}", version % 10);
}

void Checker::Report(Rule rule, SourceLoc loc, const std::string& message) {
  const RuleInfo& info = Info(rule);
  diagnostics.push_back({info.severity, std::string(info.code), program.file, loc, message});
}

std::string Name(const Register& r) {
  static constexpr char kLetter[] = {'r', 't', 'c', 'v'};
  return fmt::format("{}{}", kLetter[static_cast<int>(r.file)], r.index);
}

std::string MaskName(uint8_t mask) {
  static constexpr char kChannel[] = {'r', 'g', 'b', 'a'};
  std::string s = ".";
  for (int c = 0; c < 4; ++c)
    if (mask & (1 << c)) s += kChannel[c];
  return s;
}

SourceLoc Or(SourceLoc preferred, SourceLoc fallback) {
  return preferred.line > 0 ? preferred : fallback;
}

}  // namespace ps1x::validate
