// The scene benchmark: Figure 12 of the article (fixtures/scenes/figure12.json, 16 spheres) at
// 512x512 on the reference, multipass and fused engines, against a native-float render of the
// same scene - the same rasterized inputs, the same maps and the same rectangles, one float GLSL
// pass per object with exact `pow`, as a translator would draw it - all measured in one run.
// Prints the median time of each phase over the repeats (build, inputs, upload, draw,
// readback, counts, compose) and the ratios of the render times. Nothing is asserted: speed is
// reported, never tested.
//
//   ps1x_scene_bench [--scene FILE] [--size WxH] [--repeats N] [--json]
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "gl/context.h"
#include "gl/glsl_library.h"
#include "gl/pass.h"
#include "gl/program_cache.h"
#include "gl/texture.h"
#include "native_gl.h"
#include "scene/build.h"
#include "scene/render.h"
#include "scene/scene.h"

namespace ps1x::bench {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : (v[h - 1] + v[h]) / 2;
}

// The generated Phong material in float with native pow: I = KAmb LAmb + KDiff LDiff sat(N.L)
// + KSpec LSpec sat(N.H)^n, n from the exponent map (a constant map for a constant n). v0, v1
// and the texture coordinates are register planes read at the fragment's own texel.
constexpr char kNativePhong[] = R"(#version 120
uniform vec2 ps_target_size;
uniform sampler2D ps_normal;
uniform sampler2D ps_diffuse;
uniform sampler2D ps_specular;
uniform sampler2D ps_exponent;
uniform sampler2D ps_v0;
uniform sampler2D ps_v1;
uniform sampler2D ps_tc;
uniform vec4 ps_ambient;
uniform vec4 ps_light_diffuse;
uniform vec4 ps_light_specular;
void main() {
  vec2 p = gl_FragCoord.xy / ps_target_size;
  vec2 uv = texture2D(ps_tc, p).xy;
  vec3 n = normalize(texture2D(ps_normal, uv).rgb * 2.0 - 1.0);
  vec3 l = texture2D(ps_v0, p).rgb * 2.0 - 1.0;
  vec3 h = texture2D(ps_v1, p).rgb * 2.0 - 1.0;
  float nl = clamp(dot(n, l), 0.0, 1.0);
  float nh = clamp(dot(n, h), 0.0, 1.0);
  float e = texture2D(ps_exponent, uv).r;
  vec3 c = ps_ambient.rgb + texture2D(ps_diffuse, uv).rgb * ps_light_diffuse.rgb * nl +
           texture2D(ps_specular, uv).rgb * ps_light_specular.rgb * pow(nh, e);
  gl_FragData[0] = vec4(clamp(c, 0.0, 1.0), 1.0);
}
)";

struct Phases {
  double inputs = 0, upload = 0, draw = 0, readback = 0, compose = 0, total = 0;
};

// The native render: one context, per object its maps (filtered and wrapped by GL), its input
// planes and its target, made on the first frame and reused after, as the engines reuse theirs.
class NativeScene {
 public:
  explicit NativeScene(std::string* reason) {
    if (!m_gl.context) *reason = m_gl.reason;
  }
  ~NativeScene() { m_objects.clear(); }  // textures before their context
  bool ok() const { return m_gl.context != nullptr; }

  // One frame; false and a reason when a job is not a generated Phong material or GL fails.
  bool Render(const scene::SceneJobs& jobs, std::vector<glm::vec4>* image, Phases* t,
              std::string* reason) {
    const auto start = Clock::now();
    *t = {};
    if (!m_gl.context->MakeCurrent(reason)) return false;
    std::string log;
    const gl::GlProgram* program =
        m_gl.cache->Get(gl::FullScreenVertexShader(), kNativePhong, &log);
    if (!program) {
      *reason = log;
      return false;
    }
    if (m_objects.empty() && !Prepare(jobs, reason)) return false;
    image->assign(jobs.owner.size(), jobs.background);
    for (size_t j = 0; j < jobs.jobs.size(); ++j)
      if (!RenderObject(jobs, jobs.jobs[j], *program, m_objects[j], image, t, reason)) return false;
    t->total = MsSince(start);
    return true;
  }

 private:
  struct Object {
    std::unique_ptr<gl::FloatTexture> maps[4];  // normal, diffuse, specular, exponent
    std::unique_ptr<gl::FloatTexture> v0, v1, tc, target;
    std::vector<glm::vec4> texels[4], back;
  };

  std::unique_ptr<gl::FloatTexture> Make(int w, int h, bool map, std::string* reason) {
    auto t = gl::FloatTexture::Create(*m_gl.context, w, h, reason);
    if (t && map) LinearRepeat(*m_gl.context, *t);
    return t;
  }

