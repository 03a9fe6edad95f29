#include "bench/report.h"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "common/atomic_file.h"

namespace ps1x::bench {

using nlohmann::json;

namespace {

json TimingJson(const Timing& t) {
  json j = {{"engine", t.engine}, {"available", t.available}};
  if (!t.backend.empty()) j["backend"] = t.backend;
  if (!t.available) {
    j["reason"] = t.reason;
    return j;
  }
  j["runs"] = t.runs;
  j["median_ms"] = t.median_ms;
  j["ms_per_mpix"] = t.ms_per_mpix;
  j["cold_ms"] = t.cold_ms;
  j["compile_ms"] = t.compile_ms;
  j["programs_compiled"] = t.programs_compiled;
  j["ratio_to_exact"] = t.ratio_to_exact ? json(*t.ratio_to_exact) : json(nullptr);
  if (t.matches_reference) j["matches_reference"] = *t.matches_reference;
  if (t.draw_ms_per_mpix) j["draw_ms_per_mpix"] = *t.draw_ms_per_mpix;
  return j;
}

json ErrorJson(const ErrorStats& e) {
  return {{"samples", e.samples},
          {"max", e.max_error},
          {"rms", e.rms_error},
          {"max_steps", e.max_steps()},
          {"rms_steps", e.rms_steps()},
          {"levels", e.levels},
          {"min_levels", e.min_levels},
          {"largest_step", e.largest_step},
          {"ideal_levels", e.ideal_levels},
          {"ideal_largest_step", e.ideal_largest_step}};
}

// The timing of an engine on a backend; "" = the first one of that engine (the reference has
// no backend, so any backend asks find it).
const Timing* Find(const MethodResult& r, const std::string& engine,
                   const std::string& backend = "") {
  for (const Timing& t : r.timings)
    if (t.engine == engine && (backend.empty() || t.backend.empty() || t.backend == backend))
      return &t;
  return nullptr;
}

// The table's timing columns: native and each GL engine per backend, the reference once.
struct Column {
  std::string engine, backend, title;
};
std::vector<Column> Columns(const BenchReport& r) {
  const bool several = r.options.backends.size() > 1;
  std::vector<Column> out;
  for (auto b : r.options.backends) {
    const std::string backend(BackendName(b));
    const std::string at = several ? "@" + backend : "";
    out.push_back({"native-glsl", backend, "native-glsl" + at});
    for (auto e : r.options.engines) {
      const std::string name(EngineName(e));
      if (e == Engine::kReference) {
        if (b == r.options.backends.front()) out.push_back({name, "", name});
      } else {
        out.push_back({name, backend, name + at});
      }
    }
  }
  return out;
}

std::string Csv(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string NRange(const Method& m) {
  if (m.ns.size() == 1) return fmt::format("{:g}", m.ns.front());
  return fmt::format("{:g}..{:g} ({} rows)", m.ns.front(), m.ns.back(), m.ns.size());
}

// A gnuplot double-quoted string that can only be text: gnuplot runs `...` as a shell command even
// inside double quotes, so a backquote becomes ', and a line break (which would end the command)
// a space.
std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '`') c = '\'';
    if (c == '\n' || c == '\r') c = ' ';
    out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  }
  return out + "\"";
}

size_t SpherePixelCount() {
  size_t n = 0;
  for (const SpherePixel& p : SpherePixels(kSphereSide, 1)) n += p.covered;
  return n;
}

}  // namespace

