// Timings for the README (issue 4 "Performance"), not a test: disabled by default, run with
//   MESA_SHADER_CACHE_DISABLE=true ps1x_engine_test --gtest_also_run_disabled_tests \
//     --gtest_filter=*Timing*
// A 512x512 Phong-like shader (fixtures/shaders/generated/phong_n32_m8_nv2x.psh, textures on
// stages 0-2): cold (a fresh session: every program compiled) and warm (the same session again)
// per engine. No assertion on time (the brief: no timing asserts).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "asm/parser.h"
#include "engine/engine.h"
#include "validate/validate.h"

namespace ps1x::engine {
namespace {

TEST(Timing, DISABLED_Phong512_ColdAndWarm) {
  std::ifstream f(std::filesystem::path(PS1X_SOURCE_DIR) / "fixtures" / "shaders" / "generated" /
                  "phong_n32_m8_nv2x.psh");
  std::stringstream text;
  text << f.rdbuf();
  ParseResult parsed = Parse(text.str(), "phong");
  ASSERT_TRUE(parsed.program);
  const Profile& profile = *FindBuiltinProfile("nv2x");
  ValidationResult v = Validate(*parsed.program, &profile);
  ASSERT_TRUE(v.valid() && v.report.plan);
  const int n = 512;
  ShaderInputs in;
  in.pixels.width = in.pixels.height = n;
  for (int s = 0; s < 3; ++s) {
    StageBinding& b = in.stages[static_cast<size_t>(s)];
    b.bound = true;
    b.texture.width = b.texture.height = 64;
    for (int i = 0; i < 64 * 64; ++i)
      for (int c = 0; c < 4; ++c)
        b.texture.texels.push_back(static_cast<uint8_t>((i * (c + 3) + s) & 255));
    b.sampler.filter = Filter::kLinear;
  }
  in.pixels.color[0] =
      EvaluateAffine({{0.5f, 0.5f, 0.9f, 1}, {0.3f, 0, 0, 0}, {0, 0.3f, 0, 0}}, n, n);
  in.pixels.color[1] =
      EvaluateAffine({{0.6f, 0.4f, 0.8f, 1}, {0, 0.3f, 0, 0}, {0.3f, 0, 0, 0}}, n, n);
  ReferenceOptions options;
  options.keep_stage_images = false;
  RunRequest request{&*parsed.program, &*v.report.plan, &profile, &in, options};
  for (EngineKind kind : {EngineKind::kMultipass, EngineKind::kFused}) {
    Session session(BackendKind::kOsMesa);
    std::string why;
    auto cold = session.Run(kind, request, &why);
    ASSERT_TRUE(cold) << why;
    double warm_total = 0;
    const int frames = 5;
    for (int i = 0; i < frames; ++i) {
      auto warm = session.Run(kind, request, &why);
      ASSERT_TRUE(warm) << why;
      warm_total += warm->milliseconds;
    }
    std::printf(
        "%s 512x512 %zu stages: cold %.1f ms (%d programs, %.1f ms compiling), warm %.1f "
        "ms/frame\n",
        std::string(EngineName(kind)).c_str(), v.report.plan->stages.size(), cold->milliseconds,
        cold->programs_compiled, cold->compile_milliseconds, warm_total / frames);
  }
  Session session(BackendKind::kOsMesa);
  std::string why;
  auto t0 = session.Run(EngineKind::kReference, request, &why);
  ASSERT_TRUE(t0);
  std::printf("reference 512x512: %.1f ms; %s\n", t0->milliseconds,
              session.RendererDescription().c_str());
}

}  // namespace
}  // namespace ps1x::engine