  bool Prepare(const scene::SceneJobs& jobs, std::string* reason) {
    for (const scene::ObjectJob& job : jobs.jobs) {
      if (!job.generated_phong) {
        *reason = fmt::format("{}: the native pass draws generated Phong materials only", job.name);
        return false;
      }
      Object o;
      for (int s = 0; s < 3; ++s) {
        const Texture& tex = job.inputs.stages[static_cast<size_t>(s)].texture;
        o.maps[s] = Make(std::max(tex.width, 1), std::max(tex.height, 1), true, reason);
      }
      o.maps[3] = Make(job.exponents.size, job.exponents.size, true, reason);
      const int w = job.rect.width, h = job.rect.height;
      o.v0 = Make(w, h, false, reason);
      o.v1 = Make(w, h, false, reason);
      o.tc = Make(w, h, false, reason);
      o.target = Make(w, h, false, reason);
      if (!o.maps[0] || !o.maps[1] || !o.maps[2] || !o.maps[3] || !o.target) return false;
      m_objects.push_back(std::move(o));
    }
    return true;
  }

  bool RenderObject(const scene::SceneJobs& jobs, const scene::ObjectJob& job,
                    const gl::GlProgram& program, Object& o, std::vector<glm::vec4>* image,
                    Phases* t, std::string* reason) {
    // Inputs: the 8-bit texels as floats (a bound stage the shader does not sample is white).
    auto phase = Clock::now();
    for (int s = 0; s < 3; ++s) {
      const Texture& tex = job.inputs.stages[static_cast<size_t>(s)].texture;
      auto& out = o.texels[s];
      out.assign(static_cast<size_t>(o.maps[s]->width()) * o.maps[s]->height(), glm::vec4(1));
      for (size_t i = 0; 4 * i + 3 < tex.texels.size() && i < out.size(); ++i)
        out[i] = glm::vec4(tex.texels[4 * i], tex.texels[4 * i + 1], tex.texels[4 * i + 2],
                           tex.texels[4 * i + 3]) /
                 255.0f;
    }
    o.texels[3].resize(job.exponents.values.size());
    for (size_t i = 0; i < job.exponents.values.size(); ++i)
      o.texels[3][i] = glm::vec4(job.exponents.values[i]);
    t->inputs += MsSince(phase);
    phase = Clock::now();
    const PixelInputs& px = job.inputs.pixels;
    bool uploaded =
        o.v0->Upload(px.color[0]) && o.v1->Upload(px.color[1]) && o.tc->Upload(px.texcoord[0]);
    for (int s = 0; s < 4; ++s) uploaded = uploaded && o.maps[s]->Upload(o.texels[s]);
    t->upload += MsSince(phase);
    if (!uploaded) {
      *reason = fmt::format("{}: an upload failed (size mismatch)", job.name);
      return false;
    }
    gl::Pass pass;
    pass.program = &program;
    pass.inputs = {{"ps_normal", o.maps[0].get(), false},
                   {"ps_diffuse", o.maps[1].get(), false},
                   {"ps_specular", o.maps[2].get(), false},
                   {"ps_exponent", o.maps[3].get(), false},
                   {"ps_v0", o.v0.get()},
                   {"ps_v1", o.v1.get()},
                   {"ps_tc", o.tc.get()}};
    pass.uniforms = {{"ps_ambient", glm::vec4(job.ambient_product, 0)},
                     {"ps_light_diffuse", glm::vec4(job.light_diffuse, 0)},
                     {"ps_light_specular", glm::vec4(job.light_specular, 0)}};
    pass.outputs = {o.target.get()};
    pass.finish = true;
    double draw_ms = 0;
    if (!m_gl.runner->Run(pass, reason, &draw_ms)) return false;
    t->draw += draw_ms;
    phase = Clock::now();
    o.target->ReadInto(&o.back);
    t->readback += MsSince(phase);
    phase = Clock::now();
    for (size_t i = 0; i < job.rect.Pixels() && i < o.back.size(); ++i) {
      const size_t p = job.rect.FrameIndex(i, jobs.width);
      if (jobs.owner[p] == job.object) (*image)[p] = o.back[i];
    }
    t->compose += MsSince(phase);
    return true;
  }

  NativeGl m_gl;
  std::vector<Object> m_objects;
};

struct Row {
  std::string name;
  bool available = false;
  std::string reason;
  double cold_ms = 0;  // the first render, compiles included
  std::vector<double> render, inputs, upload, draw, readback, counts, compose;
  double Render() const { return Median(render); }
};

void AddSample(Row* r, double render, double inputs, double upload, double draw, double readback,
               double counts, double compose) {
  r->render.push_back(render);
  r->inputs.push_back(inputs);
  r->upload.push_back(upload);
  r->draw.push_back(draw);
  r->readback.push_back(readback);
  r->counts.push_back(counts);
  r->compose.push_back(compose);
}

