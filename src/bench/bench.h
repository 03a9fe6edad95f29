// The benchmark run: every method of the catalogue, its error over the sweep and its
// time per megapixel on each engine, plus the exact native pass measured in the same process so
// that ratios compare numbers taken under the same load.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bench/measure.h"
#include "bench/methods.h"
#include "engine/engine.h"

namespace ps1x::bench {

struct BenchOptions {
  CatalogOptions catalog;
  std::vector<Engine> engines = {Engine::kReference, Engine::kMultipass, Engine::kFused};
  // GL backends the GL engines and native passes are timed on; the first also draws the chart.
  std::vector<Backend> backends = {Backend::kOsMesa};
  int repeats = 7;  // timed runs after the warm-up; the median is reported
  int warmup = 1;   // untimed runs after the cold one
  int frame_width = 512, frame_height = 512;
  bool quick = false;
};

// The settings of `--quick`: one m, two profiles, small frames, few repeats.
BenchOptions QuickOptions(BenchOptions base);

struct Timing {
  std::string engine;   // "reference", "multipass", "fused", or "native-glsl"
  std::string backend;  // "osmesa" or "egl" ("" for the reference: no GL)
  bool available = false;
  std::string reason;  // why not, when unavailable
  int runs = 0;
  double median_ms = 0;    // per frame, warm
  double ms_per_mpix = 0;  // median_ms / megapixels
  double cold_ms = 0;      // the first run, compiles included
  double compile_ms = 0;   // of which compiling programs
  int programs_compiled = 0;
  std::optional<double> ratio_to_exact;    // ms_per_mpix / exact's, same process and backend
  std::optional<bool> matches_reference;   // GL engines: sweep output bit-identical
  std::optional<double> draw_ms_per_mpix;  // native passes: the draw alone, median
};

struct MethodResult {
  Method method;
  bool measured = false;     // the error sweep ran
  std::string error_source;  // "reference" (ps.1.x: the oracle), "native-glsl", "cpu-float"
  std::string reason;        // when not measured
  ErrorStats error;
  std::optional<ImageError> sphere;  // over the rendered sphere (methods.h SpherePixels)
  std::string sphere_source;         // what rendered it: "reference", "native-glsl", "cpu-float"
  std::vector<Timing> timings;
};

struct BenchReport {
  BenchOptions options;
  std::vector<MethodResult> results;
  std::string renderer;                     // the GL stack (empty without one)
  std::string date;                         // UTC, ISO 8601
  std::string cpu;                          // model name from /proc/cpuinfo
  double seconds = 0;                       // wall time of the whole run
  std::optional<double> exact_ms_per_mpix;  // on the first backend
  std::map<std::string, double> exact_by_backend;
};

// Called before each step: done of total, and what comes next.
using Progress = std::function<void(int done, int total, const std::string& what)>;

// Never throws; engines that cannot run here yield timings with available = false.
BenchReport RunBench(const BenchOptions& options, const Progress& progress);

}  // namespace ps1x::bench
