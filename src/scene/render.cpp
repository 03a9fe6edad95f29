#include "scene/render.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <tuple>

namespace ps1x::scene {

namespace {

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

void AddRun(const engine::RunOutput& run, ScenePhases* p) {
  p->run_ms += run.milliseconds;
  p->compile_ms += run.compile_milliseconds;
  p->inputs_ms += run.gl_times.inputs_ms;
  p->upload_ms += run.gl_times.upload_ms;
  p->draw_ms += run.gl_times.draw_ms;
  p->readback_ms += run.gl_times.readback_ms;
  p->counts_ms += run.gl_times.counts_ms;
}

// Runs every job on the engine into out->outputs; false after an S120 error.
bool RunJobs(const Scene& scene, const RenderOptions& options, engine::Session& session,
             SceneRender* out, Diagnostics* diags, RenderFailure* failure) {
  for (size_t j = 0; j < out->jobs.jobs.size(); ++j) {
    const ObjectJob& job = out->jobs.jobs[j];
    if (options.progress) options.progress(j, out->jobs.jobs.size(), job.name);
    engine::RunRequest req;
    req.program = &job.program;
    req.plan = &job.plan;
    req.profile = &job.profile;
    req.inputs = &job.inputs;
    req.options.keep_stage_images = options.keep_stage_images;
    req.statistics = options.statistics;
    std::string why;
    auto run = session.Run(options.engine, req, &why);
    if (!run) {
      diags->push_back({Severity::kError,
                        "S120",
                        scene.file,
                        {},
                        fmt::format("objects[{}] ({}): engine {}: {}", job.object, job.name,
                                    EngineName(options.engine), why)});
      *failure = RenderFailure::kEngineRefused;
      return false;
    }
    AddRun(*run, &out->phases);
    out->outputs.push_back(std::move(*run));
  }
  return true;
}

// Runs the jobs of out->jobs and composes the image.
bool RunAndCompose(const Scene& scene, const RenderOptions& options, engine::Session& session,
                   SceneRender* out, Diagnostics* diags, RenderFailure* failure) {
  if (!RunJobs(scene, options, session, out, diags, failure)) return false;
  const auto start = std::chrono::steady_clock::now();
  std::vector<RunResult> finals(out->outputs.size());  // r0 alone: stage images stay put
  for (size_t j = 0; j < finals.size(); ++j) {
    finals[j].grid_denominator = out->outputs[j].result.grid_denominator;
    finals[j].r0 = out->outputs[j].result.r0;
  }
  out->image = Compose(out->jobs, finals);
  out->phases.compose_ms = MsSince(start);
  out->milliseconds = out->phases.run_ms;
  return true;
}

}  // namespace

std::optional<SceneRender> RenderJobs(const Scene& scene, const SceneJobs& jobs,
                                      const RenderOptions& options, engine::Session& session,
                                      Diagnostics* diags) {
  SceneRender out;
  out.jobs = jobs;
  RenderFailure ignored = RenderFailure::kNone;
  if (!RunAndCompose(scene, options, session, &out, diags, &ignored)) return std::nullopt;
  return out;
}

std::optional<SceneRender> RenderScene(const Scene& scene, const RenderOptions& options,
                                       engine::Session& session, Diagnostics* diags,
                                       RenderFailure* failure) {
  RenderFailure ignored = RenderFailure::kNone;
  if (!failure) failure = &ignored;
  *failure = RenderFailure::kNone;
  const auto build_start = std::chrono::steady_clock::now();
  auto jobs = BuildScene(scene, options.build, diags);
  if (!jobs) {
    *failure = RenderFailure::kBadScene;
    return std::nullopt;
  }
  SceneRender out;
  out.phases.build_ms = MsSince(build_start);
  out.jobs = std::move(*jobs);
  if (!RunAndCompose(scene, options, session, &out, diags, failure)) return std::nullopt;
  return out;
}

namespace {
int To8(float v) {
  return static_cast<int>(std::clamp(std::floor(v * 255.0f + 0.5f), 0.0f, 255.0f));
}
}  // namespace

Banding MeasureBanding(const SceneJobs& jobs, int object, const std::vector<glm::vec4>& image,
                       const std::vector<glm::vec4>& exact, float highlight_fraction) {
  Banding b;
  const int w = jobs.width, h = jobs.height;
  auto at = [&](int x, int y) { return static_cast<size_t>(y * w + x); };
  auto bright = [&](const glm::vec4& c) { return std::max({c.r, c.g, c.b}); };
  float peak = 0;
  for (size_t i = 0; i < jobs.owner.size(); ++i)
    if (jobs.owner[i] == object) peak = std::max(peak, bright(exact[i]));
  auto in_highlight = [&](int x, int y) {
    size_t i = at(x, y);
    return jobs.owner[i] == object && bright(exact[i]) >= peak * (1.0f - highlight_fraction);
  };
  std::set<std::tuple<int, int, int>> levels, levels_exact;
  double excess_sum = 0;
  int64_t pairs = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!in_highlight(x, y)) continue;
      const glm::vec4 &c = image[at(x, y)], &e = exact[at(x, y)];
      ++b.highlight_pixels;
      levels.insert({To8(c.r), To8(c.g), To8(c.b)});
      levels_exact.insert({To8(e.r), To8(e.g), To8(e.b)});
      for (auto [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        int nx = x + dx, ny = y + dy;
        if (nx >= w || ny >= h || !in_highlight(nx, ny)) continue;
        const glm::vec4 &cn = image[at(nx, ny)], &en = exact[at(nx, ny)];
        int excess = 0;
        for (int ch = 0; ch < 3; ++ch)
          excess =
              std::max(excess, std::abs((To8(cn[ch]) - To8(c[ch])) - (To8(en[ch]) - To8(e[ch]))));
        b.largest_excess_step = std::max(b.largest_excess_step, excess);
        excess_sum += excess;
        ++pairs;
      }
    }
  b.distinct_levels = static_cast<int>(levels.size());
  b.distinct_levels_exact = static_cast<int>(levels_exact.size());
  b.mean_excess_step = pairs ? excess_sum / static_cast<double>(pairs) : 0.0;
  return b;
}

}  // namespace ps1x::scene