// An engine's render: every object's run plus the compose, as `ps1x render` pays it.
// `statistics`: the clip/saturate counts and depth too, as `ps1x render --json` asks for them.
bool EngineFrame(const scene::Scene& scene, const scene::SceneJobs& jobs, Engine kind,
                 bool statistics, engine::Session& session, Row* row, bool record,
                 const std::vector<glm::vec4>** image_out,
                 std::optional<scene::SceneRender>* keep) {
  scene::RenderOptions options;
  options.engine = kind;
  options.keep_stage_images = false;
  options.statistics = statistics;
  Diagnostics d;
  const auto start = Clock::now();
  auto r = scene::RenderJobs(scene, jobs, options, session, &d);
  const double ms = MsSince(start);
  if (!r) {
    row->reason = d.empty() ? "the scene did not render" : d.back().message;
    return false;
  }
  const scene::ScenePhases& p = r->phases;
  if (record)
    AddSample(row, p.run_ms + p.compose_ms, p.inputs_ms, p.upload_ms, p.draw_ms, p.readback_ms,
              p.counts_ms, p.compose_ms);
  else
    row->cold_ms = ms;
  *keep = std::move(r);
  *image_out = &(*keep)->image;
  return true;
}

struct Report {
  std::string scene, renderer;
  int width = 0, height = 0, objects = 0, repeats = 0;
  double build_ms = 0;       // the first build in the process (every fit computed once)
  double build_warm_ms = 0;  // a second build: what is not the fits
  double native_max_error = 0;
  bool engines_identical = true;
  std::vector<Row> rows;
};

json ToJson(const Report& r) {
  json rows = json::array();
  for (const Row& row : r.rows) {
    json j{{"name", row.name}, {"available", row.available}};
    if (!row.available) {
      j["reason"] = row.reason;
    } else {
      j["cold_ms"] = row.cold_ms;
      j["median_ms"] = {{"render", Median(row.render)},     {"inputs", Median(row.inputs)},
                        {"upload", Median(row.upload)},     {"draw", Median(row.draw)},
                        {"readback", Median(row.readback)}, {"counts", Median(row.counts)},
                        {"compose", Median(row.compose)}};
    }
    rows.push_back(j);
  }
  return {{"scene", r.scene},
          {"width", r.width},
          {"height", r.height},
          {"objects", r.objects},
          {"repeats", r.repeats},
          {"renderer", r.renderer},
          {"build_ms", r.build_ms},
          {"build_warm_ms", r.build_warm_ms},
          {"engines_bit_identical", r.engines_identical},
          {"native_max_error_vs_exact", r.native_max_error},
          {"rows", rows}};
}

void Print(const Report& r) {
  fmt::print("{} at {}x{}, {} objects, {} repeats (medians, ms); {}\n", r.scene, r.width, r.height,
             r.objects, r.repeats, r.renderer);
  fmt::print("build: {:.1f} ms the first in the process, {:.1f} ms again (fits memoized)\n",
             r.build_ms, r.build_warm_ms);
  fmt::print("{:<15} {:>9} {:>8} {:>8} {:>8} {:>9} {:>8} {:>8} {:>9}\n", "engine", "render",
             "inputs", "upload", "draw", "readback", "counts", "compose", "cold");
  const Row* ref = nullptr;
  const Row* native = nullptr;
  for (const Row& row : r.rows) {
    if (!row.available) {
      fmt::print("{:<15} not available: {}\n", row.name, row.reason);
      continue;
    }
    if (row.name == "reference") ref = &row;
    if (row.name == "native-glsl") native = &row;
    fmt::print("{:<15} {:>9.1f} {:>8.1f} {:>8.1f} {:>8.1f} {:>9.1f} {:>8.1f} {:>8.1f} {:>9.1f}\n",
               row.name, row.Render(), Median(row.inputs), Median(row.upload), Median(row.draw),
               Median(row.readback), Median(row.counts), Median(row.compose), row.cold_ms);
  }
  for (const Row& row : r.rows) {
    if (!row.available || &row == native || &row == ref) continue;
    fmt::print("{:<15}", row.name);
    if (ref) fmt::print(" {:.2f}x the reference", row.Render() / ref->Render());
    if (native) fmt::print(", {:.2f}x the native-float render", row.Render() / native->Render());
    fmt::print("\n");
  }
  fmt::print("engines bit-identical: {}; native render vs exact pow (double): max {:.4f}\n",
             r.engines_identical ? "yes" : "NO", r.native_max_error);
}

