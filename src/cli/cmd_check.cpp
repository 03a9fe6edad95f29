// `ps1x check SHADER [--profile P] [--json] [--werror]`: parse and validate a shader, then print
// its diagnostics (file:line:col with the source line and a caret) and the staging report.
// Exit 0 valid (warnings allowed), 1 invalid shader (parse or validation errors), 2 input error.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "asm/parser.h"
#include "asm/printer.h"
#include "cli/commands.h"
#include "common/atomic_file.h"
#include "profile/profile.h"
#include "validate/validate.h"

namespace ps1x::cli {

namespace {

using nlohmann::json;

std::string Channels(uint8_t mask) {
  static constexpr char kChannel[] = {'r', 'g', 'b', 'a'};
  std::string s;
  for (int c = 0; c < 4; ++c)
    if (mask & (1 << c)) s += kChannel[c];
  return s;
}

std::string VersionText(int v) {
  return fmt::format("ps.{}.{}", v / 10, v % 10);
}

json UsesJson(const std::vector<RegisterUse>& uses) {
  json a = json::array();
  for (const auto& u : uses)
    a.push_back({{"register", RegisterName(u.reg)}, {"channels", Channels(u.channels)}});
  return a;
}

std::string UsesText(const std::vector<RegisterUse>& uses) {
  std::string s;
  for (const auto& u : uses)
    s += fmt::format("{}{}{}", s.empty() ? "" : " ", RegisterName(u.reg),
                     u.channels == kMaskAll ? "" : "." + Channels(u.channels));
  return s.empty() ? "none" : s;
}

json SlotJson(const SlotCount& s) {
  return {{"used", s.used}, {"limit", s.limit}};
}

json DiagnosticsJson(const Diagnostics& diags) {
  json a = json::array();
  for (const auto& d : diags)
    a.push_back({{"severity", std::string(SeverityName(d.severity))},
                 {"code", d.code},
                 {"line", d.loc.line},
                 {"col", d.loc.col},
                 {"message", d.message}});
  return a;
}

json ReportJson(const StagingReport& r, const Program& program) {
  json j;
  json phases = json::array();
  for (const auto& ph : r.phases)
    phases.push_back(
        {{"phase", ph.phase}, {"arith", SlotJson(ph.arith)}, {"texture", SlotJson(ph.texture)}});
  j["slots"] = {
      {"arith", SlotJson(r.arith)}, {"texture", SlotJson(r.texture)}, {"per_phase", phases}};
  j["coissued_pairs"] = r.coissued_pairs;
  j["registers_read"] = UsesJson(r.registers_read);
  j["registers_written"] = UsesJson(r.registers_written);
  json constants = json::array();
  for (const auto& k : r.constants) {
    json c = {
        {"index", k.index}, {"register", fmt::format("c{}", k.index)}, {"defined", k.defined}};
    if (k.defined) {
      c["value"] = k.value;
      c["clamped"] = k.clamped;
      c["was_clamped"] = k.was_clamped;
      c["counts"] = k.counts ? json(*k.counts) : json(nullptr);
    }
    constants.push_back(c);
  }
  j["constants"] = constants;
  json stages = json::array();
  if (r.plan) {
    for (const auto& st : r.plan->stages) {
      json text = json::array();
      for (int idx : st.instructions) text.push_back(InstructionText(program.instructions[idx]));
      json lines = json::array();
      for (int idx : st.instructions) lines.push_back(program.instructions[idx].loc.line);
      stages.push_back({{"index", st.index},
                        {"phase", st.phase},
                        {"texture", st.texture},
                        {"live", st.live},
                        {"instructions", text},
                        {"lines", lines},
                        {"reads", UsesJson(st.reads)},
                        {"writes", UsesJson(st.writes)}});
    }
    j["live_stages"] = r.plan->live_stage_count();
    j["inputs"] = UsesJson(r.plan->inputs);
    j["samplers"] = r.plan->samplers;
  }
  j["stages"] = stages;
  return j;
}

std::string Real(float v) {
  return fmt::format("{}", v);
}

void PrintReport(const StagingReport& r, const Program& program) {
  fmt::print("  arithmetic slots: {} / {}\n  texture slots:    {} / {}\n", r.arith.used,
             r.arith.limit, r.texture.used, r.texture.limit);
  if (r.version >= 14)
    for (const auto& ph : r.phases)
      fmt::print("    phase {}: arithmetic {} / {}, texture {} / {}\n", ph.phase, ph.arith.used,
                 ph.arith.limit, ph.texture.used, ph.texture.limit);
  fmt::print("  co-issued pairs: {}\n  registers read: {}\n  registers written: {}\n",
             r.coissued_pairs, UsesText(r.registers_read), UsesText(r.registers_written));
  for (const auto& k : r.constants) {
    if (!k.defined) {
      fmt::print("  c{}: set by the application (no def)\n", k.index);
      continue;
    }
    fmt::print("  c{}: ({}, {}, {}, {})", k.index, Real(k.clamped[0]), Real(k.clamped[1]),
               Real(k.clamped[2]), Real(k.clamped[3]));
    if (k.was_clamped)
      fmt::print(" clamped from ({}, {}, {}, {})", Real(k.value[0]), Real(k.value[1]),
                 Real(k.value[2]), Real(k.value[3]));
    if (k.counts)
      fmt::print(" = counts ({}, {}, {}, {})", (*k.counts)[0], (*k.counts)[1], (*k.counts)[2],
                 (*k.counts)[3]);
    fmt::print("\n");
  }
  if (!r.plan) return;
  fmt::print("  stages: {} ({} live)\n", r.plan->stages.size(), r.plan->live_stage_count());
  for (const auto& st : r.plan->stages) {
    std::string text;
    for (int idx : st.instructions)
      text += (text.empty() ? "" : " ") +
              InstructionText(program.instructions[idx]);  // "+" is in the text
    fmt::print("    {:2} {}{}{}: {}\n", st.index, st.texture ? "tex" : "ari",
               r.version >= 14 ? fmt::format(" phase {}", st.phase) : "", st.live ? "" : " (dead)",
               text);
  }
}

struct CheckOptions {
  std::string shader;
  std::string profile;
  bool json = false;
  bool werror = false;
};

int RunCheck(const CheckOptions& o) {
  std::string text, why;
  // The size cap is the parser's (huge inputs get a clear error, never a crash).
  if (!ReadFileLimited(o.shader, kMaxShaderBytes, &text, &why)) return UsageError(why);
  std::optional<Profile> profile;
  if (!o.profile.empty()) {
    Diagnostics pd;
    profile = ResolveProfile(o.profile, &pd);
    if (!profile) {
      for (const auto& d : pd)
        fmt::print(stderr, "ps1x: error: {}\n", d.file.empty() ? d.message : FormatDiagnostic(d));
      return kExitUsage;
    }
  }
  ParseResult parsed = Parse(text, o.shader);
  Diagnostics diags = parsed.diagnostics;
  std::optional<ValidationResult> validated;
  if (parsed.program) {
    validated = Validate(*parsed.program, profile ? &*profile : nullptr);
    diags.insert(diags.end(), validated->diagnostics.begin(), validated->diagnostics.end());
  }
  bool valid = parsed.program && !HasErrors(diags) &&
               !(o.werror && CountSeverity(diags, Severity::kWarning) > 0);
  std::string profile_name = validated ? validated->report.profile : (profile ? profile->name : "");
  if (o.json) {
    json j;
    j["file"] = o.shader;
    // The version line as read, even when a later line failed to parse; absent without one.
    if (parsed.version) j["version"] = VersionText(parsed.version->Number());
    j["profile"] = profile_name.empty() ? json(nullptr) : json(profile_name);
    j["valid"] = valid;
    j["diagnostics"] = DiagnosticsJson(diags);
    if (validated) j.update(ReportJson(validated->report, *parsed.program));
    fmt::print("{}\n", j.dump(2));
  } else {
    // P000 means the text is not a shader (binary, not UTF-8): do not echo its bytes.
    for (const auto& d : diags)
      fmt::print("{}\n", d.code == "P000" ? FormatDiagnostic(d) : FormatDiagnostic(d, text));
    int errors = CountSeverity(diags, Severity::kError),
        warnings = CountSeverity(diags, Severity::kWarning);
    std::string head =
        parsed.program ? fmt::format("{}: {}, profile {}", o.shader,
                                     VersionText(parsed.program->version.Number()), profile_name)
                       : o.shader;
    fmt::print("{}: {} ({} error{}, {} warning{})\n", head, valid ? "valid" : "invalid", errors,
               errors == 1 ? "" : "s", warnings, warnings == 1 ? "" : "s");
    if (validated) PrintReport(validated->report, *parsed.program);
  }
  return valid ? kExitOk : kExitCheckFailed;
}

}  // namespace

void RegisterCheckCommand(CLI::App& app, CliState& state) {
  auto* cmd = app.add_subcommand("check", "Validate a ps.1.x shader and print its staging report");
  auto o = std::make_shared<CheckOptions>();
  cmd->add_option("SHADER", o->shader, "Shader file (.psh)")->required();
  cmd->add_option("--profile", o->profile,
                  "Hardware profile: a built-in name (nv2x, r200, d3d8-min, float) or a JSON file; "
                  "default nv2x for ps.1.1-1.3, r200 for ps.1.4");
  cmd->add_flag("--json", o->json, "Print machine-readable JSON (schema in README)");
  cmd->add_flag("--werror", o->werror, "Treat warnings as errors (exit 1)");
  cmd->callback([&state, o] { state.exit_code = RunCheck(*o); });
}

}  // namespace ps1x::cli
