// `ps1x render SCENE.json`: the scene's objects through one engine, composed into one image,
// with per-object dumps and, with --compare-exact, the error against exact pow and a banding
// measure.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/common.hpp>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "common/atomic_file.h"
#include "common/parse_number.h"
#include "engine/dump.h"
#include "engine/engine.h"
#include "image/compare.h"
#include "image/image_io.h"
#include "profile/profile.h"
#include "scene/render.h"
#include "scene/scene.h"

namespace ps1x::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct RenderFlags {
  std::string scene, output, engine, profile, dump, backend = "osmesa", size;
  bool force = false, json = false, compare_exact = false;
};

// The composed colour. 8-bit files get RGB only: r0.a is whatever the shader left there (the
// generated Phong shader leaves (N.H)^n for inspection), and as PNG alpha it would hide the
// picture; EXR keeps all four channels.
FloatImage ToImage(const std::vector<glm::vec4>& px, int w, int h, int channels = 3) {
  FloatImage img;
  img.width = w;
  img.height = h;
  img.channels = channels;
  img.pixels.reserve(px.size() * static_cast<size_t>(channels));
  for (const auto& p : px)
    for (int c = 0; c < channels; ++c) img.pixels.push_back(p[c]);
  return img;
}

std::string Sanitize(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

std::string WithSuffix(const std::string& path, const std::string& suffix, const std::string& ext) {
  fs::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix + ext)).string();
}

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

void PrintDiagnostics(const Diagnostics& diags) {
  for (const auto& d : diags) fmt::print(stderr, "{}\n", FormatDiagnostic(d));
}

// "[3/16] what name" on one rewritten line of a terminal's stderr; nothing elsewhere.
struct ProgressLine {
  bool tty = isatty(fileno(stderr)) != 0;
  void Show(size_t i, size_t n, const std::string& what) const {
    if (!tty) return;
    fmt::print(stderr, "\r\033[K[{}/{}] {}", i + 1, n, what);
    std::fflush(stderr);
  }
  void Clear() const {
    if (tty) fmt::print(stderr, "\r\033[K");
  }
};

struct Setup {
  Engine engine = Engine::kMultipass;
  Backend backend = Backend::kOsMesa;
  std::string dump_root;  // where the dumps are written (the claimed --dump folder)
};

// Flags checked against the loaded scene (which --size overrides); "" or the usage error.
std::string CheckFlags(const RenderFlags& f, scene::Scene* scene, Setup* setup) {
  if (!f.size.empty()) {
    int w = 0, h = 0;
    if (!ParseSize(f.size, 8192, &w, &h))
      return fmt::format("--size: expected WxH with each side 1..8192, found '{}'", f.size);
    scene->width = w;
    scene->height = h;
  }
  const std::string engine_name = f.engine.empty() ? scene->engine : f.engine;
  auto engine = ParseEngine(engine_name);
  if (!engine)
    return fmt::format("--engine: expected reference, multipass or fused, found '{}'", engine_name);
  auto backend = ParseBackend(f.backend);
  if (!backend) return fmt::format("--backend: expected osmesa or egl, found '{}'", f.backend);
  setup->engine = *engine;
  setup->backend = *backend;
  if (!f.output.empty()) {
    std::string ext = fs::path(f.output).extension().string();
    if (ext != ".png" && ext != ".exr" && ext != ".tif" && ext != ".tiff")
      return fmt::format("-o: expected a .png, .tif or .exr file, found '{}'", f.output);
  }
  if (!f.profile.empty()) {  // a flag value: its own error, not the scene's
    Diagnostics pd;
    if (!ResolveProfile(f.profile, &pd))
      return "--profile: " + (pd.empty()           ? "cannot use '" + f.profile + "'"
                              : pd[0].file.empty() ? pd[0].message
                                                   : FormatDiagnostic(pd[0]));
  }
  return "";
}

