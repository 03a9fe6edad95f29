// Staging constraints on the GL stack (docs/technique.md section 3): the article's m = 8
// chain with all _x4 (fixtures/shaders/pow_m8.psh) run by the multipass engine shows no clipping
// at any intermediate stage for every n up to MaxN = 116.34 when its constants are A' = A K^(-1/m)
// and B' = B K^(-1/m) (src/power Fit and MaxN, an independent statement of the bound), and it clips
// at the intermediate squarings when the constants are forced past the bound (scaled beyond
// K^(-1/m), so that the chain's y_i = 4 y_(i-1)^2 exceeds the range).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "asm/parser.h"
#include "engine/engine.h"
#include "power/chain.h"
#include "power/fit.h"
#include "validate/validate.h"

namespace ps1x::engine {
namespace {

struct ChainRun {
  std::vector<std::array<int64_t, 4>> clipped;  // per live stage
  std::array<int64_t, 4> saturated{};           // first stage (the mad)
};

class Staging : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ifstream f(std::filesystem::path(PS1X_SOURCE_DIR) / "fixtures" / "shaders" / "pow_m8.psh");
    std::stringstream text;
    text << f.rdbuf();
    ParseResult parsed = Parse(text.str(), "pow_m8.psh");
    ASSERT_TRUE(parsed.program);
    m_program = *parsed.program;
    ValidationResult v = Validate(m_program, &m_profile);
    ASSERT_TRUE(v.valid() && v.report.plan);
    m_plan = *v.report.plan;
    // x = every 8-bit value: a 256 x 1 greyscale ramp on stage 0, pixel i reads texel i % 256.
    m_in.pixels.width = 37;
    m_in.pixels.height = 23;
    StageBinding& b = m_in.stages[0];
    b.bound = true;
    b.texture.width = 256;
    b.texture.height = 1;
    for (int k = 0; k < 256; ++k)
      for (int c = 0; c < 4; ++c) b.texture.texels.push_back(static_cast<uint8_t>(k));
    auto& tc = m_in.pixels.texcoord[0];
    for (int i = 0; i < 37 * 23; ++i)
      tc.push_back({(static_cast<float>(i % 256) + 0.5f) / 256.0f, 0.5f, 0, 1});
  }

  // Runs the chain with c0 = a', c1 = b' on the GL multipass engine; checks it against the
  // reference's counts on the way.
  ChainRun RunChain(double a_prime, double b_prime) {
    for (int i : {0, 1}) {
      const float v = static_cast<float>(i == 0 ? a_prime : b_prime);
      m_in.constants[static_cast<size_t>(i)] = {v, v, v, v};
      m_in.constant_set[static_cast<size_t>(i)] = true;
    }
    RunRequest request{&m_program, &m_plan, &m_profile, &m_in, {}};
    std::string why;
    auto gl = m_session.Run(Engine::kMultipass, request, &why);
    auto ref = m_session.Run(Engine::kReference, request, &why);
    ChainRun out;
    if (!gl || !ref) {
      ADD_FAILURE() << why;
      return out;
    }
    EXPECT_EQ(gl->result.stages.size(), 5u);  // tex, mad, three squarings
    for (size_t s = 0; s < gl->result.stages.size(); ++s) {
      out.clipped.push_back(gl->result.stages[s].counts.clipped);
      EXPECT_EQ(gl->result.stages[s].counts.clipped, ref->result.stages[s].counts.clipped);
      EXPECT_EQ(gl->result.stages[s].counts.saturated, ref->result.stages[s].counts.saturated);
    }
    if (gl->result.stages.size() > 1) out.saturated = gl->result.stages[1].counts.saturated;
    return out;
  }

  Profile m_profile = *FindBuiltinProfile("nv2x");
  Program m_program;
  Plan m_plan;
  ShaderInputs m_in;
  // PS1X_TEST_BACKEND=egl runs it on EGL (tests/gl/CMakeLists.txt variants).
  Session m_session{std::getenv("PS1X_TEST_BACKEND")
                        ? ParseBackend(std::getenv("PS1X_TEST_BACKEND")).value_or(Backend::kOsMesa)
                        : Backend::kOsMesa};
};

TEST_F(Staging, PowM8AllX4_NoClippingAtAnyStage_ForNUpToMaxN) {
  const power::ModifierChain chain = power::UniformChain(8, 2);
  Diagnostics diags;
  auto max_n = power::MaxN(chain, &diags);
  ASSERT_TRUE(max_n);
  EXPECT_NEAR(max_n->max_n, 116.34, 0.01);  // docs/technique.md: MaxN = 116.335
  const double c = power::KInvRoot(chain);
  for (double n : {8.0, 16.0, 32.0, 64.0, 100.0, 116.3}) {
    SCOPED_TRACE(n);
    power::FitOutcome fit = power::Fit(n, 8);
    ASSERT_TRUE(fit.fit);
    const double a = fit.fit->a * c, b = fit.fit->b * c;
    ASSERT_LE(a, 1.0);  // representable: no constant clamp below MaxN
    ASSERT_GE(b, -1.0);
    ChainRun run = RunChain(a, b);
    ASSERT_EQ(run.clipped.size(), 5u);
    // Intermediate stages: the mad (1) and the first two squarings (2, 3). The last squaring
    // is the output: there y_3 = K z^m is 1 at x = 1 exactly in reals and the rounded y_2 may
    // sit one step above 0.5, so the final range clamp may act at the top of the ramp (the
    // reference agrees, see RunChain); that is the output clamp, not a staging overflow.
    for (size_t s = 1; s + 1 < run.clipped.size(); ++s)
      for (int ch = 0; ch < 4; ++ch) EXPECT_EQ(run.clipped[s][ch], 0) << "stage " << s;
    std::printf("n = %.1f: final stage clipped %lld of %d pixels\n", n,
                static_cast<long long>(run.clipped[4][0]), 37 * 23);
  }
}

TEST_F(Staging, PowM8AllX4_ConstantsForcedPastTheBound_ClipAtTheSquarings) {
  const power::ModifierChain chain = power::UniformChain(8, 2);
  const double c = power::KInvRoot(chain);
  power::FitOutcome fit = power::Fit(32.0, 8);
  ASSERT_TRUE(fit.fit);
  // z' = 1.5 K^(-1/m) (A x + B) reaches 0.111 at x = 1: y0 = 0.446, y1 = 0.80, y2 = 2.5 > 1.
  ChainRun run = RunChain(1.5 * fit.fit->a * c, 1.5 * fit.fit->b * c);
  ASSERT_EQ(run.clipped.size(), 5u);
  int64_t intermediate = 0;
  for (size_t s = 2; s + 1 < run.clipped.size(); ++s) intermediate += run.clipped[s][0];
  EXPECT_GT(intermediate, 0) << "the squarings must clip once the bound is passed";
  for (int ch = 0; ch < 4; ++ch) EXPECT_EQ(run.clipped[1][ch], 0) << "the mad is _sat'ed";
}

}  // namespace
}  // namespace ps1x::engine