json ReportJson(const BenchReport& r) {
  json options = {{"quick", r.options.quick},
                  {"n", r.options.catalog.n},
                  {"ms", r.options.catalog.ms},
                  {"profiles", r.options.catalog.profiles},
                  {"repeats", r.options.repeats},
                  {"warmup", r.options.warmup},
                  {"frame", {r.options.frame_width, r.options.frame_height}},
                  {"backend", std::string(BackendName(r.options.backends.front()))}};
  json backends = json::array();
  for (auto b : r.options.backends) backends.push_back(std::string(BackendName(b)));
  options["backends"] = backends;
  json engines = json::array();
  for (auto e : r.options.engines) engines.push_back(std::string(EngineName(e)));
  options["engines"] = engines;
  json methods = json::array();
  for (const MethodResult& m : r.results) {
    const Method& x = m.method;
    json j = {{"id", x.id},
              {"label", x.label},
              {"family", FamilyName(x.family)},
              {"profile", x.profile},
              {"per_pixel", x.per_pixel},
              {"fits", x.fits},
              {"realisation", x.realisation},
              {"n", x.ns}};
    if (x.family == Family::kApprox) {
      j["m"] = x.m;
      j["constants"] = x.constants;
    }
    if (!x.source.empty()) j["source"] = x.source;
    if (!x.IsGlsl()) {
      j["version"] = x.version;
      j["arithmetic_slots"] = x.arithmetic_slots;
      j["texture_stages"] = x.texture_stages;
    }
    if (!x.fits) j["reason"] = x.reason;
    j["measured"] = m.measured;
    if (m.measured) {
      j["error_source"] = m.error_source;
      j["error"] = ErrorJson(m.error);
      if (m.sphere)
        j["sphere_error"] = {{"pixels", m.sphere->pixels},
                             {"source", m.sphere_source},
                             {"side", kSphereSide},
                             {"max", m.sphere->max_error},
                             {"rms", m.sphere->rms_error},
                             {"max_steps", m.sphere->max_steps()},
                             {"rms_steps", m.sphere->rms_steps()}};
    } else if (x.fits) {
      j["reason"] = m.reason;
    }
    json timings = json::array();
    for (const Timing& t : m.timings) timings.push_back(TimingJson(t));
    j["timings"] = timings;
    methods.push_back(j);
  }
  return {{"schema", kJsonSchema},
          {"date", r.date},
          {"machine", {{"cpu", r.cpu}, {"renderer", r.renderer}}},
          {"seconds", r.seconds},
          {"options", options},
          {"exact_ms_per_mpix", r.exact_ms_per_mpix ? json(*r.exact_ms_per_mpix) : json(nullptr)},
          {"exact_ms_per_mpix_by_backend", r.exact_by_backend},
          {"chart_engine", ChartEngine(r)},
          {"methods", methods}};
}

std::string ReportCsv(const BenchReport& r) {
  std::string out =
      "id,family,profile,per_pixel,m,constants,n,fits,version,arithmetic_slots,texture_stages,"
      "max_error,rms_error,max_steps,rms_steps,levels,ideal_levels,largest_step,sphere_max_steps,"
      "sphere_rms_steps,engine,backend,"
      "available,ms_per_mpix,median_ms,cold_ms,compile_ms,ratio_to_exact,matches_reference,"
      "reason\n";
  for (const MethodResult& m : r.results) {
    const Method& x = m.method;
    std::string head =
        fmt::format("{},{},{},{},{},{},{},{},{},{},{}", Csv(x.id), FamilyName(x.family), x.profile,
                    x.per_pixel ? 1 : 0, x.m, x.constants, Csv(NRange(x)), x.fits ? 1 : 0,
                    x.version, x.arithmetic_slots, x.texture_stages);
    std::string err =
        m.measured ? fmt::format("{:.6g},{:.6g},{:.4f},{:.4f},{:.2f},{:.2f},{}", m.error.max_error,
                                 m.error.rms_error, m.error.max_steps(), m.error.rms_steps(),
                                 m.error.levels, m.error.ideal_levels, m.error.largest_step)
                   : std::string(",,,,,,");
    err += m.sphere ? fmt::format(",{:.4f},{:.4f}", m.sphere->max_steps(), m.sphere->rms_steps())
                    : std::string(",,");
    std::string why = !x.fits ? x.reason : m.reason;
    if (m.timings.empty()) {
      out += fmt::format("{},{},,,0,,,,,,,{}\n", head, err, Csv(why));
      continue;
    }
    for (const Timing& t : m.timings) {
      out +=
          fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", head, err, t.engine, t.backend,
                      t.available ? 1 : 0, t.available ? fmt::format("{:.4f}", t.ms_per_mpix) : "",
                      t.available ? fmt::format("{:.4f}", t.median_ms) : "",
                      t.available ? fmt::format("{:.3f}", t.cold_ms) : "",
                      t.available ? fmt::format("{:.3f}", t.compile_ms) : "",
                      t.ratio_to_exact ? fmt::format("{:.3f}", *t.ratio_to_exact) : "",
                      t.matches_reference ? (*t.matches_reference ? "1" : "0") : "",
                      Csv(t.available ? why : t.reason));
    }
  }
  return out;
}

