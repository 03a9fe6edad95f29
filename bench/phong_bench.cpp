// README "Engine performance": a 512x512 Phong-like shader (fixtures/shaders/generated/
// phong_n32_m8_nv2x.psh: normal, diffuse and specular maps, N.L and N.H, (N.H)^32 by the article's
// m = 8 chain) per frame on OSMesa, against
//   - the same shader hand-written as one float GLSL pass with native pow (what Wine or DXVK
//     would run), with the same inputs uploaded and its r0 read back every frame, and
//   - one copy pass (one RGBA32F texture read, one written), the unit of the multipass goal.
// Warm frames are timed; the first (cold) frame's time and the time by kind of work
// (engine::GlTimes) are reported as counters. Nothing is asserted (the brief: no timing tests).
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "asm/parser.h"
#include "engine/engine.h"
#include "gl/context.h"
#include "gl/glsl_library.h"
#include "gl/pass.h"
#include "gl/program_cache.h"
#include "gl/texture.h"
#include "native_gl.h"
#include "validate/validate.h"

namespace ps1x::bench {
namespace {

constexpr int kSide = 512;
constexpr int kMapSide = 64;

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

struct Phong {
  Program program;
  Plan plan;
  const Profile* profile = FindBuiltinProfile("nv2x");
  ShaderInputs inputs;
  std::string error;
};

// The shader and its inputs: three 64x64 maps sampled bilinearly, L and H as per-pixel colours.
Phong LoadPhong(Filter filter = Filter::kLinear) {
  Phong p;
  std::ifstream f(std::filesystem::path(PS1X_SOURCE_DIR) / "fixtures" / "shaders" / "generated" /
                  "phong_n32_m8_nv2x.psh");
  std::stringstream text;
  text << f.rdbuf();
  ParseResult parsed = Parse(text.str(), "phong_n32_m8_nv2x.psh");
  if (!parsed.program) {
    p.error = "the Phong fixture does not parse";
    return p;
  }
  ValidationResult v = Validate(*parsed.program, p.profile);
  if (!v.valid() || !v.report.plan) {
    p.error = "the Phong fixture does not validate";
    return p;
  }
  p.program = *parsed.program;
  p.plan = *v.report.plan;
  ShaderInputs& in = p.inputs;
  in.pixels.width = in.pixels.height = kSide;
  for (int s = 0; s < 3; ++s) {
    StageBinding& b = in.stages[static_cast<size_t>(s)];
    b.bound = true;
    b.texture.width = b.texture.height = kMapSide;
    for (int i = 0; i < kMapSide * kMapSide; ++i)
      for (int c = 0; c < 4; ++c)
        b.texture.texels.push_back(static_cast<uint8_t>((i * (c + 3) + s) & 255));
    b.sampler.filter = filter;
  }
  in.pixels.color[0] =
      EvaluateAffine({{0.5f, 0.5f, 0.9f, 1}, {0.3f, 0, 0, 0}, {0, 0.3f, 0, 0}}, kSide, kSide);
  in.pixels.color[1] =
      EvaluateAffine({{0.6f, 0.4f, 0.8f, 1}, {0, 0.3f, 0, 0}, {0.3f, 0, 0, 0}}, kSide, kSide);
  return p;
}

void BM_Phong512(benchmark::State& state) {
  const auto engine = static_cast<Engine>(state.range(0));
  const Filter filter = state.range(1) != 0 ? Filter::kLinear : Filter::kNearest;
  state.SetLabel(
      fmt::format("{}, {}", EngineName(engine), filter == Filter::kLinear ? "linear" : "nearest"));
  Phong p = LoadPhong(filter);
  if (!p.error.empty()) {
    state.SkipWithError(p.error.c_str());
    return;
  }
  engine::Session session(Backend::kOsMesa);
  engine::RunRequest req{&p.program, &p.plan, p.profile, &p.inputs, {}};
  req.options.keep_stage_images = false;
  req.statistics = false;  // a plain render: r0 alone (docs/design.md decision 10)
  std::string why;
  auto cold = session.Run(engine, req, &why);  // compiles every program
  if (!cold) {
    state.SkipWithError(why.c_str());
    return;
  }
  engine::GlTimes sum;
  for (auto _ : state) {
    auto warm = session.Run(engine, req, &why);
    if (!warm) {
      state.SkipWithError(why.c_str());
      return;
    }
    const engine::GlTimes& t = warm->gl_times;
    sum.inputs_ms += t.inputs_ms;
    sum.upload_ms += t.upload_ms;
    sum.draw_ms += t.draw_ms;
    sum.readback_ms += t.readback_ms;
    sum.counts_ms += t.counts_ms;
  }
  const auto per = [&](double ms) { return ms / static_cast<double>(state.iterations()); };
  state.counters["cold_ms"] = cold->milliseconds;
  state.counters["compile_ms"] = cold->compile_milliseconds;
  state.counters["inputs_ms"] = per(sum.inputs_ms);
  state.counters["upload_ms"] = per(sum.upload_ms);
  state.counters["draw_ms"] = per(sum.draw_ms);
  state.counters["readback_ms"] = per(sum.readback_ms);
  state.counters["counts_ms"] = per(sum.counts_ms);
  state.counters["passes"] = static_cast<double>(cold->result.stages.size());
  state.SetItemsProcessed(state.iterations() * kSide * kSide);
}
// Args: engine, then 1 for bilinear maps (the fixture's) or 0 for nearest (how much of the
// cost is the exact 8-bit filter, which the native pass gets from the texture unit).
BENCHMARK(BM_Phong512)
    ->Args({static_cast<int>(Engine::kMultipass), 1})
    ->Args({static_cast<int>(Engine::kFused), 1})
    ->Args({static_cast<int>(Engine::kMultipass), 0})
    ->Args({static_cast<int>(Engine::kFused), 0})
    ->UseRealTime()  // llvmpipe renders on its own threads
    ->Unit(benchmark::kMillisecond);

// The fixture's arithmetic in float with native pow, as a translator would write it:
// I = KAmb + KDiff LDiff sat(N.L) + KSpec LSpec sat(N.H)^32 (LDiff = LSpec = 1, KAmb = 0.1).
constexpr char kNativePhong[] = R"(#version 120
uniform vec2 ps_target_size;
uniform sampler2D ps_normal;
uniform sampler2D ps_diffuse;
uniform sampler2D ps_specular;
uniform sampler2D ps_v0;
uniform sampler2D ps_v1;
void main() {
  vec2 uv = gl_FragCoord.xy / ps_target_size;
  vec3 n = texture2D(ps_normal, uv).rgb * 2.0 - 1.0;
  vec3 l = texture2D(ps_v0, uv).rgb * 2.0 - 1.0;
  vec3 h = texture2D(ps_v1, uv).rgb * 2.0 - 1.0;
  float nl = clamp(dot(n, l), 0.0, 1.0);
  float nh = clamp(dot(n, h), 0.0, 1.0);
  vec3 c = vec3(0.1) + texture2D(ps_diffuse, uv).rgb * nl +
           texture2D(ps_specular, uv).rgb * pow(nh, 32.0);
  gl_FragData[0] = vec4(c, pow(nh, 32.0));
}
)";

// One native frame: the maps and colour planes uploaded (maps filtered and wrapped by GL, as a
// translator would bind them), one draw, r0 read back.
void BM_Phong512_NativeFloatPass(benchmark::State& state) {
  Phong p = LoadPhong();
  NativeGl g;
  if (!p.error.empty() || !g.context) {
    state.SkipWithError((p.error + g.reason).c_str());
    return;
  }
  std::string log, why;
  const auto cold_start = std::chrono::steady_clock::now();
  const gl::GlProgram* program = g.cache->Get(gl::FullScreenVertexShader(), kNativePhong, &log);
  if (!program) {
    state.SkipWithError(log.c_str());
    return;
  }
  std::vector<std::unique_ptr<gl::FloatTexture>> maps, colors;
  std::vector<std::vector<glm::vec4>> map_texels(3);
  for (int s = 0; s < 3; ++s) {
    const auto& t = p.inputs.stages[static_cast<size_t>(s)].texture.texels;
    for (size_t i = 0; i + 3 < t.size(); i += 4)
      map_texels[static_cast<size_t>(s)].push_back(glm::vec4(t[i], t[i + 1], t[i + 2], t[i + 3]) /
                                                   255.0f);
    maps.push_back(gl::FloatTexture::Create(*g.context, kMapSide, kMapSide, &why));
    colors.push_back(gl::FloatTexture::Create(*g.context, kSide, kSide, &why));
  }
  auto target = gl::FloatTexture::Create(*g.context, kSide, kSide, &why);
  if (!target || !maps.back() || !colors.back()) {
    state.SkipWithError(why.c_str());
    return;
  }
  for (const auto& m : maps) LinearRepeat(*g.context, *m);
  gl::Pass pass;
  pass.program = program;
  pass.inputs = {{"ps_normal", maps[0].get(), false},
                 {"ps_diffuse", maps[1].get(), false},
                 {"ps_specular", maps[2].get(), false},
                 {"ps_v0", colors[0].get()},
                 {"ps_v1", colors[1].get()}};
  pass.outputs = {target.get()};
  pass.finish = true;
  std::vector<glm::vec4> back;
  auto frame = [&](double* draw_ms) {
    for (int s = 0; s < 3; ++s)
      maps[static_cast<size_t>(s)]->Upload(map_texels[static_cast<size_t>(s)]);
    for (int c = 0; c < 2; ++c)
      colors[static_cast<size_t>(c)]->Upload(p.inputs.pixels.color[static_cast<size_t>(c)]);
    if (!g.runner->Run(pass, &why, draw_ms)) return false;
    target->ReadInto(&back);
    return true;
  };
  double draw_ms = 0;
  if (!frame(&draw_ms)) {
    state.SkipWithError(why.c_str());
    return;
  }
  const double cold_ms = MsSince(cold_start);
  double draw_sum = 0;
  for (auto _ : state) {
    if (!frame(&draw_ms)) {
      state.SkipWithError(why.c_str());
      return;
    }
    draw_sum += draw_ms;
  }
  state.counters["cold_ms"] = cold_ms;
  state.counters["draw_ms"] = draw_sum / static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations() * kSide * kSide);
}
BENCHMARK(BM_Phong512_NativeFloatPass)->UseRealTime()->Unit(benchmark::kMillisecond);

