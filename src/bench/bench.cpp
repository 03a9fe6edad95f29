#include "bench/bench.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>

#include "asm/parser.h"
#include "bench/native_pass.h"
#include "reference/interpreter.h"
#include "validate/validate.h"

namespace ps1x::bench {

namespace {

std::string UtcNow() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  return "unknown";
}

// One run of something timed: its wall time, its compile share, programs compiled.
struct OneRun {
  double ms = 0;
  std::optional<double> draw_ms;
  double compile_ms = 0;
  int compiled = 0;
};
using RunOnce = std::function<bool(OneRun*, std::string*)>;

// Cold run, untimed warm-ups, then the median of `repeats` warm runs.
Timing TimeRuns(const std::string& engine, const BenchOptions& o, const RunOnce& run) {
  Timing t;
  t.engine = engine;
  OneRun r;
  if (!run(&r, &t.reason)) return t;
  t.cold_ms = r.ms;
  t.compile_ms = r.compile_ms;
  t.programs_compiled = r.compiled;
  for (int i = 0; i < o.warmup; ++i)
    if (!run(&r, &t.reason)) return t;
  std::vector<double> ms, draw;
  for (int i = 0; i < std::max(1, o.repeats); ++i) {
    if (!run(&r, &t.reason)) return t;
    ms.push_back(r.ms);
    if (r.draw_ms) draw.push_back(*r.draw_ms);
  }
  t.available = true;
  t.reason.clear();
  t.runs = static_cast<int>(ms.size());
  t.median_ms = Median(ms);
  const double mpix = static_cast<double>(o.frame_width) * o.frame_height / 1e6;
  t.ms_per_mpix = t.median_ms / mpix;
  if (!draw.empty()) t.draw_ms_per_mpix = Median(draw) / mpix;
  return t;
}

// x of pixel column c of a width-wide frame: the sweep texel nearest sampling reads there
// (reference/sampling.h: i = floor(u N) with u = (c + 0.5) / width in float).
float FrameX(int column, int width) {
  float u = (static_cast<float>(column) + 0.5f) / static_cast<float>(width);
  int k = std::clamp(static_cast<int>(std::floor(u * kSweepLevels)), 0, kSweepLevels - 1);
  return static_cast<float>(k) / 255.0f;
}

std::vector<float> FrameXs(int width, int height) {
  std::vector<float> xs;
  xs.reserve(static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int c = 0; c < width; ++c) xs.push_back(FrameX(c, width));
  return xs;
}

void RunGlslMethod(const BenchOptions& o, NativePass* native, const std::string& why_none,
                   MethodResult* r) {
  const Method& m = r->method;
  const double n = m.ns.front();
  // Timed first, so that its first run is the cold one (the program compiles there).
  if (native) {
    // The native passes are cheap and every ratio divides by the exact one: time them longer.
    BenchOptions longer = o;
    longer.warmup = std::max(o.warmup, 2);
    longer.repeats = std::max(o.repeats, 15);
    std::vector<float> frame = FrameXs(o.frame_width, o.frame_height);
    r->timings.push_back(TimeRuns("native-glsl", longer, [&](OneRun* one, std::string* why) {
      NativeRun run;
      if (!native->Run(m.glsl_expression, n, frame, o.frame_width, o.frame_height, &run, why))
        return false;
      one->ms = run.milliseconds;
      one->compile_ms = run.compile_milliseconds;
      one->compiled = run.compile_milliseconds > 0 ? 1 : 0;
      one->draw_ms = run.draw_milliseconds;
      return true;
    }));
  } else {
    Timing t;
    t.engine = "native-glsl";
    t.reason = why_none;
    r->timings.push_back(t);
  }
  std::vector<float> xs = FrameXs(kSweepLevels, 1);
  std::vector<float> values;
  if (native) {
    NativeRun run;
    std::string why;
    if (native->Run(m.glsl_expression, n, xs, kSweepLevels, 1, &run, &why)) {
      values = run.values;
      r->error_source = "native-glsl";
    } else {
      r->reason = why;
    }
  }
  if (values.empty()) {  // no GL here: the same expression in C++ float, for the error only
    for (float x : xs) {
      float fn = static_cast<float>(n);
      values.push_back(m.family == Family::kExact ? std::pow(x, fn) : x / (fn - fn * x + x));
    }
    r->error_source = "cpu-float";
  }
  std::vector<Sample> samples;
  for (size_t k = 0; k < values.size(); ++k) {
    double x = static_cast<double>(k) / 255.0;
    samples.push_back({values[k], std::pow(x, n), Unorm8(values[k]), 0});
  }
  r->error = MeasureError(samples);
  r->measured = true;
}

struct Prepared {
  Program program;
  Plan plan;
  const Profile* profile = nullptr;
};

void RunPs1xMethod(const BenchOptions& o, engine::Session* session, const Progress& progress,
                   int* done, int total, MethodResult* r) {
  const Method& m = r->method;
  Prepared p;
  p.profile = FindBuiltinProfile(m.profile);
  ParseResult parsed = Parse(m.shader, m.id);
  ValidationResult v;
  if (parsed.program) v = Validate(*parsed.program, p.profile);
  if (!parsed.program || !v.valid() || !v.report.plan || !p.profile) {
    r->reason = "the shader does not validate";
    *done += 1 + static_cast<int>(o.engines.size());
    return;
  }
  p.program = std::move(*parsed.program);
  p.plan = std::move(*v.report.plan);

  // The error sweep, on the oracle (every engine must be bit-identical to it).
  progress(*done, total, m.id + " sweep");
  const int rows = static_cast<int>(m.ns.size());
  ShaderInputs sweep = MakeInputs(m, kSweepLevels, rows);
  engine::RunRequest req;
  req.program = &p.program;
  req.plan = &p.plan;
  req.profile = p.profile;
  req.inputs = &sweep;
  req.options.keep_stage_images = false;
  std::string why;
  auto oracle = session->Run(engine::EngineKind::kReference, req, &why);
  ++*done;
  if (!oracle) {
    r->reason = why;
    *done += static_cast<int>(o.engines.size());
    return;
  }
  std::vector<Sample> samples;
  const auto& vals = oracle->result.r0.values;
  for (int row = 0; row < rows; ++row)
    for (int k = 0; k < kSweepLevels; ++k) {
      double c = vals[static_cast<size_t>(row * kSweepLevels + k)].r;
      double real = p.profile->IsFloat() ? c : c / p.profile->grid_denominator;
      samples.push_back({real, std::pow(k / 255.0, m.ns[static_cast<size_t>(row)]),
                         RegisterToUnorm8(c, *p.profile), row});
    }
  r->error = MeasureError(samples);
  r->measured = true;
  r->error_source = "reference";

  ShaderInputs frame = MakeInputs(m, o.frame_width, o.frame_height);
  for (engine::EngineKind e : o.engines) {
    progress(*done, total, fmt::format("{} {}", m.id, engine::EngineName(e)));
    engine::RunRequest treq = req;
    treq.inputs = &frame;
    Timing t = TimeRuns(std::string(engine::EngineName(e)), o, [&](OneRun* one, std::string* w) {
      auto out = session->Run(e, treq, w);
      if (!out) return false;
      one->ms = out->milliseconds;
      one->compile_ms = out->compile_milliseconds;
      one->compiled = out->programs_compiled;
      return true;
    });
    if (t.available && e != engine::EngineKind::kReference) {
      std::string w;
      auto gl = session->Run(e, req, &w);
      t.matches_reference = gl && gl->result.r0.values.size() == vals.size() &&
                            std::equal(vals.begin(), vals.end(), gl->result.r0.values.begin());
    }
    r->timings.push_back(t);
    ++*done;
  }
}

}  // namespace

