// `ps1x golden check|update [CASE...]`: golden-image tests of fixtures/golden/<case>/
// (layout in golden/case.h, README "Golden tests").
//   check: render each case, compare strictly, print pass / warn / FAIL per case; on a failure
//     name the first divergent stage, and with --report DIR write the actual, difference and
//     heatmap images. Exit 0 all pass (warn counts as
//     pass), 1 any fail, 2 usage or input error (missing case, corrupt case.json, no reference).
//   update: re-render on the reference engine (or --engine; a change from the recorded engine
//     needs --change-engine) and rewrite the references that changed, with provenance. Exit 1 if
//     anything changed (so that an update is always reviewed), 0 if nothing did, 2 on errors.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "engine/engine.h"
#include "golden/case.h"
#include "golden/check.h"
#include "golden/references.h"
#include "golden/render.h"
#include "golden/run_args.h"
#include "image/golden_report.h"

namespace ps1x::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct GoldenFlags {
  std::vector<std::string> cases;
  std::string root = "fixtures/golden";
  std::string report;
  std::string engine;  // empty: each case's own engine
  std::string backend = "osmesa";
  std::string variant;  // update: write ref/variants/<name>/
  bool json = false;
  bool strict = false;         // check: a differing stored stage fails instead of warning
  bool force = false;          // check: --report into an existing folder
  bool change_engine = false;  // update: allow --engine to differ from the recorded one
};

struct Resolved {
  std::optional<Engine> engine;  // nullopt: the case's
  Backend backend = Backend::kOsMesa;
  std::vector<std::string> names;
};

// Checks flags; "" or a usage error line.
std::string Resolve(const GoldenFlags& f, Resolved* out) {
  if (!f.engine.empty()) {
    out->engine = ParseEngine(f.engine);
    if (!out->engine)
      return fmt::format("--engine: expected reference, multipass or fused, found '{}'", f.engine);
  }
  std::optional<Backend> b = ParseBackend(f.backend);
  if (!b) return fmt::format("--backend: expected osmesa or egl, found '{}'", f.backend);
  out->backend = *b;
  if (!f.variant.empty() &&
      (f.variant.find('/') != std::string::npos || f.variant == "." || f.variant == ".."))
    return fmt::format("--variant: expected a folder name, found '{}'", f.variant);
  if (!f.cases.empty()) {
    out->names = f.cases;
    return {};
  }
  std::string why;
  std::optional<std::vector<std::string>> all = golden::ListCases(f.root, &why);
  if (!all) return why;
  if (all->empty())
    return fmt::format("--root: no golden cases (folders with case.json) in '{}'", f.root);
  out->names = *all;
  return {};
}

// One status line on a terminal, rewritten in place; nothing when stderr is a file or pipe.
class Progress {
 public:
  Progress() : m_tty(isatty(fileno(stderr)) != 0) {}
  void Show(size_t i, size_t n, const std::string& verb, const std::string& name) {
    if (!m_tty) return;
    fmt::print(stderr, "\r\033[K[{}/{}] {} {}...", i + 1, n, verb, name);
    std::fflush(stderr);
  }
  void Clear() {
    if (m_tty) fmt::print(stderr, "\r\033[K");
  }

 private:
  bool m_tty;
};

// --report DIR: a new folder, or with --force an old report whose index.html and case folders
// are removed first (so no case of an earlier run lingers). "" or a usage error line.
std::string PrepareReport(const GoldenFlags& f) {
  if (f.report.empty()) return {};
  std::error_code ec;
  if (!fs::exists(f.report, ec)) return {};
  if (!fs::is_directory(f.report, ec))
    return fmt::format("--report: expected a folder, found the file '{}'", f.report);
  if (!f.force)
    return fmt::format("--report: '{}' already exists (use --force to replace the report in it)",
                       f.report);
  for (const fs::directory_entry& e : fs::directory_iterator(f.report, ec)) {
    if (!e.is_directory(ec) && e.path().filename() != "index.html") continue;
    fs::remove_all(e.path(), ec);
    if (ec) return fmt::format("--report: cannot remove '{}': {}", e.path().string(), ec.message());
  }
  return ec ? fmt::format("--report: cannot read '{}': {}", f.report, ec.message()) : "";
}