std::string ReportTable(const BenchReport& r) {
  const std::vector<Column> columns = Columns(r);
  std::string out =
      fmt::format("{:<34} {:>5} {:>5} {:>3} {:>8} {:>8} {:>9} {:>4} {:>8} {:>8}", "method", "ver",
                  "slots", "tex", "max(8b)", "rms(8b)", "levels", "jump", "sph max", "sph rms");
  for (const Column& c : columns) out += fmt::format(" {:>18}", c.title + " ms/MP");
  out += "\n";
  for (const MethodResult& m : r.results) {
    const Method& x = m.method;
    std::string ver = x.IsGlsl() ? "glsl" : x.version ? fmt::format("1.{}", x.version % 10) : "-";
    std::string line = fmt::format("{:<34} {:>5} {:>5} {:>3}", x.id, ver,
                                   x.IsGlsl() ? "-" : fmt::format("{}", x.arithmetic_slots),
                                   x.IsGlsl() ? "-" : fmt::format("{}", x.texture_stages));
    if (!x.fits || !m.measured) {
      out += line + "   -- " + (!x.fits ? x.reason : m.reason) + "\n";
      continue;
    }
    line += fmt::format(" {:>8.3g} {:>8.3g} {:>4.0f}/{:<4.0f} {:>4}", m.error.max_steps(),
                        m.error.rms_steps(), m.error.levels, m.error.ideal_levels,
                        m.error.largest_step);
    line += m.sphere
                ? fmt::format(" {:>8.3g} {:>8.3g}", m.sphere->max_steps(), m.sphere->rms_steps())
                : fmt::format(" {:>8} {:>8}", "-", "-");
    for (const Column& c : columns) {
      const Timing* t = Find(m, c.engine, c.backend);
      if (!t)
        line += fmt::format(" {:>18}", "");
      else if (!t->available)
        line += fmt::format(" {:>18}", "unavailable");
      else
        line += fmt::format(
            " {:>18}",
            fmt::format("{:.2f}{}{}", t->ms_per_mpix,
                        t->ratio_to_exact ? fmt::format(" ({:.1f}x)", *t->ratio_to_exact) : "",
                        t->matches_reference && !*t->matches_reference ? "!" : ""));
    }
    out += line + "\n";
  }
  out += fmt::format(
      "max/rms in 8-bit steps (1/255) against x^n in double over the 256 input levels (per-pixel: "
      "every sampled n); levels = distinct 8-bit outputs / those of round(255 x^n); jump = largest "
      "step between neighbouring inputs; sph = the same max/rms over the {} pixels of a rendered "
      "{}x{} sphere (x = N.H as an 8-bit level, per-pixel n top to bottom; README \"Speed "
      "against error\"). Times: median of {} warm runs at {}x{}, ms per megapixel (ratio to the "
      "exact "
      "native pass). '!' = differs from the reference.\n",
      SpherePixelCount(), kSphereSide, kSphereSide, r.options.repeats, r.options.frame_width,
      r.options.frame_height);
  // Cold compiles, apart from the medians: per engine, over the runs that compiled something
  // (a shader whose programs an earlier method already compiled, e.g. `qa` after `fit`, has none).
  for (const Column& c : columns) {
    std::vector<double> compile;
    int programs = 0;
    for (const MethodResult& m : r.results) {
      const Timing* t = Find(m, c.engine, c.backend);
      if (t && t->available && t->programs_compiled > 0) {
        compile.push_back(t->compile_ms);
        programs += t->programs_compiled;
      }
    }
    if (!compile.empty())
      out += fmt::format(
          "Cold compile, {}: median {:.1f} ms per shader over {} cold runs ({} programs, {:.1f} ms "
          "per program on average).\n",
          c.title, Median(compile), compile.size(), programs,
          std::accumulate(compile.begin(), compile.end(), 0.0) / programs);
  }
  for (const MethodResult& m : r.results)
    for (const Timing& t : m.timings)
      if (m.method.family == Family::kExact && t.available && t.draw_ms_per_mpix)
        out += fmt::format(
            "The exact pass on {}: {:.2f} ms/MP for the whole run (textures made, x uploaded, "
            "drawn, read back: what the engines' times include), {:.2f} ms/MP for the draw "
            "alone.\n",
            t.backend, t.ms_per_mpix, *t.draw_ms_per_mpix);
  return out;
}

std::string ChartEngine(const BenchReport& r) {
  for (const char* e : {"fused", "multipass", "reference"})
    for (const MethodResult& m : r.results) {
      const Timing* t = Find(m, e);
      if (t && t->available) return e;
    }
  return "reference";
}

