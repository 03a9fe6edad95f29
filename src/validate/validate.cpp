#include "validate/validate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "validate/channels.h"
#include "validate/context.h"
#include "validate/slots.h"

namespace ps1x {

namespace {

using validate::Checker;

// Merges one use into a per-register list (channels OR-ed).
void Merge(std::vector<RegisterUse>* list, const Register& reg, uint8_t channels) {
  for (auto& u : *list)
    if (u.reg == reg) {
      u.channels |= channels;
      return;
    }
  list->push_back({reg, channels});
}

void SortUses(std::vector<RegisterUse>* list) {
  std::sort(list->begin(), list->end(), [](const RegisterUse& a, const RegisterUse& b) {
    return std::make_pair(static_cast<int>(a.reg.file), a.reg.index) <
           std::make_pair(static_cast<int>(b.reg.file), b.reg.index);
  });
}

StagingReport BuildReport(const Checker& c) {
  StagingReport r;
  r.version = c.version;
  r.profile = c.profile.name;
  r.phases = validate::CountSlots(c);
  for (const auto& ph : r.phases) {
    r.arith.used += ph.arith.used;
    r.arith.limit += ph.arith.limit;
    r.texture.used += ph.texture.used;
    r.texture.limit += ph.texture.limit;
  }
  for (size_t i = 0; i < c.size(); ++i) {
    const Instruction& ins = c.At(i);
    r.coissued_pairs += c.IsSecondHalf(i) ? 1 : 0;
    r.cmp_count += ins.op == Opcode::kCmp ? 1 : 0;
    r.dp4_count += ins.op == Opcode::kDp4 ? 1 : 0;
    for (const auto& op : validate::RegisterReads(ins, c.version))
      Merge(&r.registers_read, op.reg, op.channels);
    if (auto w = validate::RegisterWrite(ins, c.version))
      Merge(&r.registers_written, w->reg, w->channels);
  }
  SortUses(&r.registers_read);
  SortUses(&r.registers_written);
  // Constants: every c# read or defined; the last def wins (section 4, def row).
  std::vector<ConstantReport> constants;
  auto find = [&](int index) -> ConstantReport& {
    for (auto& k : constants)
      if (k.index == index) return k;
    constants.push_back({});
    constants.back().index = index;
    return constants.back();
  };
  for (const auto& u : r.registers_read)
    if (u.reg.file == RegFile::kConst) find(u.reg.index);
  for (const Instruction& ins : c.program.instructions) {
    if (ins.op != Opcode::kDef || !ins.dst || ins.dst->reg.file != RegFile::kConst) continue;
    ConstantReport& k = find(ins.dst->reg.index);
    k.defined = true;
    k.value = ins.def_values;
    k.def_loc = ins.loc;
  }
  for (auto& k : constants) {
    k.was_clamped = false;
    for (size_t ch = 0; ch < 4; ++ch) {
      float v = k.value[ch];
      float clamped = c.profile.clamp_constants ? std::clamp(v, -1.0f, 1.0f) : v;
      if (std::isnan(v)) clamped = 0.0f;
      k.was_clamped = k.was_clamped || clamped != v;
      k.clamped[ch] = clamped;
    }
    if (k.defined && !c.profile.IsFloat()) {
      std::array<long long, 4> counts{};
      for (size_t ch = 0; ch < 4; ++ch) counts[ch] = QuantizeToGrid(k.clamped[ch], c.profile);
      k.counts = counts;
    }
  }
  std::sort(constants.begin(), constants.end(),
            [](const ConstantReport& a, const ConstantReport& b) { return a.index < b.index; });
  r.constants = constants;
  return r;
}

}  // namespace

long long QuantizeToGrid(double value, const Profile& profile) {
  if (profile.IsFloat()) return 0;
  double scaled = value * profile.grid_denominator;
  switch (profile.rounding) {
    case Rounding::kNearest: return static_cast<long long>(std::floor(scaled + 0.5));
    case Rounding::kTruncate: return static_cast<long long>(std::floor(scaled));
  }
  return 0;
}

ValidationResult Validate(const Program& program, const Profile* profile) {
  ValidationResult result;
  int version = program.version.Number();
  const Profile& prof = profile ? *profile : DefaultProfileFor(version);
  const validate::VersionLimits* limits = validate::LimitsFor(version);
  result.report.version = version;
  result.report.profile = prof.name;
  if (!limits) {
    result.diagnostics.push_back(
        {Severity::kError, std::string(validate::Info(validate::Rule::kProfileVersion).code),
         program.file, program.version_loc,
         fmt::format("expected ps.1.1, ps.1.2, ps.1.3 or ps.1.4, found ps.{}.{}",
                     program.version.major, program.version.minor)});
    return result;
  }
  Checker c(program, *limits, prof);
  if (!prof.Runs(version)) {
    std::string runs;
    for (int v : prof.versions)
      runs += fmt::format("{}ps.{}.{}", runs.empty() ? "" : ", ", v / 10, v % 10);
    c.Report(validate::Rule::kProfileVersion, program.version_loc,
             fmt::format("expected a version that profile {} runs ({}), found {}", prof.name, runs,
                         c.VersionName()));
  }
  validate::CheckStructure(c);
  validate::CheckRegisters(c);
  validate::CheckCoissue(c);
  validate::CheckSlots(c);
  validate::CheckReadPorts(c);
  validate::CheckDataflow(c);
  validate::CheckMasks(c);
  validate::CheckModifiers(c);
  validate::CheckTexture(c);
  validate::CheckOps(c);
  validate::CheckPhase(c);
  validate::CheckDefs(c);
  result.report = BuildReport(c);
  result.diagnostics = std::move(c.diagnostics);
  std::stable_sort(result.diagnostics.begin(), result.diagnostics.end(),
                   [](const Diagnostic& a, const Diagnostic& b) {
                     return std::make_pair(a.loc.line, a.loc.col) <
                            std::make_pair(b.loc.line, b.loc.col);
                   });
  if (result.valid()) result.report.plan = MakePlan(program);
  return result;
}

}  // namespace ps1x