int Main(int argc, char** argv) {
  CLI::App app{"Figure 12 scene benchmark: engines vs a native-float render, by phase"};
  std::string scene_file =
      (std::filesystem::path(PS1X_SOURCE_DIR) / "fixtures" / "scenes" / "figure12.json").string();
  std::string size = "512x512";
  int repeats = 7;
  bool as_json = false;
  app.add_option("--scene", scene_file, "Scene file (generated Phong materials)");
  app.add_option("--size", size, "Output size WxH (default 512x512)");
  app.add_option("--repeats", repeats, "Timed renders per engine after the cold one")
      ->check(CLI::Range(1, 1000));
  app.add_flag("--json", as_json, "Print the report as JSON");
  CLI11_PARSE(app, argc, argv);

  Diagnostics d;
  auto scene = scene::LoadScene(scene_file, &d);
  int w = 0, h = 0;
  char x = 0;
  if (std::sscanf(size.c_str(), "%d%c%d", &w, &x, &h) != 3 || x != 'x' || w < 1 || h < 1 ||
      w > 8192 || h > 8192) {
    fmt::print(stderr, "--size: expected WxH with each side 1..8192, found '{}'\n", size);
    return 2;
  }
  if (!scene) {
    fmt::print(stderr, "{}\n", d.empty() ? "cannot load the scene" : FormatDiagnostic(d[0]));
    return 2;
  }
  scene->width = w;
  scene->height = h;
  Report report;
  report.scene = scene_file;
  report.width = w;
  report.height = h;
  report.repeats = repeats;
  const auto build_start = Clock::now();
  auto jobs = scene::BuildScene(*scene, {}, &d);
  report.build_ms = MsSince(build_start);
  if (!jobs) {
    fmt::print(stderr, "{}\n", d.empty() ? "cannot build the scene" : FormatDiagnostic(d.back()));
    return 2;
  }
  report.objects = static_cast<int>(jobs->jobs.size());
  const auto warm_start = Clock::now();
  Diagnostics warm_diags;
  scene::BuildScene(*scene, {}, &warm_diags);  // every fit memoized now
  report.build_warm_ms = MsSince(warm_start);

  engine::Session session(Backend::kOsMesa);
  std::string why;
  NativeScene native(&why);
  // Plain renders (r0 alone, as `ps1x render` without --json) and the GL engines with statistics.
  struct Kind {
    Engine engine;
    bool statistics;
  };
  const std::vector<Kind> kinds = {{Engine::kReference, false},
                                   {Engine::kMultipass, false},
                                   {Engine::kFused, false},
                                   {Engine::kMultipass, true},
                                   {Engine::kFused, true}};
  report.rows.resize(kinds.size() + 1);
  for (size_t e = 0; e < kinds.size(); ++e)
    report.rows[e].name =
        std::string(EngineName(kinds[e].engine)) + (kinds[e].statistics ? "+stats" : "");
  report.rows.back().name = "native-glsl";
  Row& native_row = report.rows.back();
  if (!native.ok()) native_row.reason = why;
  for (Row& r : report.rows) r.available = r.reason.empty();
  std::vector<glm::vec4> first_image, native_image;
  // Round 0 is the cold render; engines take turns each round so that load changes hit all.
  for (int round = 0; round <= repeats; ++round) {
    for (size_t e = 0; e < kinds.size(); ++e) {
      Row& row = report.rows[e];
      if (!row.available) continue;
      std::optional<scene::SceneRender> keep;
      const std::vector<glm::vec4>* image = nullptr;
      row.available = EngineFrame(*scene, *jobs, kinds[e].engine, kinds[e].statistics, session,
                                  &row, round > 0, &image, &keep);
      if (!row.available || round > 0) continue;
      if (first_image.empty())
        first_image = *image;
      else
        report.engines_identical &= *image == first_image;
    }
    if (!native_row.available) continue;
    Phases t;
    native_row.available = native.Render(*jobs, &native_image, &t, &native_row.reason);
    if (round == 0)
      native_row.cold_ms = t.total;
    else
      AddSample(&native_row, t.total, t.inputs, t.upload, t.draw, t.readback, 0, t.compose);
  }
  report.renderer = session.RendererDescription();
  if (native_row.available) {
    const std::vector<glm::vec4> exact = scene::ExactPhong(*scene, *jobs);
    for (size_t p = 0; p < exact.size(); ++p)
      for (int c = 0; c < 3; ++c)
        report.native_max_error =
            std::max(report.native_max_error,
                     static_cast<double>(std::fabs(native_image[p][c] - exact[p][c])));
  }
  if (as_json)
    fmt::print("{}\n", ToJson(report).dump(2));
  else
    Print(report);
  return 0;
}

}  // namespace
}  // namespace ps1x::bench

int main(int argc, char** argv) {
  return ps1x::bench::Main(argc, argv);
}