std::vector<ChartPoint> ChartPoints(const BenchReport& r) {
  const std::string engine = ChartEngine(r);
  std::vector<ChartPoint> points;
  for (const MethodResult& m : r.results) {
    if (!m.measured) continue;
    const Timing* t = Find(m, m.method.IsGlsl() ? "native-glsl" : engine,
                           std::string(BackendName(r.options.backends.front())));
    if (!t || !t->available) continue;
    ChartPoint p;
    p.profile = m.method.profile;
    p.native = m.method.IsGlsl();
    p.label = m.method.label + (p.native ? "" : " " + m.method.profile);
    p.error_steps = std::max(kErrorFloor, m.error.max_steps());
    p.ms_per_mpix = t->ms_per_mpix;
    p.slots = m.method.arithmetic_slots + m.method.texture_stages;
    points.push_back(p);
  }
  std::vector<std::string> profiles;
  for (const auto& p : points)
    if (!p.native && std::find(profiles.begin(), profiles.end(), p.profile) == profiles.end())
      profiles.push_back(p.profile);
  for (const auto& profile : profiles) {
    std::vector<size_t> index;
    std::vector<Point> xy, slots;
    for (size_t i = 0; i < points.size(); ++i)
      if (points[i].profile == profile) {
        index.push_back(i);
        xy.push_back({points[i].ms_per_mpix, points[i].error_steps});
        slots.push_back({static_cast<double>(points[i].slots), points[i].error_steps});
      }
    for (size_t k : ParetoFront(xy)) points[index[k]].on_front = true;
    for (size_t k : ParetoFront(slots)) points[index[k]].on_slot_front = true;
  }
  return points;
}