BenchOptions QuickOptions(BenchOptions base) {
  base.quick = true;
  base.catalog.ms = {8};
  base.catalog.profiles = {"nv2x", "r200"};
  base.catalog.per_pixel_rows = 4;
  base.catalog.lut2d_step = 32;
  base.repeats = std::min(base.repeats, 3);
  base.warmup = 1;
  base.frame_width = base.frame_height = 128;
  return base;
}

BenchReport RunBench(const BenchOptions& o, const Progress& progress_in) {
  const auto start = std::chrono::steady_clock::now();
  Progress progress = progress_in ? progress_in : [](int, int, const std::string&) {};
  BenchReport report;
  report.options = o;
  report.date = UtcNow();
  report.cpu = CpuModel();
  progress(0, 1, "building the methods");
  std::vector<Method> catalog = BuildCatalog(o.catalog);
  int total = 0;
  for (const Method& m : catalog)
    if (m.fits) total += m.IsGlsl() ? 1 : 1 + static_cast<int>(o.engines.size());
  for (Method& m : catalog) report.results.push_back({std::move(m), false, "", "", {}, {}});
  int done = 0;

  // The float GLSL passes first, in their own context, released before the engines' session
  // makes its own current (a GL context is an object passed in, never shared state).
  {
    std::string why_none;
    std::unique_ptr<NativePass> native = NativePass::Create(
        o.backend == engine::BackendKind::kEgl ? gl::Backend::kEgl : gl::Backend::kOsMesa,
        &why_none);
    if (native) report.renderer = native->Renderer();
    for (MethodResult& r : report.results) {
      if (!r.method.fits || !r.method.IsGlsl()) continue;
      progress(done, total, r.method.id);
      RunGlslMethod(o, native.get(), why_none, &r);
      ++done;
    }
  }
  for (const MethodResult& r : report.results)
    if (r.method.family == Family::kExact && !r.timings.empty() && r.timings[0].available)
      report.exact_ms_per_mpix = r.timings[0].ms_per_mpix;

  engine::Session session(o.backend);
  for (MethodResult& r : report.results) {
    if (!r.method.fits || r.method.IsGlsl()) continue;
    RunPs1xMethod(o, &session, progress, &done, total, &r);
  }
  if (report.renderer.empty()) report.renderer = session.RendererDescription();
  for (MethodResult& r : report.results)
    for (Timing& t : r.timings)
      if (t.available && report.exact_ms_per_mpix && *report.exact_ms_per_mpix > 0)
        t.ratio_to_exact = t.ms_per_mpix / *report.exact_ms_per_mpix;
  progress(total, total, "done");
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace ps1x::bench