int CheckCommand(const GoldenFlags& f) {
  Resolved r;
  if (std::string why = Resolve(f, &r); !why.empty()) return UsageError(why);
  if (std::string why = PrepareReport(f); !why.empty()) return UsageError(why);
  engine::Session session(r.backend);
  Progress progress;
  std::vector<golden::CaseOutcome> outcomes;
  int passed = 0, warned = 0, failed = 0, errors = 0;
  for (size_t i = 0; i < r.names.size(); ++i) {
    const std::string& name = r.names[i];
    progress.Show(i, r.names.size(), "checking", name);
    std::string why;
    std::optional<golden::GoldenCase> c = golden::LoadCase(f.root, name, &why);
    golden::CaseOutcome o;
    if (!c) {
      o.name = name;
      o.input_error = true;
      o.error = why;
      o.reasons = {why};
    } else {
      golden::CheckOptions options;
      // Images are written only into a report: without one a run leaves no files behind.
      if (!f.report.empty()) options.artifacts_dir = (fs::path(f.report) / name).string();
      options.always_write_artifacts = !f.report.empty();
      options.strict = f.strict;
      o = golden::CheckCase(*c, r.engine.value_or(c->engine), session, golden::ParseRunArgs,
                            options);
    }
    progress.Clear();
    if (o.input_error) {
      ++errors;
    } else if (o.verdict == Verdict::kFail) {
      ++failed;
    } else if (o.verdict == Verdict::kWarn) {
      ++warned;
    } else {
      ++passed;
    }
    if (!f.json) {
      if (!o.stale_inputs.empty()) {
        fmt::print(
            "stale {}: its inputs changed since the references were made (`ps1x golden "
            "update {}` once the change is reviewed):\n",
            name, name);
        for (const std::string& line : o.stale_inputs) fmt::print("      {}\n", line);
      }
      const std::string variant = o.variant.empty() ? "" : fmt::format(", variant {}", o.variant);
      if (o.input_error) {
        fmt::print("error {}: {}\n", name, o.error);
      } else if (o.verdict == Verdict::kPass) {
        fmt::print("pass  {} ({}{}, {:.1f} ms)\n", name, o.engine, variant, o.milliseconds);
      } else {
        fmt::print("{}  {} ({}{})\n", o.verdict == Verdict::kWarn ? "warn" : "FAIL", name, o.engine,
                   variant);
        for (const std::string& line : o.reasons) fmt::print("      {}\n", line);
        if (o.divergence) fmt::print("      {}\n", golden::DescribeDivergence(*o.divergence));
        if (f.report.empty())
          fmt::print("      images (actual, diff, heatmap): rerun with --report DIR\n");
      }
    }
    outcomes.push_back(std::move(o));
  }

  std::string report_page;
  if (!f.report.empty()) {
    ReportInfo info;
    info.properties = {
        {"ps1x", PS1X_VERSION},
        {"engine", f.engine.empty() ? "per case" : f.engine},
        {"backend", std::string(BackendName(r.backend))},
        {"renderer",
         session.RendererDescription().empty() ? "(no GL run)" : session.RendererDescription()},
        {"root", f.root}};
    std::vector<ReportCase> rows;
    for (const golden::CaseOutcome& o : outcomes) rows.push_back(golden::ToReportCase(o));
    report_page = (fs::path(f.report) / "index.html").string();
    std::error_code ec;
    fs::create_directories(f.report, ec);
    if (std::string why = WriteGoldenReport(report_page, info, rows); !why.empty())
      return UsageError(fmt::format("--report: {}", why));
  }

  if (f.json) {
    json cases = json::array();
    for (const golden::CaseOutcome& o : outcomes) cases.push_back(golden::OutcomeJson(o));
    json summary{{"cases", cases},
                 {"strict", f.strict},
                 {"pass", passed},
                 {"warn", warned},
                 {"fail", failed},
                 {"error", errors},
                 {"report", report_page.empty() ? json(nullptr) : json(report_page)}};
    fmt::print("{}\n", summary.dump(2));
  } else {
    fmt::print("golden check: {} case(s): {} pass, {} warn, {} fail, {} error{}\n", outcomes.size(),
               passed, warned, failed, errors,
               report_page.empty() ? "" : fmt::format("; report {}", report_page));
  }
  if (errors > 0) return kExitUsage;
  return failed > 0 ? kExitCheckFailed : kExitOk;
}

// The engine that makes a case's references: --engine, else the reference engine. A change
// from the engine recorded in provenance.json needs --change-engine. "" or why not.
std::string UpdateEngine(const golden::GoldenCase& c, const GoldenFlags& f, const Resolved& r,
                         Engine* kind) {
  *kind = r.engine.value_or(Engine::kReference);
  std::string why;
  std::optional<json> prov = golden::ReadProvenance(golden::ReferenceDir(c, f.variant), &why);
  if (!why.empty()) return why;
  const std::string recorded = prov ? prov->value("engine", "") : "";
  const std::string now(EngineName(*kind));
  if (recorded.empty() || recorded == now || f.change_engine) return {};
  return fmt::format(
      "its references were made by the {} engine (provenance.json); pass --engine {} to keep it, "
      "or --engine {} --change-engine to make them with {}",
      recorded, recorded, now, now);
}