// Banding and the error against exact pow over one generated Phong object's pixels.
void AddExactComparison(const scene::SceneRender& render, const scene::ObjectJob& job,
                        const std::vector<glm::vec4>& exact, json* o) {
  scene::Banding b = scene::MeasureBanding(render.jobs, job.object, render.image, exact);
  double max_err = 0, sum = 0;
  int64_t n = 0;
  for (size_t p = 0; p < exact.size(); ++p) {
    if (render.jobs.owner[p] != job.object) continue;
    for (int c = 0; c < 3; ++c) {
      // What an 8-bit target holds: the rendered value clamped to [0,1] (r200's range is +-8).
      double e = std::fabs(std::clamp(double(render.image[p][c]), 0.0, 1.0) - double(exact[p][c]));
      max_err = std::max(max_err, e);
      sum += e;
    }
    ++n;
  }
  (*o)["banding"] = {
      {"highlight_pixels", b.highlight_pixels},
      {"distinct_levels", b.distinct_levels},
      {"distinct_levels_exact", b.distinct_levels_exact},
      {"level_ratio",
       b.distinct_levels_exact ? double(b.distinct_levels) / b.distinct_levels_exact : 0.0},
      {"largest_excess_step_8bit", b.largest_excess_step},
      {"mean_excess_step_8bit", b.mean_excess_step}};
  (*o)["error_vs_exact"] = {{"max", max_err},
                            {"max_8bit_steps", max_err * 255},
                            {"mean", n ? sum / (3.0 * double(n)) : 0.0}};
}

json ObjectSummary(const RenderFlags& f, const scene::SceneRender& render, size_t j,
                   const std::vector<glm::vec4>& exact) {
  const auto& job = render.jobs.jobs[j];
  const auto& out = render.outputs[j];
  json o{{"index", job.object},
         {"name", job.name},
         {"profile", job.profile.name},
         {"shader", job.shader_origin},
         {"covered_pixels", job.covered},
         {"rect", {job.rect.x, job.rect.y, job.rect.width, job.rect.height}},
         {"stages", out.result.stages.size()},
         {"textures", job.textures_built},
         {"milliseconds", out.milliseconds},
         {"totals", engine::CountsJson(out.result.totals)}};
  if (f.compare_exact && job.generated_phong) AddExactComparison(render, job, exact, &o);
  return o;
}

// One object's folder: its stage registers over its rectangle (the manifest records where the
// rectangle lies in the frame) and its shader.
std::string WriteObjectDump(const RenderFlags& f, const Setup& setup,
                            const scene::SceneRender& render, size_t j) {
  const auto& job = render.jobs.jobs[j];
  std::string dir =
      (fs::path(setup.dump_root) / fmt::format("{:02d}_{}", job.object, Sanitize(job.name)))
          .string();
  engine::DumpRequest req;
  req.program = &job.program;
  req.profile = &job.profile;
  req.run = &render.outputs[j].result;
  req.extra = {{"scene", f.scene},
               {"object", job.name},
               {"shader", job.shader_origin},
               {"engine", EngineName(setup.engine)},
               {"backend", BackendName(setup.backend)},
               {"frame_size", {render.jobs.width, render.jobs.height}},
               {"frame_rect", {job.rect.x, job.rect.y, job.rect.width, job.rect.height}}};
  std::string why = engine::WriteDump(dir, req, nullptr);
  if (why.empty()) why = WriteFileAtomic((fs::path(dir) / "shader.psh").string(), job.shader_text);
  return why;
}

