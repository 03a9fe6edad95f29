#include "gl/pass.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "gl/gl_test_util.h"
#include "profile/profile.h"

namespace ps1x::gl {
namespace {

using testing::GlHarness;

bool SameBits(float a, float b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(Pass, Clear_FloatTarget_KeepsValuesOutsideUnitRange) {
  GlHarness h;
  ASSERT_NE(h.context, nullptr) << h.reason;
  auto t = h.Texture(7, 5);
  std::string why;
  ASSERT_TRUE(h.runner->Clear(t.get(), {5.0f, -3.0f, 0.25f, 1e6f}, &why)) << why;
  for (const glm::vec4& v : t->Read()) {
    ASSERT_EQ(v, glm::vec4(5.0f, -3.0f, 0.25f, 1e6f));
  }
}

TEST(Pass, Upload_Readback_RoundTripsEveryBit) {
  GlHarness h;
  ASSERT_NE(h.context, nullptr) << h.reason;
  const int w = 13, hgt = 11;
  std::vector<glm::vec4> texels;
  for (int i = 0; i < w * hgt; ++i) {
    // Counts past 2^23, fractions, negatives, a denormal-free tiny value.
    const float f = static_cast<float>(i);
    texels.push_back({f * 65537.0f, -f / 3.0f, 1.0f / (f + 1.0f), -1e-30f * f});
  }
  auto t = h.Texture(w, hgt, texels);
  std::vector<glm::vec4> back = t->Read();
  ASSERT_EQ(back.size(), texels.size());
  for (size_t i = 0; i < texels.size(); ++i)
    for (int c = 0; c < 4; ++c) ASSERT_TRUE(SameBits(back[i][c], texels[i][c])) << i << "," << c;
}

// One draw: gl_FragData[0] copies the input bit for bit (texel-centre nearest fetch),
// [1] holds a uniform unclamped (5 and -3, docs/design.md pitfall 5), [2] each pixel's position, so
// every pixel ran exactly once and at the texel it is stored in (no flip, no offset).
TEST(Pass, FullScreenQuad_CopiesInputAndWritesUnclampedValues) {
  GlHarness h;
  ASSERT_NE(h.context, nullptr) << h.reason;
  const int w = 37, hgt = 19;  // not powers of two
  std::vector<glm::vec4> texels;
  for (int i = 0; i < w * hgt; ++i) {
    const float f = static_cast<float>(i);
    texels.push_back({f, -f * 7.0f - 0.5f, f / 7.0f, 16777215.0f - f});
  }
  auto in = h.Texture(w, hgt, texels);
  auto copy = h.Texture(w, hgt), value = h.Texture(w, hgt), position = h.Texture(w, hgt);
  Profile float_profile = *FindBuiltinProfile("float");
  const GlProgram* program = h.Program(FragmentPrelude(float_profile), "test_pass.frag");
  ASSERT_NE(program, nullptr);
  Pass pass;
  pass.program = program;
  pass.inputs = {{"ps_in", in.get()}};
  pass.uniforms = {{"ps_value", {5.0f, -3.0f, 1e30f, -0.0f}}};
  pass.outputs = {copy.get(), value.get(), position.get()};
  pass.finish = true;
  std::string why;
  ASSERT_TRUE(h.runner->Run(pass, &why)) << why;
  EXPECT_GE(program->first_draw_ms, 0.0);

  const auto c = copy->Read(), v = value->Read(), p = position->Read();
  for (int y = 0; y < hgt; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y * w + x);
      for (int k = 0; k < 4; ++k) ASSERT_TRUE(SameBits(c[i][k], texels[i][k])) << x << "," << y;
      ASSERT_EQ(v[i], glm::vec4(5.0f, -3.0f, 1e30f, 0.0f));
      ASSERT_TRUE(std::signbit(v[i].w)) << "-0.0 must survive";
      ASSERT_EQ(p[i], glm::vec4(static_cast<float>(x), static_cast<float>(y), 0.0f, 1.0f));
    }
  }
}

TEST(Pass, Run_InputAlsoOutput_IsRefused) {
  GlHarness h;
  ASSERT_NE(h.context, nullptr) << h.reason;
  auto t = h.Texture(4, 4);
  const GlProgram* program =
      h.Program(FragmentPrelude(*FindBuiltinProfile("float")), "test_pass.frag");
  ASSERT_NE(program, nullptr);
  Pass pass;
  pass.program = program;
  pass.inputs = {{"ps_in", t.get()}};
  pass.outputs = {t.get()};
  std::string why;
  EXPECT_FALSE(h.runner->Run(pass, &why));
  EXPECT_NE(why.find("also an output"), std::string::npos) << why;
}

TEST(Pass, Run_UnknownSampler_NamesIt) {
  GlHarness h;
  ASSERT_NE(h.context, nullptr) << h.reason;
  auto in = h.Texture(4, 4), out = h.Texture(4, 4);
  const GlProgram* program =
      h.Program(FragmentPrelude(*FindBuiltinProfile("float")), "test_pass.frag");
  ASSERT_NE(program, nullptr);
  Pass pass;
  pass.program = program;
  pass.inputs = {{"ps_nope", in.get()}};
  pass.outputs = {out.get()};
  std::string why;
  EXPECT_FALSE(h.runner->Run(pass, &why));
  EXPECT_NE(why.find("ps_nope"), std::string::npos) << why;
}

TEST(ProgramCache, SameText_CompilesOnce_OptionsAndTextSeparateKeys) {
  GlHarness h;
  ASSERT_NE(h.context, nullptr) << h.reason;
  const std::string vs = FullScreenVertexShader();
  const std::string fs =
      FragmentPrelude(*FindBuiltinProfile("float")) + std::string(GlslFile("test_pass.frag"));
  std::string log;
  const GlProgram* a = h.cache->Get(vs, fs, &log);
  const GlProgram* b = h.cache->Get(vs, fs, &log);
  const GlProgram* c = h.cache->Get(vs, fs, &log, "other options");
  const GlProgram* d = h.cache->Get(vs, fs + "\n// a comment makes another program\n", &log);
  ASSERT_NE(a, nullptr) << log;
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, d);
  EXPECT_EQ(h.cache->stats().compiles, 3);
  EXPECT_EQ(h.cache->stats().hits, 1);
  EXPECT_EQ(h.cache->stats().failures, 0);
  EXPECT_GT(a->link_ms, 0.0);
  EXPECT_EQ(h.cache->size(), 3u);
}

TEST(ProgramCache, CompileError_ReturnsLogWithNumberedSource_AndCachesTheFailure) {
  GlHarness h;
  ASSERT_NE(h.context, nullptr) << h.reason;
  const std::string bad = "#version 120\nvoid main() {\n  gl_FragColor = undefined_name;\n}\n";
  std::string log;
  EXPECT_EQ(h.cache->Get(FullScreenVertexShader(), bad, &log), nullptr);
  EXPECT_NE(log.find("fragment shader does not compile"), std::string::npos) << log;
  EXPECT_NE(log.find("   3 |   gl_FragColor = undefined_name;"), std::string::npos) << log;
  std::string again;
  EXPECT_EQ(h.cache->Get(FullScreenVertexShader(), bad, &again), nullptr);
  EXPECT_EQ(again, log);
  EXPECT_EQ(h.cache->stats().compiles, 1);
  EXPECT_EQ(h.cache->stats().failures, 1);
}

}  // namespace
}  // namespace ps1x::gl
