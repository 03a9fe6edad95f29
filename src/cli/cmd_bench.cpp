// `ps1x bench`: speed against error for every way of computing x^n on ps.1.x hardware
// (README "Speed against error"): a table (with a progress line on a terminal), JSON or CSV rows,
// and a gnuplot chart of time against max error with the Pareto front. Exit 0 ok, 2 bad input or an
// output that could not be written. Timings are reported, never checked.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>

#include "bench/bench.h"
#include "bench/report.h"
#include "cli/commands.h"
#include "common/atomic_file.h"
#include "common/parse_number.h"

namespace ps1x::cli {

namespace {

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

struct BenchFlags {
  bool quick = false, json = false;
  std::string csv, plot;
  double n = 20;
  std::string engines = "reference,multipass,fused";
  std::string profiles, ms, backend = "osmesa", size;
  int repeats = 0;
  std::string gnuplot = "gnuplot";
};

// Flags -> options; an empty string, or the one-line reason.
std::string ToOptions(const BenchFlags& f, bench::BenchOptions* o) {
  o->catalog.n = f.n;
  if (!(f.n >= 1 && f.n <= 1e5)) return fmt::format("--n: expected 1 <= n <= 1e5, found {:g}", f.n);
  o->engines.clear();
  for (const auto& name : SplitList(f.engines)) {
    auto e = ParseEngine(name);
    if (!e)
      return fmt::format("--engines: expected reference, multipass or fused, found '{}'", name);
    o->engines.push_back(*e);
  }
  o->backends.clear();
  for (const auto& name : SplitList(f.backend)) {
    auto b = ParseBackend(name);
    if (!b) return fmt::format("--backend: expected osmesa, egl or both, found '{}'", name);
    if (std::find(o->backends.begin(), o->backends.end(), *b) == o->backends.end())
      o->backends.push_back(*b);
  }
  if (o->backends.empty()) return "--backend: expected osmesa, egl or both, found nothing";
  if (f.quick) *o = bench::QuickOptions(*o);
  if (!f.profiles.empty()) {
    o->catalog.profiles = SplitList(f.profiles);
    for (const auto& p : o->catalog.profiles)
      if (p != "nv2x" && p != "r200" && p != "float" && p != "d3d8-min")
        return fmt::format("--profiles: expected nv2x, r200, float or d3d8-min, found '{}'", p);
  }
  if (!f.ms.empty()) {
    o->catalog.ms.clear();
    for (const auto& m : SplitList(f.ms)) {
      int v = 0;
      if (std::sscanf(m.c_str(), "%d", &v) != 1 ||
          (v != 1 && v != 2 && v != 4 && v != 8 && v != 16))
        return fmt::format("--m: expected a list of 1, 2, 4, 8, 16, found '{}'", m);
      o->catalog.ms.push_back(v);
    }
  }
  if (f.repeats != 0) {
    if (f.repeats < 1 || f.repeats > 1000)
      return fmt::format("--repeats: expected 1..1000, found {}", f.repeats);
    o->repeats = f.repeats;
  }
  if (!f.size.empty()) {
    int w = 0, h = 0;
    if (!ParseSize(f.size, 4096, &w, &h))
      return fmt::format("--size: expected WxH with sides 1..4096, found '{}'", f.size);
    o->frame_width = w;
    o->frame_height = h;
  }
  return "";
}

}  // namespace

void RegisterBenchCommand(CLI::App& app, CliState& state) {
  auto* cmd = app.add_subcommand(
      "bench",
      "Speed against error of every x^n method (the article's approximation, tables, "
      "successive multiplications, Schlick, native pow) per engine and profile");
  auto f = std::make_shared<BenchFlags>();
  cmd->add_flag("--quick", f->quick, "Few methods, repeats and a small frame (CI smoke test)");
  cmd->add_flag("--json", f->json, "Print the rows as JSON instead of the table");
  cmd->add_option("--csv", f->csv, "Also write the rows as CSV to FILE");
  cmd->add_option("--plot", f->plot, "Also draw time against max error into FILE.png (gnuplot)");
  cmd->add_option("--n", f->n, "The uniform exponent (default 20)");
  cmd->add_option("--engines", f->engines, "Engines to time (default reference,multipass,fused)");
  cmd->add_option("--repeats", f->repeats, "Timed warm runs per engine (default 7, quick 3)");
  cmd->add_option("--profiles", f->profiles, "Profiles (default nv2x,r200,float)");
  cmd->add_option("--m", f->ms, "Values of m for the approximation (default 1,2,4,8,16)");
  cmd->add_option("--size", f->size, "Timing frame WxH (default 512x512, quick 128x128)");
  cmd->add_option("--backend", f->backend,
                  "GL backends to time on: osmesa (default), egl, or both as osmesa,egl (the first "
                  "draws the chart)");
  cmd->add_option("--gnuplot", f->gnuplot, "gnuplot executable (default: gnuplot on PATH)");
  cmd->callback([&state, f] {
    bench::BenchOptions o;
    std::string why = ToOptions(*f, &o);
    if (!why.empty()) {
      state.exit_code = UsageError(why);
      return;
    }
    const bool tty = isatty(STDERR_FILENO) != 0;
    bench::BenchReport report =
        bench::RunBench(o, [tty](int done, int total, const std::string& what) {
          if (!tty) return;
          fmt::print(stderr, "\r\033[K[{}/{}] {}", done, total, what);
          std::fflush(stderr);
        });
    if (tty) fmt::print(stderr, "\r\033[K");
    if (!f->csv.empty()) {
      std::string w = WriteFileAtomic(f->csv, bench::ReportCsv(report));
      if (!w.empty()) {
        state.exit_code = UsageError("--csv: " + w);
        return;
      }
    }
    if (!f->plot.empty()) {
      std::string w = bench::WritePlot(report, f->plot, f->gnuplot);
      if (!w.empty()) {
        state.exit_code = UsageError("--plot: " + w);
        return;
      }
    }
    if (f->json) {
      fmt::print("{}\n", bench::ReportJson(report).dump(2));
      return;
    }
    std::string backends;
    for (auto b : report.options.backends)
      backends += (backends.empty() ? "" : ",") + std::string(BackendName(b));
    fmt::print("ps1x bench {} ({} via {}; {}; {:.1f} s)\n", report.date,
               report.renderer.empty() ? "no GL" : report.renderer, backends, report.cpu,
               report.seconds);
    fmt::print("{}", bench::ReportTable(report));
  });
}

}  // namespace ps1x::cli