// The final image and, with --compare-exact, the exact image and its error maps; "" or why not.
// -o and the exact image join `outputs`: they appear together with the dumps or not at all.
std::string WriteImages(const RenderFlags& f, const scene::SceneRender& render,
                        const std::vector<glm::vec4>& exact, OutputBatch* outputs, json* files) {
  const int w = render.jobs.width, h = render.jobs.height;
  bool exr = fs::path(f.output).extension() == ".exr";
  std::error_code ec;
  if (fs::path(f.output).has_parent_path())
    fs::create_directories(fs::path(f.output).parent_path(), ec);
  std::string why = outputs->Add(f.output, [&](const std::string& file) {
    return WriteImageInto(file, f.output, ToImage(render.image, w, h, exr ? 4 : 3),
                          exr ? PixelType::kFloat : PixelType::kUint8);
  });
  if (!why.empty()) return fmt::format("-o: {}", why);
  (*files)["image"] = f.output;
  if (!f.compare_exact) return "";
  std::string exact_path = WithSuffix(f.output, "_exact", ".png");
  why = outputs->Add(exact_path, [&](const std::string& file) {
    return WriteImageInto(file, exact_path, ToImage(exact, w, h), PixelType::kUint8);
  });
  std::string reason;
  // Against what the 8-bit target shows: r200's registers reach 8, the target clamps at 1.
  std::vector<glm::vec4> shown = render.image;
  for (auto& p : shown) p = glm::clamp(p, 0.0f, 1.0f);
  auto diff = MakeDiffImages(ToImage(exact, w, h), ToImage(shown, w, h), &reason);
  std::string heat = WithSuffix(f.output, "_error", ".png");
  std::string absd = WithSuffix(f.output, "_absdiff", ".png");
  if (why.empty() && diff) why = WriteDiffImages(*diff, absd, heat);
  if (!why.empty() || !diff) return fmt::format("--compare-exact: {}", why.empty() ? reason : why);
  (*files)["exact"] = exact_path;
  (*files)["error_heatmap"] = heat;
  (*files)["abs_diff"] = absd;
  (*files)["heatmap_gain"] = diff->gain;
  return "";
}

json PhasesJson(const scene::ScenePhases& p) {
  return {{"build", p.build_ms},       {"run", p.run_ms},       {"compile", p.compile_ms},
          {"inputs", p.inputs_ms},     {"upload", p.upload_ms}, {"draw", p.draw_ms},
          {"readback", p.readback_ms}, {"counts", p.counts_ms}, {"compose", p.compose_ms}};
}

void PrintSummary(const RenderFlags& f, const Setup& setup, const scene::SceneRender& render,
                  const json& summary) {
  const scene::ScenePhases& p = render.phases;
  fmt::print(
      "rendered {} ({}x{}, {} objects, engine {}) in {:.0f} ms (build {:.0f} ms, total {:.0f} "
      "ms){}{}\n",
      f.scene, render.jobs.width, render.jobs.height, render.jobs.jobs.size(),
      EngineName(setup.engine), p.run_ms, p.build_ms, summary["total_milliseconds"].get<double>(),
      f.output.empty() ? "" : " -> " + f.output, f.dump.empty() ? "" : "; dumps in " + f.dump);
  if (!f.compare_exact) return;
  for (const auto& o : summary["objects"])
    if (o.contains("banding"))
      fmt::print(
          "  {:<32} highlight levels {:>4} (exact {:>4})  excess step max {:>3} mean {:.3f}  "
          "max error vs exact {:.4f}\n",
          o["name"].get<std::string>(), o["banding"]["distinct_levels"].get<int>(),
          o["banding"]["distinct_levels_exact"].get<int>(),
          o["banding"]["largest_excess_step_8bit"].get<int>(),
          o["banding"]["mean_excess_step_8bit"].get<double>(),
          o["error_vs_exact"]["max"].get<double>());
}

// Per-object summaries and dumps, then the images; "" or the usage error to report.
std::string WriteOutputs(const RenderFlags& f, const Setup& setup, const scene::Scene& scene,
                         const scene::SceneRender& render, const ProgressLine& progress,
                         OutputBatch* outputs, json* objects, json* files) {
  std::vector<glm::vec4> exact;
  if (f.compare_exact) exact = scene::ExactPhong(scene, render.jobs);
  const size_t n = render.jobs.jobs.size();
  for (size_t j = 0; j < n; ++j) {
    objects->push_back(ObjectSummary(f, render, j, exact));
    if (f.dump.empty()) continue;
    progress.Show(j, n, "dump " + render.jobs.jobs[j].name);
    if (std::string why = WriteObjectDump(f, setup, render, j); !why.empty())
      return fmt::format("--dump: {}", why);
  }
  progress.Clear();
  return f.output.empty() ? "" : WriteImages(f, render, exact, outputs, files);
}

