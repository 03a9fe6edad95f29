// Engine internals, measured with Google Benchmark: the reference interpreter's cost
// per pixel, GLSL emission, a warm program-cache lookup, one 512x512 pass, and a whole fused /
// multipass run through engine::Session. Run: build/bench/ps1x_engine_bench. Cases that cannot
// run here (no GL context, an engine not in this build) report SkipWithError.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "asm/parser.h"
#include "bench/methods.h"
#include "bench/native_pass.h"
#include "codegen/fused_emitter.h"
#include "codegen/stage_emitter.h"
#include "common/heap.h"
#include "engine/engine.h"
#include "gl/context.h"
#include "gl/glsl_library.h"
#include "gl/pass.h"
#include "gl/program_cache.h"
#include "gl/texture.h"
#include "reference/interpreter.h"
#include "validate/validate.h"

namespace ps1x::bench {
namespace {

// A validated shader of the catalogue (the article's m = 8 chain, the 1D table, successive
// multiplications), with its sweep inputs at a chosen size.
struct Fixture {
  Method method;
  Program program;
  Plan plan;
  const Profile* profile = nullptr;
  bool ok = false;
};

Fixture Load(const std::string& id) {
  Fixture f;
  CatalogOptions o;
  o.ms = {8};
  o.per_pixel_rows = 2;
  o.lut2d_step = 128;
  for (Method& m : BuildCatalog(o))
    if (m.id == id && m.fits) f.method = std::move(m);
  if (f.method.id.empty()) return f;
  f.profile = FindBuiltinProfile(f.method.profile);
  ParseResult parsed = Parse(f.method.shader, id);
  if (!parsed.program) return f;
  ValidationResult v = Validate(*parsed.program, f.profile);
  if (!v.valid()) return f;
  f.program = *parsed.program;
  f.plan = *v.report.plan;
  f.ok = true;
  return f;
}

const char* const kIds[] = {"approx-m8-uniform-qa@nv2x", "approx-m8-uniform-qa@r200",
                            "lut1d-table@r200", "successive@nv2x", "approx-m8-perpixel-qa@float"};

void BM_ReferencePerPixel(benchmark::State& state) {
  Fixture f = Load(kIds[state.range(0)]);
  if (!f.ok) {
    state.SkipWithError("fixture does not build");
    return;
  }
  state.SetLabel(f.method.id);
  const int side = 128;
  ShaderInputs in = MakeInputs(f.method, side, side);
  ReferenceOptions opts;
  opts.keep_stage_images = false;
  for (auto _ : state) {
    ReferenceOutput out = RunReference(f.program, f.plan, *f.profile, in, opts);
    benchmark::DoNotOptimize(out.result.r0.values.data());
  }
  state.SetItemsProcessed(state.iterations() * side * side);  // items/s = pixels/s
}
BENCHMARK(BM_ReferencePerPixel)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

// An arithmetic-only shader (the article's chain on v0.r), so emission needs no texture stages.
constexpr char kArithmeticShader[] =
    "ps.1.4\n"
    "def c0, 0, 0, 0, 0.1426\n"
    "def c1, 0, 0, 0, -0.0682\n"
    "mad_x4_sat r0.a, v0.r, c0.a, c1.a\n"
    "mul_x4 r0.a, r0.a, r0.a\n"
    "mul_x4 r0.a, r0.a, r0.a\n"
    "mul_x4 r0, r0.a, r0.a\n";

struct Arithmetic {
  Program program;
  Plan plan;
  const Profile* profile = FindBuiltinProfile("r200");
};
Arithmetic LoadArithmetic() {
  Arithmetic a;
  a.program = *Parse(kArithmeticShader, "chain.psh").program;
  a.plan = *Validate(a.program, a.profile).report.plan;
  return a;
}

void BM_EmitStages(benchmark::State& state) {
  Arithmetic a = LoadArithmetic();
  std::string why;
  for (auto _ : state) {
    for (const Stage& s : a.plan.stages) {
      codegen::StageShader out;
      if (!codegen::EmitStage(a.program, s, *a.profile, &out, &why)) {
        state.SkipWithError(why.c_str());
        return;
      }
      benchmark::DoNotOptimize(out.fragment.data());
    }
  }
}
BENCHMARK(BM_EmitStages)->Unit(benchmark::kMicrosecond);

void BM_EmitFused(benchmark::State& state) {
  Arithmetic a = LoadArithmetic();
  std::string why;
  for (auto _ : state) {
    codegen::FusedShader out;
    if (!codegen::EmitFused(a.program, a.plan, *a.profile, &out, &why)) {
      state.SkipWithError(why.c_str());
      return;
    }
    benchmark::DoNotOptimize(out.fragment.data());
  }
}
BENCHMARK(BM_EmitFused)->Unit(benchmark::kMicrosecond);

// A context per benchmark case (tens of milliseconds, outside the timed loop): no shared state.
struct Gl {
  std::unique_ptr<gl::GlContext> context;
  std::unique_ptr<gl::ProgramCache> cache;
  std::unique_ptr<gl::PassRunner> runner;
  std::string reason;
};
std::unique_ptr<Gl> MakeGl() {
  auto x = std::make_unique<Gl>();
  x->context = gl::CreateContext(Backend::kOsMesa, &x->reason);
  if (x->context) {
    x->cache = std::make_unique<gl::ProgramCache>(*x->context);
    x->runner = std::make_unique<gl::PassRunner>(*x->context, x->cache.get());
  }
  return x;
}

void BM_ProgramCacheWarmLookup(benchmark::State& state) {
  auto owned = MakeGl();
  Gl& g = *owned;
  if (!g.context) {
    state.SkipWithError(g.reason.c_str());
    return;
  }
  const std::string vs = gl::FullScreenVertexShader(), fs = NativeFragmentShader("pow(x, n)");
  std::string log;
  if (!g.cache->Get(vs, fs, &log)) {
    state.SkipWithError(log.c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(g.cache->Get(vs, fs, &log));
}
BENCHMARK(BM_ProgramCacheWarmLookup);

// The native pass Wine/DXVK would run: one draw of pow(x, n) at 512x512, finished.
void BM_NativePowPass512(benchmark::State& state) {
  auto owned = MakeGl();
  Gl& g = *owned;
  if (!g.context) {
    state.SkipWithError(g.reason.c_str());
    return;
  }
  std::string why, log;
  const gl::GlProgram* program =
      g.cache->Get(gl::FullScreenVertexShader(), NativeFragmentShader("pow(x, n)"), &log);
  auto in = gl::FloatTexture::Create(*g.context, 512, 512, &why);
  auto out = gl::FloatTexture::Create(*g.context, 512, 512, &why);
  if (!program || !in || !out) {
    state.SkipWithError((log + why).c_str());
    return;
  }
  in->Fill({0.5f, 0.5f, 0.5f, 1.0f});
  gl::Pass pass;
  pass.program = program;
  pass.inputs = {{"ps_x", in.get()}};
  pass.uniforms = {{"ps_n", {20.0f, 0, 0, 0}}};
  pass.outputs = {out.get()};
  pass.finish = true;
  for (auto _ : state)
    if (!g.runner->Run(pass, &why)) {
      state.SkipWithError(why.c_str());
      return;
    }
  state.SetItemsProcessed(state.iterations() * 512 * 512);
}
BENCHMARK(BM_NativePowPass512)->UseRealTime()->Unit(benchmark::kMillisecond);

// A whole warm run of the article's shader through a Session (compile excluded: the first run is
// made before timing).
void BM_SessionRun512(benchmark::State& state) {
  const auto engine = static_cast<Engine>(state.range(0));
  Fixture f = Load("approx-m8-uniform-qa@r200");
  if (!f.ok) {
    state.SkipWithError("fixture does not build");
    return;
  }
  state.SetLabel(std::string(EngineName(engine)));
  ShaderInputs in = MakeInputs(f.method, 512, 512);
  engine::Session session(Backend::kOsMesa);
  engine::RunRequest req;
  req.program = &f.program;
  req.plan = &f.plan;
  req.profile = f.profile;
  req.inputs = &in;
  req.options.keep_stage_images = false;
  std::string why;
  if (!session.Run(engine, req, &why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  for (auto _ : state)
    if (!session.Run(engine, req, &why)) {
      state.SkipWithError(why.c_str());
      return;
    }
  state.SetItemsProcessed(state.iterations() * 512 * 512);
}
BENCHMARK(BM_SessionRun512)
    ->Arg(static_cast<int>(Engine::kReference))
    ->Arg(static_cast<int>(Engine::kMultipass))
    ->Arg(static_cast<int>(Engine::kFused))
    ->UseRealTime()  // llvmpipe renders on its own threads: CPU time of this one says little
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ps1x::bench

int main(int argc, char** argv) {
  ps1x::KeepLargeBuffersInHeap();  // as the ps1x CLI does
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
