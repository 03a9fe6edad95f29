// Renders a scene: build the per-object jobs, run each through one engine session,
// compose the final image. Shared by `ps1x render`, golden cases and the benchmark.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "scene/build.h"
#include "scene/scene.h"

namespace ps1x::scene {

struct RenderOptions {
  BuildOptions build;
  Engine engine = Engine::kMultipass;
  bool keep_stage_images = false;  // for --dump
  // Clip/saturate counts and depth per object (engine::RunRequest::statistics): a plain render
  // (no --dump, no --json summary) leaves them out and writes r0 alone (docs/design.md
  // decision 10).
  bool statistics = true;
  // Called before each object runs: (index among jobs, job count, object name).
  std::function<void(size_t, size_t, const std::string&)> progress;
};

// Where a scene render's wall time went. The engine phases are summed over the objects' runs
// (engine::GlTimes; zero for the reference, whose whole run is `run_ms`).
struct ScenePhases {
  double build_ms = 0;     // rasterize, fit, generate and validate shaders, make maps and inputs
  double run_ms = 0;       // every engine run, wall (the sum of the phases below and the rest)
  double compile_ms = 0;   // GL programs compiled during the runs
  double inputs_ms = 0;    // inputs converted to grid counts
  double upload_ms = 0;    // textures uploaded or cleared
  double draw_ms = 0;      // passes drawn and finished
  double readback_ms = 0;  // results read back
  double counts_ms = 0;    // clip/saturate counts, r0 assembled
  double compose_ms = 0;   // objects pasted into the frame
};

struct SceneRender {
  SceneJobs jobs;
  std::vector<engine::RunOutput> outputs;  // parallel to jobs.jobs
  std::vector<glm::vec4> image;            // composed final colour (reals), row-major
  double milliseconds = 0;                 // all engine runs (= phases.run_ms)
  ScenePhases phases;
};

// Why RenderScene returned nothing: the scene itself is bad (an input error), or an engine
// cannot run one of its objects here (S120).
enum class RenderFailure { kNone, kBadScene, kEngineRefused };

// Diagnostics from building, plus one S120 error naming the object when an engine cannot run;
// `failure` (optional) says which of the two stopped it.
[[nodiscard]] std::optional<SceneRender> RenderScene(const Scene& scene,
                                                     const RenderOptions& options,
                                                     engine::Session& session, Diagnostics* diags,
                                                     RenderFailure* failure = nullptr);

// The same from jobs already built (a benchmark renders one build many times); `jobs` is
// copied into the result. nullopt after an S120 error.
std::optional<SceneRender> RenderJobs(const Scene& scene, const SceneJobs& jobs,
                                      const RenderOptions& options, engine::Session& session,
                                      Diagnostics* diags);

// Banding measure, inside one object's highlight: the pixels whose exact colour's
// brightest channel is within `highlight_fraction` of the object's exact peak. Banding is a
// smooth gradient broken into flat bands with jumps between them, so it is measured against the
// exact image over the same pixels, in 8-bit levels of the red, green and blue channels:
// - distinct levels rendered vs exact (banded output has fewer);
// - the largest excess step: max over horizontally or vertically adjacent highlight pixels of
//   |step rendered - step exact| (a smooth gradient has small steps in both images; a band
//   edge is a jump the exact image does not have; a wrinkled normal map's real jumps are in both).
struct Banding {
  int64_t highlight_pixels = 0;
  int distinct_levels = 0;        // rendered, in the highlight
  int distinct_levels_exact = 0;  // exact, same pixels
  int largest_excess_step = 0;
  double mean_excess_step = 0;  // over adjacent pairs in the highlight
};
Banding MeasureBanding(const SceneJobs& jobs, int object, const std::vector<glm::vec4>& image,
                       const std::vector<glm::vec4>& exact, float highlight_threshold = 0.1f);

}  // namespace ps1x::scene
