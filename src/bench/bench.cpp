#include "bench/bench.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <memory>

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

// Progress steps of one method: a float pass is timed once per backend; a ps.1.x method is
// swept once, then the reference timed once and each GL engine on every backend.
int StepsOf(const BenchOptions& o, bool glsl) {
  const int backends = static_cast<int>(o.backends.size());
  if (glsl) return backends;
  int steps = 1;
  for (Engine e : o.engines) steps += e == Engine::kReference ? 1 : backends;
  return steps;
}

// Times the pass on one backend; the first backend's call also measures its error.
void RunGlslMethod(const BenchOptions& o, NativePass* native, const std::string& why_none,
                   const std::string& backend, bool measure, MethodResult* r) {
  const Method& m = r->method;
  const double n = m.ns.front();
  // Timed first, so that its first run is the cold one (the program compiles there).
  if (native) {
    // The native passes are cheap and every ratio divides by the exact one: time them longer.
    BenchOptions longer = o;
    longer.warmup = std::max(o.warmup, 2);
    longer.repeats = std::max(o.repeats, 15);
    std::vector<float> frame = FrameXs(o.frame_width, o.frame_height);
    Timing t = TimeRuns("native-glsl", longer, [&](OneRun* one, std::string* why) {
      NativeRun run;
      if (!native->Run(m.glsl_expression, n, frame, o.frame_width, o.frame_height, &run, why))
        return false;
      one->ms = run.milliseconds;
      one->compile_ms = run.compile_milliseconds;
      one->compiled = run.compile_milliseconds > 0 ? 1 : 0;
      one->draw_ms = run.draw_milliseconds;
      return true;
    });
    t.backend = backend;
    r->timings.push_back(t);
  } else {
    Timing t;
    t.engine = "native-glsl";
    t.backend = backend;
    t.reason = why_none;
    r->timings.push_back(t);
  }
  if (!measure) return;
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

  // The sphere: the pass run on every pixel's own x (rendered where GL is; otherwise each
  // pixel's value is the sweep's at its level, the same float expression).
  const std::vector<SpherePixel> sphere = SpherePixels(kSphereSide, 1);
  std::vector<float> sphere_x;
  for (const SpherePixel& px : sphere)
    sphere_x.push_back(px.covered ? static_cast<float>(px.level) / 255.0f : 0.0f);
  std::vector<float> shown;
  NativeRun run;
  std::string why;
  if (native && r->error_source == "native-glsl" &&
      native->Run(m.glsl_expression, n, sphere_x, kSphereSide, kSphereSide, &run, &why)) {
    shown = run.values;
    r->sphere_source = "native-glsl";
  } else {
    for (const SpherePixel& px : sphere) shown.push_back(values[static_cast<size_t>(px.level)]);
    r->sphere_source = "cpu-float";
  }
  std::vector<Sample> on_sphere;
  for (size_t i = 0; i < sphere.size(); ++i)
    if (sphere[i].covered)
      on_sphere.push_back({shown[i], std::pow(sphere[i].level / 255.0, n), Unorm8(shown[i]), 0});
  r->sphere = MeasureImageError(on_sphere);
}

struct Prepared {
  Program program;
  Plan plan;
  const Profile* profile = nullptr;
};

struct BackendSession {
  std::string backend;
  engine::Session* session = nullptr;
};