int Run(const RenderFlags& f) {
  const auto start = std::chrono::steady_clock::now();
  Diagnostics diags;
  auto scene = scene::LoadScene(f.scene, &diags);
  if (!scene) {
    PrintDiagnostics(diags);
    return kExitUsage;
  }
  Setup setup;
  if (std::string why = CheckFlags(f, &*scene, &setup); !why.empty()) return UsageError(why);
  // -o and --dump appear together or not at all; the dump folder is claimed now, atomically.
  OutputBatch outputs;
  if (!f.dump.empty())
    if (std::string why = outputs.AddDirectory(f.dump, f.force, &setup.dump_root); !why.empty())
      return UsageError("--dump: " + why);
  scene::RenderOptions options;
  options.build.profile = f.profile;
  options.engine = setup.engine;
  options.keep_stage_images = !f.dump.empty();
  // The per-object totals appear only in the JSON summary (--json, or render.json of --dump).
  options.statistics = f.json || !f.dump.empty();
  ProgressLine progress;
  options.progress = [&progress](size_t i, size_t n, const std::string& name) {
    progress.Show(i, n, name);
  };
  engine::Session session(setup.backend);
  auto render = scene::RenderScene(*scene, options, session, &diags);
  progress.Clear();
  PrintDiagnostics(diags);
  if (!render) return kExitUsage;

  json objects = json::array(), files = json::object();
  if (std::string why =
          WriteOutputs(f, setup, *scene, *render, progress, &outputs, &objects, &files);
      !why.empty())
    return UsageError(why);
  json skipped = json::array();
  for (int i : render->jobs.skipped) skipped.push_back(scene->objects[static_cast<size_t>(i)].name);
  json summary{{"scene", f.scene},
               {"width", render->jobs.width},
               {"height", render->jobs.height},
               {"engine", EngineName(setup.engine)},
               {"backend", BackendName(setup.backend)},
               {"renderer", session.RendererDescription()},
               {"objects", objects},
               {"skipped_objects", skipped},
               {"milliseconds", render->milliseconds},
               {"phases_milliseconds", PhasesJson(render->phases)},
               {"files", files}};
  if (!f.dump.empty()) summary["dump"] = f.dump;
  // Everything up to here: load, build, render, dumps, images (the render.json write excluded).
  summary["total_milliseconds"] = MsSince(start);
  if (!f.dump.empty()) {
    std::string why = WriteFileAtomic((fs::path(setup.dump_root) / "render.json").string(),
                                      summary.dump(2) + "\n");
    if (!why.empty()) return UsageError(fmt::format("--dump: {}", why));
  }
  if (std::string why = outputs.Commit(); !why.empty()) return UsageError(why);
  if (f.json)
    fmt::print("{}\n", summary.dump(2));
  else
    PrintSummary(f, setup, *render, summary);
  return kExitOk;
}

}  // namespace

void RegisterRenderCommand(CLI::App& app, CliState& state) {
  auto* cmd =
      app.add_subcommand("render", "Render a JSON scene (geometry, lights, materials) offscreen");
  auto f = std::make_shared<RenderFlags>();
  cmd->add_option("scene", f->scene, "Scene file (JSON; schema in README)")->required();
  cmd->add_option("-o,--output", f->output,
                  "Final image: .png/.tif (8-bit, as the target holds it) or .exr (exact)");
  cmd->add_option("--engine", f->engine, "reference | multipass | fused (default: the scene's)");
  cmd->add_option("--profile", f->profile, "Override every object's profile (name or .json)");
  cmd->add_option("--size", f->size, "Override the scene's output size, WxH");
  cmd->add_option("--dump", f->dump,
                  "Write every object's stage registers, manifest and contact sheet here");
  cmd->add_flag("--force", f->force, "Allow --dump into an existing folder");
  cmd->add_option("--backend", f->backend, "osmesa (default) | egl");
  cmd->add_flag("--compare-exact", f->compare_exact,
                "Also render with exact pow; write *_exact.png, *_error.png and banding measures");
  cmd->add_flag("--json", f->json, "Print the summary as JSON");
  cmd->callback([f, &state] { state.exit_code = Run(*f); });
}

}  // namespace ps1x::cli
