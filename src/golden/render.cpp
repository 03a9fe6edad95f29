#include "golden/render.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "asm/parser.h"
#include "asm/printer.h"
#include "common/atomic_file.h"
#include "profile/profile.h"
#include "reference/interpreter.h"
#include "scene/render.h"
#include "scene/scene.h"
#include "validate/plan.h"
#include "validate/validate.h"

namespace ps1x::golden {

namespace {

namespace fs = std::filesystem;

std::string VersionText(const Version& v) {
  return fmt::format("ps.{}.{}", v.major, v.minor);
}

std::string FirstError(const Diagnostics& diags, std::string_view text) {
  for (const Diagnostic& d : diags)
    if (d.severity == Severity::kError) {
      std::string line = FormatDiagnostic(d, text);
      return line.substr(0, line.find('\n'));
    }
  return "unknown error";
}

// The planes a shader reads: every v# and t# it names, as `ps1x run` decides them (a 1.1-1.3
// texture instruction's t# destination stands for its coordinate set TC(#)).
void PlaneMasks(const Program& p, unsigned* colors, unsigned* texcoords) {
  *colors = 0;
  *texcoords = 0;
  auto note = [&](const Register& r) {
    if (r.file == RegFile::kColor && r.index >= 0 && r.index < kMaxColors) *colors |= 1u << r.index;
    if (r.file == RegFile::kTexture && r.index >= 0 && r.index < kMaxTextureStages)
      *texcoords |= 1u << r.index;
  };
  for (const Instruction& ins : p.instructions) {
    if (ins.dst) note(ins.dst->reg);
    for (const Source& s : ins.srcs) note(s.reg);
  }
}

FloatImage NewImage(int w, int h) {
  FloatImage img;
  img.width = w;
  img.height = h;
  img.channels = 4;
  img.pixels.assign(static_cast<size_t>(w) * static_cast<size_t>(h) * 4, 0.0f);
  return img;
}

// Real value as `ps1x run -o x.exr` writes it: count / D as one float32 division.
float Real(float count, int d) {
  return d > 0 ? count / static_cast<float>(d) : count;
}

// Appends every written register of every stage of one run; `owned(i)` says which pixels count.
template <typename Owned>
void AddStages(const RunResult& run, const Program& program, int object, const std::string& name,
               const std::string& prefix, Owned owned, std::vector<StageImage>* out) {
  for (const StageResult& s : run.stages) {
    std::vector<std::string> text;
    for (int i : s.instructions) text.push_back(program.instructions[static_cast<size_t>(i)].text);
    for (const RegisterImage& ri : s.written) {
      StageImage si;
      si.object = object;
      si.object_name = name;
      si.stage = s.stage;
      si.text = text;
      si.file = fmt::format("{}stage{:02d}_{}.exr", prefix, s.stage, RegisterName(ri.reg));
      si.plane = MakeRegisterPlane(RegisterName(ri.reg), ri.width, ri.height, ri.mask,
                                   run.grid_denominator, ri.values);
      for (size_t i = 0; 4 * i < si.plane.values.size(); ++i)
        if (!owned(i))
          for (size_t c = 0; c < 4; ++c) si.plane.values[4 * i + c] = 0.0f;
      out->push_back(std::move(si));
    }
  }
}

std::optional<CaseRender> RenderRun(const GoldenCase& c, Engine kind, engine::Session& session,
                                    const RunArgsParser& parse_args, std::string* reason,
                                    bool* input_error) {
  *input_error = true;
  RunSetup setup;
  if (!parse_args) {
    *reason = "no `ps1x run` argument parser was given";
    return std::nullopt;
  }
  if (std::string why = parse_args(c.shader, c.args, c.dir, &setup); !why.empty()) {
    *reason = fmt::format("{}/case.json run.args: {}", c.dir, why);
    return std::nullopt;
  }
  std::string text, why;
  if (!ReadFileLimited(setup.shader, kMaxShaderBytes, &text, &why)) {
    *reason = fmt::format("run.shader: {}", why);
    return std::nullopt;
  }
  ParseResult parsed = Parse(text, setup.shader);
  if (!parsed.program || HasErrors(parsed.diagnostics)) {
    *reason = FirstError(parsed.diagnostics, text);
    return std::nullopt;
  }
  const Program& program = *parsed.program;
  std::optional<Profile> profile;
  if (setup.profile.empty()) {
    profile = DefaultProfileFor(program.version.Number());
  } else {
    Diagnostics pd;
    profile = ResolveProfile(setup.profile, &pd);
    if (!profile) {
      *reason = fmt::format(
          "--profile: expected a built-in profile name or a profile JSON file, "
          "found '{}'",
          setup.profile);
      return std::nullopt;
    }
  }
  ValidationResult validation = Validate(program, &*profile);
  if (!validation.valid()) {
    *reason = FirstError(validation.diagnostics, text);
    return std::nullopt;
  }
  const Plan plan = MakePlan(program);
  unsigned color_mask = 0, texcoord_mask = 0;
  PlaneMasks(program, &color_mask, &texcoord_mask);
  setup.fill_pixels(color_mask, texcoord_mask, &setup.inputs.pixels);

  engine::RunRequest request;
  request.program = &program;
  request.plan = &plan;
  request.profile = &*profile;
  request.inputs = &setup.inputs;
  request.options.keep_stage_images = c.stages;
  std::string engine_reason;
  std::optional<engine::RunOutput> out = session.Run(kind, request, &engine_reason);
  if (!out) {
    *input_error = false;
    *reason = fmt::format("engine {} cannot run here: {}", EngineName(kind), engine_reason);
    return std::nullopt;
  }
  const RunResult& run = out->result;
  CaseRender r;
  r.exact = NewImage(run.width, run.height);
  r.unorm8 = NewImage(run.width, run.height);
  for (size_t i = 0; i < run.r0.values.size() && 4 * i < r.exact.pixels.size(); ++i)
    for (int ch = 0; ch < 4; ++ch) {
      const float count = run.r0.values[i][ch];
      r.exact.pixels[4 * i + static_cast<size_t>(ch)] = Real(count, run.grid_denominator);
      r.unorm8.pixels[4 * i + static_cast<size_t>(ch)] =
          static_cast<float>(RegisterToUnorm8(count, *profile)) / 255.0f;
    }
  if (c.stages)
    AddStages(
        run, program, -1, "", "", [](size_t) { return true; }, &r.stages);
  r.profiles = {profile->name};
  r.inputs = {{"shader", setup.shader}};
  r.inputs.insert(r.inputs.end(), setup.files.begin(), setup.files.end());
  r.version = VersionText(program.version);
  r.milliseconds = out->milliseconds;
  return r;
}

// The files a scene reads: itself, shader and texture files (relative to the scene file, as
// scene/build.cpp resolves them) and profile .json files.
std::vector<InputFile> SceneInputs(const scene::Scene& sc) {
  std::vector<InputFile> out = {{"scene", sc.file}};
  auto resolve = [&](const std::string& p) {
    return fs::path(p).is_absolute()
               ? p
               : (fs::path(sc.file).parent_path() / p).lexically_normal().string();
  };
  auto add = [&](const std::string& role, const std::string& path) {
    for (const InputFile& f : out)
      if (f.role == role && f.path == path) return;
    out.push_back({role, path});
  };
  auto profile = [&](const std::string& name) {
    if (FindBuiltinProfile(name) == nullptr) add("profile", name);
  };
  profile(sc.profile);
  for (const scene::Object& o : sc.objects) {
    if (o.profile) profile(*o.profile);
    const scene::Material& m = o.material;
    if (!m.shader.empty()) add("shader", resolve(m.shader));
    for (const scene::TextureSpec* t :
         {&m.exponent_map, &m.normal_map, &m.diffuse_map, &m.specular_map})
      if (t->kind == scene::TextureSpec::Kind::kFile) add("texture", resolve(t->file));
  }
  return out;
}

std::optional<CaseRender> RenderSceneCase(const GoldenCase& c, Engine kind,
                                          engine::Session& session, std::string* reason,
                                          bool* input_error) {
  *input_error = true;
  Diagnostics diags;
  std::optional<scene::Scene> sc = scene::LoadScene(c.scene, &diags);
  if (!sc) {
    *reason = HasErrors(diags) ? FirstError(diags, {}) : fmt::format("cannot load '{}'", c.scene);
    return std::nullopt;
  }
  if (c.size) {
    sc->width = (*c.size)[0];
    sc->height = (*c.size)[1];
  }
  scene::RenderOptions options;
  options.engine = kind;
  options.keep_stage_images = c.stages;
  scene::RenderFailure failure = scene::RenderFailure::kNone;
  std::optional<scene::SceneRender> sr =
      scene::RenderScene(*sc, options, session, &diags, &failure);
  if (!sr) {
    // An engine's refusal fails the case; a bad scene is an input error (exit 2).
    if (failure == scene::RenderFailure::kEngineRefused) *input_error = false;
    *reason = HasErrors(diags) ? FirstError(diags, {}) : "the scene did not render";
    return std::nullopt;
  }
  const scene::SceneJobs& jobs = sr->jobs;
  // Jobs run over their objects' rectangles; goldens hold whole frames.
  std::vector<RunResult> framed;
  for (size_t j = 0; j < jobs.jobs.size(); ++j)
    framed.push_back(scene::InFrame(jobs, jobs.jobs[j], sr->outputs[j].result));
  CaseRender r;
  r.exact = NewImage(jobs.width, jobs.height);
  r.unorm8 = NewImage(jobs.width, jobs.height);
  const size_t n = static_cast<size_t>(jobs.width) * static_cast<size_t>(jobs.height);
  for (size_t p = 0; p < n && p < sr->image.size(); ++p)
    for (int ch = 0; ch < 4; ++ch)
      r.exact.pixels[4 * p + static_cast<size_t>(ch)] = sr->image[p][ch];
  // The 8-bit target: each owned pixel through its object's profile, exactly as `-o x.png`; the
  // background as an 8-bit clear colour, floor(clamp(v, 0, 1) * 255 + 0.5).
  for (size_t p = 0; p < n; ++p) {
    const int owner = p < jobs.owner.size() ? jobs.owner[p] : -1;
    const scene::ObjectJob* job = nullptr;
    const RunResult* run = nullptr;
    for (size_t j = 0; j < jobs.jobs.size(); ++j)
      if (jobs.jobs[j].object == owner) {
        job = &jobs.jobs[j];
        run = &framed[j];
      }
    for (int ch = 0; ch < 4; ++ch) {
      int byte = 0;
      if (job != nullptr && p < run->r0.values.size()) {
        byte = RegisterToUnorm8(run->r0.values[p][ch], job->profile);
      } else {
        byte = static_cast<int>(
            std::floor(std::clamp(jobs.background[ch], 0.0f, 1.0f) * 255.0f + 0.5f));
      }
      r.unorm8.pixels[4 * p + static_cast<size_t>(ch)] = static_cast<float>(byte) / 255.0f;
    }
  }
  for (size_t j = 0; j < jobs.jobs.size(); ++j) {
    const scene::ObjectJob& job = jobs.jobs[j];
    r.profiles.push_back(job.profile.name);
    if (!c.stages) continue;
    const std::string prefix = jobs.jobs.size() > 1 ? fmt::format("o{:02d}_", job.object) : "";
    const int object = job.object;
    AddStages(
        framed[j], job.program, object, job.name, prefix,
        [&](size_t i) { return i < jobs.owner.size() && jobs.owner[i] == object; }, &r.stages);
  }
  r.milliseconds = sr->milliseconds;
  r.inputs = SceneInputs(*sc);
  return r;
}

}  // namespace

std::optional<CaseRender> RenderCase(const GoldenCase& c, Engine engine_kind,
                                     engine::Session& session, const RunArgsParser& parse_args,
                                     std::string* reason, bool* input_error) {
  switch (c.kind) {
    case CaseKind::kRun: return RenderRun(c, engine_kind, session, parse_args, reason, input_error);
    case CaseKind::kScene: return RenderSceneCase(c, engine_kind, session, reason, input_error);
  }
  *reason = "unknown case kind";
  *input_error = true;
  return std::nullopt;
}

}  // namespace ps1x::golden