// The error sweep and the sphere on the reference, then the timings: the reference once, each
// GL engine on every backend.
void RunPs1xMethod(const BenchOptions& o, const std::vector<BackendSession>& sessions,
                   const Progress& progress, int* done, int total, MethodResult* r) {
  engine::Session* session = sessions.front().session;
  const int steps = StepsOf(o, false);
  const Method& m = r->method;
  Prepared p;
  p.profile = FindBuiltinProfile(m.profile);
  ParseResult parsed = Parse(m.shader, m.id);
  ValidationResult v;
  if (parsed.program) v = Validate(*parsed.program, p.profile);
  if (!parsed.program || !v.valid() || !v.report.plan || !p.profile) {
    r->reason = "the shader does not validate";
    *done += steps;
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
  auto oracle = session->Run(Engine::kReference, req, &why);
  ++*done;
  if (!oracle) {
    r->reason = why;
    *done += steps - 1;
    return;
  }
  // r0.r (a count, or a real under `float`) at input level k of exponent row `row`.
  auto sample = [&](double c, int k, int row, int group) {
    return Sample{p.profile->IsFloat() ? c : c / p.profile->grid_denominator,
                  std::pow(k / 255.0, m.ns[static_cast<size_t>(row)]),
                  RegisterToUnorm8(c, *p.profile), group};
  };
  std::vector<Sample> samples;
  const auto& vals = oracle->result.r0.values;
  for (int row = 0; row < rows; ++row)
    for (int k = 0; k < kSweepLevels; ++k)
      samples.push_back(sample(vals[static_cast<size_t>(row * kSweepLevels + k)].r, k, row, row));
  r->error = MeasureError(samples);
  r->measured = true;
  r->error_source = "reference";

  // The sphere, rendered on the oracle: each covered pixel runs the method on its own x and n.
  progress(*done, total, m.id + " sphere");
  const std::vector<SpherePixel> sphere = SpherePixels(kSphereSide, rows);
  ShaderInputs sphere_inputs = MakeSphereInputs(m, sphere, kSphereSide);
  engine::RunRequest sreq = req;
  sreq.inputs = &sphere_inputs;
  if (auto shown = session->Run(Engine::kReference, sreq, &why)) {
    std::vector<Sample> on_sphere;
    const auto& sv = shown->result.r0.values;
    for (size_t i = 0; i < sphere.size(); ++i)
      if (sphere[i].covered)
        on_sphere.push_back(sample(sv[i].r, sphere[i].level, sphere[i].row, 0));
    r->sphere = MeasureImageError(on_sphere);
    r->sphere_source = "reference";
  }

  ShaderInputs frame = MakeInputs(m, o.frame_width, o.frame_height);
  for (const BackendSession& b : sessions)
    for (Engine e : o.engines) {
      const bool gl = e != Engine::kReference;
      if (!gl && b.session != session) continue;  // the reference uses no GL: timed once
      progress(*done, total,
               fmt::format("{} {}{}", m.id, EngineName(e), gl ? " on " + b.backend : ""));
      engine::RunRequest treq = req;
      treq.inputs = &frame;
      Timing t = TimeRuns(std::string(EngineName(e)), o, [&](OneRun* one, std::string* w) {
        auto out = b.session->Run(e, treq, w);
        if (!out) return false;
        one->ms = out->milliseconds;
        one->compile_ms = out->compile_milliseconds;
        one->compiled = out->programs_compiled;
        return true;
      });
      if (gl) t.backend = b.backend;
      if (t.available && gl) {
        std::string w;
        auto run = b.session->Run(e, req, &w);
        t.matches_reference = run && run->result.r0.values.size() == vals.size() &&
                              std::equal(vals.begin(), vals.end(), run->result.r0.values.begin());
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
  base.catalog.designs = {"split"};  // each design runs two exhaustive searches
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
    if (m.fits) total += StepsOf(o, m.IsGlsl());
  for (Method& m : catalog) {
    MethodResult r;
    r.method = std::move(m);
    report.results.push_back(std::move(r));
  }
  int done = 0;

  // The float GLSL passes first, each backend in its own context, released before the engines'
  // sessions make theirs (a GL context is an object passed in, never shared state).
  for (size_t bi = 0; bi < o.backends.size(); ++bi) {
    const std::string backend(BackendName(o.backends[bi]));
    std::string why_none;
    std::unique_ptr<NativePass> native = NativePass::Create(
        o.backends[bi] == Backend::kEgl ? Backend::kEgl : Backend::kOsMesa, &why_none);
    if (native && report.renderer.empty()) report.renderer = native->Renderer();
    for (MethodResult& r : report.results) {
      if (!r.method.fits || !r.method.IsGlsl()) continue;
      progress(done, total, r.method.id + " on " + backend);
      RunGlslMethod(o, native.get(), why_none, backend, bi == 0, &r);
      ++done;
    }
  }
  for (const MethodResult& r : report.results)
    if (r.method.family == Family::kExact)
      for (const Timing& t : r.timings)
        if (t.available) report.exact_by_backend[t.backend] = t.ms_per_mpix;
  const std::string first(BackendName(o.backends.front()));
  if (report.exact_by_backend.count(first))
    report.exact_ms_per_mpix = report.exact_by_backend[first];

  std::vector<std::unique_ptr<engine::Session>> owned;
  std::vector<BackendSession> sessions;
  for (Backend b : o.backends) {
    owned.push_back(std::make_unique<engine::Session>(b));
    sessions.push_back({std::string(BackendName(b)), owned.back().get()});
  }
  for (MethodResult& r : report.results) {
    if (!r.method.fits || r.method.IsGlsl()) continue;
    RunPs1xMethod(o, sessions, progress, &done, total, &r);
  }
  if (report.renderer.empty()) report.renderer = sessions.front().session->RendererDescription();
  for (MethodResult& r : report.results)
    for (Timing& t : r.timings) {
      // The reference has no backend: its ratio is to the first backend's exact pass.
      auto it = report.exact_by_backend.find(t.backend.empty() ? first : t.backend);
      if (t.available && it != report.exact_by_backend.end() && it->second > 0)
        t.ratio_to_exact = t.ms_per_mpix / it->second;
    }
  progress(total, total, "done");
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace ps1x::bench