std::string PlotScript(const BenchReport& r, const std::string& png_path) {
  const std::string engine = ChartEngine(r);
  std::vector<ChartPoint> points = ChartPoints(r);
  std::vector<std::string> profiles;
  for (const auto& p : points)
    if (std::find(profiles.begin(), profiles.end(), p.profile) == profiles.end())
      profiles.push_back(p.profile);
  std::string s;
  s += "set terminal pngcairo size 1800,900 noenhanced font ',10'\n";
  s += "set output " + Quote(png_path) + "\n";
  // Data: one block per profile (points) and one per profile front, sorted by time.
  for (size_t i = 0; i < profiles.size(); ++i) {
    s += fmt::format("$p{} << EOD\n", i);
    for (const auto& p : points)
      if (p.profile == profiles[i])
        s += fmt::format("{:.6g} {:.6g} {} {} {}\n", p.error_steps, p.ms_per_mpix, p.slots,
                         Quote(p.on_front || p.native ? p.label : ""),
                         Quote(p.on_slot_front ? p.label : ""));
    s += "EOD\n";
    s += fmt::format("$f{} << EOD\n", i);
    std::vector<const ChartPoint*> front;
    for (const auto& p : points)
      if (p.profile == profiles[i] && p.on_front) front.push_back(&p);
    std::sort(front.begin(), front.end(), [](const ChartPoint* a, const ChartPoint* b) {
      return a->ms_per_mpix < b->ms_per_mpix;
    });
    for (const ChartPoint* p : front)
      s += fmt::format("{:.6g} {:.6g}\n", p->error_steps, p->ms_per_mpix);
    s += "EOD\n";
  }
  const char* kPointTypes[] = {"7", "5", "9", "13", "11"};
  const char* kColours[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e"};
  s += "set multiplot layout 1,2 title " +
       Quote(fmt::format("ps1x bench: x^n, n = {:g} (per-pixel methods over their own n range) | "
                         "{} | {} | {}",
                         r.options.catalog.n, r.renderer.empty() ? "no GL" : r.renderer, r.cpu,
                         r.date)) +
       "\n";
  s += "set logscale xy\nset grid\nset key top left box opaque\n";
  s += "set xlabel 'max error against x^n over the 256 levels, 8-bit steps (log)'\n";
  s += fmt::format(
      "set ylabel 'ms per megapixel (log): {} engine on {} at {}x{}; float passes: native "
      "GLSL'\n",
      engine, BackendName(r.options.backends.front()), r.options.frame_width,
      r.options.frame_height);
  s += "set title 'time against error; lines: Pareto front per profile (ps.1.x methods, "
       "labelled)'\n";
  std::string plot = "plot ";
  for (size_t i = 0; i < profiles.size(); ++i) {
    const bool native = profiles[i] == "native";
    if (i) plot += ", ";
    if (!native)
      plot +=
          fmt::format("$f{} using 1:2 with lines lw 2 lc rgb '{}' notitle, ", i, kColours[i % 5]);
    plot += fmt::format("$p{} using 1:2 with points pt {} ps 1.6 lc rgb '{}' title {}", i,
                        kPointTypes[i % 5], kColours[i % 5],
                        Quote(native ? "native float GLSL (not ps.1.x)" : profiles[i]));
    plot += fmt::format(", $p{} using 1:2:4 with labels offset 0.7,0.4 left font ',8' notitle", i);
  }
  s += plot + "\n";
  // Right: the hardware cost, slots + stages, against the same error (ps.1.x only).
  s += "unset logscale y\nset ytics 1\nset yrange [0:*]\nset offsets 0, 0, 1, 0\nset key bottom "
       "right box opaque\n";
  s += "set ylabel 'arithmetic slots + texture stages (of 8 + 4, ps.1.4: 8 + 6 per phase)'\n";
  s += "set title 'hardware cost against error (ps.1.x; labelled: best error per budget)'\n";
  plot = "plot ";
  bool first = true;
  for (size_t i = 0; i < profiles.size(); ++i) {
    if (profiles[i] == "native") continue;
    if (!first) plot += ", ";
    first = false;
    plot += fmt::format("$p{} using 1:3 with points pt {} ps 1.6 lc rgb '{}' title {}", i,
                        kPointTypes[i % 5], kColours[i % 5], Quote(profiles[i]));
    plot += fmt::format(", $p{} using 1:3:5 with labels offset 0.7,0.4 left font ',8' notitle", i);
  }
  if (!first) s += plot + "\n";
  s += "unset multiplot\n";
  return s;
}

namespace {

namespace fs = std::filesystem;

// Runs `gnuplot SCRIPT` without a shell (posix_spawnp, arguments as given: no name is ever
// interpreted), its output collected for the error message. "" or a reason.
std::string RunGnuplot(const std::string& gnuplot, const std::string& script) {
  int out[2];
  if (pipe(out) != 0) return "cannot start " + gnuplot + ": no pipe";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, out[1], 2);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  std::vector<char*> argv{const_cast<char*>(gnuplot.c_str()), const_cast<char*>(script.c_str()),
                          nullptr};
  pid_t pid = 0;
  int err = posix_spawnp(&pid, gnuplot.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out[1]);
  if (err != 0) {
    close(out[0]);
    return fmt::format("cannot start '{}': {}", gnuplot, std::strerror(err));
  }
  std::string output;
  char buf[512];
  for (ssize_t n; (n = read(out[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    if (output.size() < 4096) output.append(buf, static_cast<size_t>(n));
  }
  close(out[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  std::string first = output.substr(0, output.find('\n'));
  return fmt::format("{} failed (status {}){}", gnuplot,
                     WIFEXITED(status) ? WEXITSTATUS(status) : -1,
                     first.empty() ? "" : ": " + first);
}

}  // namespace

std::string WritePlot(const BenchReport& r, const std::string& png_path,
                      const std::string& gnuplot) {
  std::string ext = fs::path(png_path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".png")
    return fmt::format("cannot write '{}': the chart is a PNG, use a .png name", png_path);
  return WriteAtomicWith(png_path, [&](const std::string& tmp) -> std::string {
    // gnuplot writes to a private name made of digits only (never the user's file name), which
    // is then copied into the temporary file with every write checked.
    static int counter = 0;
    const std::string base =
        (fs::temp_directory_path() /
         fmt::format("ps1x_plot_{}_{}", static_cast<long>(getpid()), counter++))
            .string();
    const std::string chart = base + ".png", script = base + ".gp";
    std::string why = WriteFileAtomic(script, PlotScript(r, chart));
    if (why.empty()) why = RunGnuplot(gnuplot, script);
    std::string bytes, ignored;
    if (why.empty() && !ReadFileLimited(chart, size_t{1} << 28, &bytes, &ignored))
      why = fmt::format("{} wrote no chart", gnuplot);
    if (why.empty()) {
      why = WriteBytes(tmp, bytes.data(), bytes.size());
      if (!why.empty()) why = fmt::format("cannot write '{}': {}", png_path, why);
    }
    std::remove(script.c_str());
    std::remove(chart.c_str());
    return why;
  });
}

}  // namespace ps1x::bench