// The unit of the multipass goal: one full-screen pass reading one RGBA32F register texture and
// writing one, drawn and finished.
void BM_CopyPass512(benchmark::State& state) {
  NativeGl g;
  if (!g.context) {
    state.SkipWithError(g.reason.c_str());
    return;
  }
  std::string log, why;
  const std::string copy = "#version 120\n" + std::string(gl::GlslFile("fetch.glsl")) +
                           "uniform sampler2D ps_src;\n"
                           "void main() { gl_FragData[0] = ps_fetch(ps_src); }\n";
  const gl::GlProgram* program = g.cache->Get(gl::FullScreenVertexShader(), copy, &log);
  auto src = gl::FloatTexture::Create(*g.context, kSide, kSide, &why);
  auto dst = gl::FloatTexture::Create(*g.context, kSide, kSide, &why);
  if (!program || !src || !dst) {
    state.SkipWithError((log + why).c_str());
    return;
  }
  src->Fill(glm::vec4(0.25f));
  gl::Pass pass;
  pass.program = program;
  pass.inputs = {{"ps_src", src.get()}};
  pass.outputs = {dst.get()};
  pass.finish = true;
  if (!g.runner->Run(pass, &why)) {  // the first draw JITs the program
    state.SkipWithError(why.c_str());
    return;
  }
  for (auto _ : state)
    if (!g.runner->Run(pass, &why)) {
      state.SkipWithError(why.c_str());
      return;
    }
  state.SetItemsProcessed(state.iterations() * kSide * kSide);
}
BENCHMARK(BM_CopyPass512)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ps1x::bench
