// `ps1x render SCENE.json`: the scene's objects through one engine, composed into one image,
// with per-object dumps and, with --compare-exact, the error against exact pow and a banding
// measure (issue 6).
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/common.hpp>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "common/atomic_file.h"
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

int Run(const RenderFlags& f) {
  Diagnostics diags;
  auto scene = scene::LoadScene(f.scene, &diags);
  auto print_diags = [&] {
    for (const auto& d : diags) fmt::print(stderr, "{}\n", FormatDiagnostic(d));
  };
  if (!scene) {
    print_diags();
    return kExitUsage;
  }
  if (!f.size.empty()) {
    int w = 0, h = 0;
    char x = 0;
    if (std::sscanf(f.size.c_str(), "%d%c%d", &w, &x, &h) != 3 || x != 'x' || w < 1 || h < 1 ||
        w > 8192 || h > 8192)
      return UsageError(
          fmt::format("--size: expected WxH with each side 1..8192, found '{}'", f.size));
    scene->width = w;
    scene->height = h;
  }
  std::string engine_name = f.engine.empty() ? scene->engine : f.engine;
  auto engine = engine::ParseEngine(engine_name);
  if (!engine)
    return UsageError(
        fmt::format("--engine: expected reference, multipass or fused, found '{}'", engine_name));
  auto backend = engine::ParseBackend(f.backend);
  if (!backend)
    return UsageError(fmt::format("--backend: expected osmesa or egl, found '{}'", f.backend));
  if (!f.output.empty()) {
    std::string ext = fs::path(f.output).extension().string();
    if (ext != ".png" && ext != ".exr" && ext != ".tif" && ext != ".tiff")
      return UsageError(
          fmt::format("-o: expected a .png, .tif or .exr file, found '{}'", f.output));
  }
  // -o and --dump appear together or not at all; the dump folder is claimed now, atomically.
  OutputBatch outputs;
  std::string dump_root;
  if (!f.dump.empty()) {
    if (std::string why = outputs.AddDirectory(f.dump, f.force, &dump_root); !why.empty())
      return UsageError("--dump: " + why);
  }

  if (!f.profile.empty()) {  // a flag value: its own error, not the scene's
    Diagnostics pd;
    if (!ResolveProfile(f.profile, &pd))
      return UsageError("--profile: " + (pd.empty()           ? "cannot use '" + f.profile + "'"
                                         : pd[0].file.empty() ? pd[0].message
                                                              : FormatDiagnostic(pd[0])));
  }
  scene::RenderOptions options;
  options.build.profile = f.profile;
  options.engine = *engine;
  options.keep_stage_images = !f.dump.empty();
  const bool tty = isatty(fileno(stderr));
  if (tty)
    options.progress = [](size_t i, size_t n, const std::string& name) {
      fmt::print(stderr, "\r\033[K[{}/{}] {}", i + 1, n, name);
      std::fflush(stderr);
    };
  engine::Session session(*backend);
  auto render = scene::RenderScene(*scene, options, session, &diags);
  if (tty) fmt::print(stderr, "\r\033[K");
  print_diags();
  if (!render) {
    bool engine_failed = false;
    for (const auto& d : diags) engine_failed |= d.code == "S120";
    return kExitUsage;
  }

  const int w = scene->width, h = scene->height;
  json objects = json::array();
  std::vector<glm::vec4> exact;
  if (f.compare_exact) exact = scene::ExactPhong(*scene, render->jobs);
  for (size_t j = 0; j < render->jobs.jobs.size(); ++j) {
    const auto& job = render->jobs.jobs[j];
    const auto& out = render->outputs[j];
    json o{{"index", job.object},
           {"name", job.name},
           {"profile", job.profile.name},
           {"shader", job.shader_origin},
           {"covered_pixels", job.covered},
           {"stages", out.result.stages.size()},
           {"textures", job.textures_built},
           {"milliseconds", out.milliseconds},
           {"totals", engine::CountsJson(out.result.totals)}};
    if (f.compare_exact && job.generated_phong) {
      scene::Banding b = scene::MeasureBanding(render->jobs, job.object, render->image, exact);
      double max_err = 0, sum = 0;
      int64_t n = 0;
      for (size_t p = 0; p < exact.size(); ++p) {
        if (render->jobs.owner[p] != job.object) continue;
        for (int c = 0; c < 3; ++c) {
          // What an 8-bit target holds: the rendered value clamped to [0,1] (r200's range is +-8).
          double e =
              std::fabs(std::clamp(double(render->image[p][c]), 0.0, 1.0) - double(exact[p][c]));
          max_err = std::max(max_err, e);
          sum += e;
        }
        ++n;
      }
      o["banding"] = {
          {"highlight_pixels", b.highlight_pixels},
          {"distinct_levels", b.distinct_levels},
          {"distinct_levels_exact", b.distinct_levels_exact},
          {"level_ratio",
           b.distinct_levels_exact ? double(b.distinct_levels) / b.distinct_levels_exact : 0.0},
          {"largest_excess_step_8bit", b.largest_excess_step},
          {"mean_excess_step_8bit", b.mean_excess_step}};
      o["error_vs_exact"] = {{"max", max_err},
                             {"max_8bit_steps", max_err * 255},
                             {"mean", n ? sum / (3.0 * double(n)) : 0.0}};
    }
    objects.push_back(o);
    if (!f.dump.empty()) {
      std::string dir =
          (fs::path(dump_root) / fmt::format("{:02d}_{}", job.object, Sanitize(job.name))).string();
      engine::DumpRequest req;
      req.program = &job.program;
      req.profile = &job.profile;
      req.run = &out.result;
      req.extra = {{"scene", f.scene},
                   {"object", job.name},
                   {"shader", job.shader_origin},
                   {"engine", engine::EngineName(*engine)},
                   {"backend", engine::BackendName(*backend)}};
      std::string why = engine::WriteDump(dir, req, nullptr);
      if (why.empty())
        why = WriteFileAtomic((fs::path(dir) / "shader.psh").string(), job.shader_text);
      if (!why.empty()) return UsageError(fmt::format("--dump: {}", why));
    }
  }
  json files = json::object();
  if (!f.output.empty()) {
    bool exr = fs::path(f.output).extension() == ".exr";
    std::error_code ec;
    if (fs::path(f.output).has_parent_path())
      fs::create_directories(fs::path(f.output).parent_path(), ec);
    std::string why = outputs.Add(f.output, [&](const std::string& file) {
      return WriteImageInto(file, f.output, ToImage(render->image, w, h, exr ? 4 : 3),
                            exr ? PixelType::kFloat : PixelType::kUint8);
    });
    if (!why.empty()) return UsageError(fmt::format("-o: {}", why));
    files["image"] = f.output;
    if (f.compare_exact) {
      std::string exact_path = WithSuffix(f.output, "_exact", ".png");
      why = outputs.Add(exact_path, [&](const std::string& file) {
        return WriteImageInto(file, exact_path, ToImage(exact, w, h), PixelType::kUint8);
      });
      std::string reason;
      // Against what the 8-bit target shows: r200's registers reach 8, the target clamps at 1.
      std::vector<glm::vec4> shown = render->image;
      for (auto& p : shown) p = glm::clamp(p, 0.0f, 1.0f);
      auto diff = MakeDiffImages(ToImage(exact, w, h), ToImage(shown, w, h), &reason);
      std::string heat = WithSuffix(f.output, "_error", ".png");
      std::string absd = WithSuffix(f.output, "_absdiff", ".png");
      if (why.empty() && diff) why = WriteDiffImages(*diff, absd, heat);
      if (!why.empty() || !diff)
        return UsageError(fmt::format("--compare-exact: {}", why.empty() ? reason : why));
      files["exact"] = exact_path;
      files["error_heatmap"] = heat;
      files["abs_diff"] = absd;
      files["heatmap_gain"] = diff->gain;
    }
  }
  json skipped = json::array();
  for (int i : render->jobs.skipped) skipped.push_back(scene->objects[static_cast<size_t>(i)].name);
  json summary{{"scene", f.scene},
               {"width", w},
               {"height", h},
               {"engine", engine::EngineName(*engine)},
               {"backend", engine::BackendName(*backend)},
               {"renderer", session.RendererDescription()},
               {"objects", objects},
               {"skipped_objects", skipped},
               {"milliseconds", render->milliseconds},
               {"files", files}};
  if (!f.dump.empty()) {
    summary["dump"] = f.dump;
    std::string why =
        WriteFileAtomic((fs::path(dump_root) / "render.json").string(), summary.dump(2) + "\n");
    if (!why.empty()) return UsageError(fmt::format("--dump: {}", why));
  }
  if (std::string why = outputs.Commit(); !why.empty()) return UsageError(why);
  if (f.json) {
    fmt::print("{}\n", summary.dump(2));
  } else {
    fmt::print("rendered {} ({}x{}, {} objects, engine {}) in {:.0f} ms{}{}\n", f.scene, w, h,
               render->jobs.jobs.size(), engine::EngineName(*engine), render->milliseconds,
               f.output.empty() ? "" : " -> " + f.output,
               f.dump.empty() ? "" : "; dumps in " + f.dump);
    if (f.compare_exact)
      for (const auto& o : objects)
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