int UpdateCommand(const GoldenFlags& f, const std::vector<std::string>& argv) {
  Resolved r;
  if (std::string why = Resolve(f, &r); !why.empty()) return UsageError(why);
  if (f.change_engine && !r.engine)
    return UsageError("--change-engine: expected --engine naming the new engine");
  engine::Session session(r.backend);
  Progress progress;
  json rows = json::array();
  int changed = 0, errors = 0;
  for (size_t i = 0; i < r.names.size(); ++i) {
    const std::string& name = r.names[i];
    progress.Show(i, r.names.size(), "updating", name);
    std::string why;
    std::optional<golden::GoldenCase> c = golden::LoadCase(f.root, name, &why);
    std::optional<golden::CaseRender> render;
    Engine kind = Engine::kReference;
    bool input_error = false;
    if (c && (why = UpdateEngine(*c, f, r, &kind)).empty())
      render = golden::RenderCase(*c, kind, session, golden::ParseRunArgs, &why, &input_error);
    std::optional<golden::UpdateResult> u;
    if (render) {
      golden::Provenance p;
      p.ps1x_version = PS1X_VERSION;
      p.backend = std::string(BackendName(r.backend));
      p.renderer = session.RendererDescription();
      p.command = golden::ShellJoin(argv);
      p.git_commit = golden::GitCommit(c->dir);
      u = golden::UpdateReferences(*c, f.variant, *render, kind, p, &why);
    }
    progress.Clear();
    if (!u) {
      ++errors;
      if (!f.json) fmt::print("error {}: {}\n", name, why);
      rows.push_back(json{{"case", name}, {"error", why}});
      continue;
    }
    if (u->changed) ++changed;
    if (!f.json) {
      fmt::print("{} {} ({}{})\n", u->changed ? "changed  " : "unchanged", name, EngineName(kind),
                 f.variant.empty() ? "" : ", variant " + f.variant);
      for (const std::string& line : u->changes) fmt::print("      {}\n", line);
    }
    rows.push_back(json{{"case", name},
                        {"changed", u->changed},
                        {"changes", u->changes},
                        {"engine", EngineName(kind)},
                        {"ref", u->ref_dir}});
  }
  if (f.json) {
    fmt::print("{}\n", json{{"cases", rows}, {"changed", changed}, {"error", errors}}.dump(2));
  } else {
    fmt::print("golden update: {} case(s): {} changed{}{}\n", r.names.size(), changed,
               errors ? fmt::format(", {} error", errors) : "",
               changed ? " - review the changes (git diff) before committing" : "");
  }
  if (errors > 0) return kExitUsage;
  return changed > 0 ? kExitCheckFailed : kExitOk;
}

void AddCommonFlags(CLI::App* cmd, GoldenFlags* f, bool update) {
  cmd->add_option("cases", f->cases, "Case names (folders of --root); default: every case");
  cmd->add_option("--root", f->root, "Folder of golden cases (default fixtures/golden)");
  cmd->add_option("--engine", f->engine,
                  update ? "reference | multipass | fused: the engine that makes the references "
                           "(default reference, the CPU oracle; a change from the recorded engine "
                           "needs --change-engine)"
                         : "reference | multipass | fused: overrides each case's engine (default: "
                           "the case's, multipass unless it says otherwise)");
  cmd->add_option("--backend", f->backend, "GL backend of the GL engines: osmesa | egl");
  cmd->add_flag("--json", f->json, "Print a machine-readable JSON summary");
}

}  // namespace

void RegisterGoldenCommand(CLI::App& app, CliState& state) {
  auto* golden = app.add_subcommand("golden",
                                    "Golden-image tests: check renders against "
                                    "fixtures/golden, or update the references");
  golden->require_subcommand(1);
  auto check_flags = std::make_shared<GoldenFlags>();
  auto* check = golden->add_subcommand(
      "check",
      "Render each case and compare strictly with its references (exit 0 pass, 1 fail, "
      "2 error)");
  AddCommonFlags(check, check_flags.get(), false);
  check->add_option("--report", check_flags->report,
                    "Write an HTML page (DIR/index.html) with expected | actual | diff per case; "
                    "an existing DIR needs --force");
  check->add_flag("--force", check_flags->force,
                  "Allow --report into an existing folder: its index.html and case folders are "
                  "removed first");
  check->add_flag("--strict", check_flags->strict,
                  "Every stored stage must match: a stage register that differs while the final "
                  "images match fails (exit 1) instead of warning; use it in CI");
  check->callback([&state, check_flags] { state.exit_code = CheckCommand(*check_flags); });

  auto update_flags = std::make_shared<GoldenFlags>();
  auto* update = golden->add_subcommand(
      "update",
      "Re-render and rewrite changed references with provenance (exit 1 if anything "
      "changed: review it)");
  AddCommonFlags(update, update_flags.get(), true);
  update->add_option("--variant", update_flags->variant,
                     "Write ref/variants/NAME instead of ref/ (only where measured differences "
                     "need a per-backend reference)");
  update->add_flag("--change-engine", update_flags->change_engine,
                   "Allow --engine to differ from the engine recorded in the case's "
                   "provenance.json (without it such an update is refused)");
  update->callback(
      [&state, update_flags] { state.exit_code = UpdateCommand(*update_flags, state.argv); });
}

}  // namespace ps1x::cli
