#include "power/design.h"

#include <gtest/gtest.h>

#include <cmath>

#include "power/chain_eval.h"
#include "power/shader_gen.h"

#if defined(PS1X_POWER_HAVE_PARSER) && defined(PS1X_POWER_HAVE_VALIDATOR) && \
    defined(PS1X_POWER_HAVE_REFERENCE)
#include "asm/parser.h"
#include "reference/interpreter.h"
#include "validate/validate.h"
#endif

namespace ps1x::power {
namespace {

const Profile& Nv2x() {
  return *FindBuiltinProfile("nv2x");
}

// Independent statement in long double, from docs/arithmetic.md: every instruction rounds its
// exact result once, to nearest with ties up, on the 1/255 grid, then _sat, then the range
// [-256, 255]; 8-bit inputs are their own counts (D = 255). Split design: v = sat(4 (1 - x))
// or 1 - x by the flag, z = sat(4 (c - A' v)), then mul, mul_x2, mul_x4.
long double Round(long double v) {
  return std::floor(v + 0.5L);
}
long double Sat(long double k) {
  return std::min(std::max(k, 0.0L), 255.0L);
}
long double HandSplit(int x, int a, int c, int flag) {
  const long double d = 255;
  long double v = flag ? Sat(Round(4 * (d - x))) : d - x;
  long double z = Sat(Round(4 * (c * d - a * v) / d));
  const int shifts[] = {1, 2, 4};
  for (int s : shifts) z = std::min(Round(s * z * z / d), 255.0L);
  return z;
}
long double HandError(int a, int c, int flag, long double n) {
  long double worst = 0;
  for (int k = 0; k < 256; ++k)
    worst = std::max(worst, std::fabs(HandSplit(k, a, c, flag) / 255 - std::pow(k / 255.0L, n)));
  return worst;
}

TEST(Design, SplitMatchesHandDerivation) {
  const Design& d = *FindDesign("split");
  for (int flag : {0, 1})
    for (int c : {0, 1, 45, 64, 255})
      for (int a = 0; a < 256; a += 5)
        for (int x = 0; x < 256; ++x)
          ASSERT_EQ(EvalDesign(d, x, a, c, Nv2x(), flag), HandSplit(x, a, c, flag))
              << "x=" << x << " a=" << a << " c=" << c << " flag=" << flag;
}

// Hard cases, each value derived by hand in the comment.
TEST(Design, HardCases) {
  const Design& d = *FindDesign("split");
  const Profile& p = Nv2x();
  // x = 1: v = 0 either way, z = 4 c = 180 (c = 45), 180^2/255 = 127.06 -> 127,
  // 2 127^2/255 = 126.502 -> 127, 4 127^2 / 255 = 253.004 -> 253.
  EXPECT_EQ(EvalDesign(d, 255, 200, 45, p, 1), 253);
  EXPECT_EQ(EvalDesign(d, 255, 0, 45, p, 0), 253);
  // x = 0: v = 1 (255), z = sat(4 (45 - a)) = 0 for a >= 45: the chain holds 0.
  EXPECT_EQ(EvalDesign(d, 0, 45, 45, p, 0), 0);
  EXPECT_EQ(EvalDesign(d, 0, 255, 45, p, 1), 0);
  // A' texel 0: z = 4 c for every x; texel 255 with the high regime: the first step below 1
  // (x = 254) gives v = 4, z = 4 (45 * 255 - 255 * 4) / 255 = 164 exactly; 164^2/255 = 105.47
  // -> 105; 2 105^2/255 = 86.47 -> 86; 4 86^2/255 = 116.02 -> 116.
  EXPECT_EQ(EvalDesign(d, 128, 0, 45, p, 1), EvalDesign(d, 255, 0, 45, p, 1));
  EXPECT_EQ(EvalDesign(d, 254, 255, 45, p, 1), 116);
  // The prescale's clamp: 4 (1 - x) saturates at x <= 191 (4 * 64 = 256 > 255): x = 191 and
  // x = 0 give the same output in the high regime.
  EXPECT_EQ(EvalDesign(d, 191, 50, 45, p, 1), EvalDesign(d, 0, 50, 45, p, 1));
  // c = 255: z = sat(4 (255 - a v)/255) clamps at 1 near x = 1, and the squarings with
  // mul_x2 and mul_x4 clamp at the range top: 255 -> 255 -> 510 -> 255, 4 255^2 -> 255.
  EXPECT_EQ(EvalDesign(d, 250, 10, 255, p, 1), 255);
}

// n at the ends of the range and near m: the search's error equals the long double error of
// the chosen texels, and stays within the design's reported worst case.
TEST(Design, SearchErrorsMatchLongDouble) {
  const Design& d = *FindDesign("split");
  std::vector<double> ns = {8, 9, 16, 115, 116};
  auto r = SearchDesign(d, ns, Nv2x(), nullptr);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->entries.size(), ns.size());
  for (const auto& e : r->entries) {
    long double want = HandError(e.a_texel, static_cast<int>(r->c), e.flag, e.n);
    EXPECT_NEAR(e.error, static_cast<double>(want), 1e-12) << "n=" << e.n;
    EXPECT_LE(e.error, 0.03) << "n=" << e.n;
  }
}

// The whole search over n in [8, 116] reaches the target 0.03 on nv2x; the article's own
// constants do not (docs/technique.md 6 gives 0.082 for the 1/255 grid).
TEST(Design, SplitBeatsTargetArticleDoesNot) {
  std::vector<double> ns;
  for (int n = 8; n <= 116; ++n) ns.push_back(n);
  auto split = SearchDesign(*FindDesign("best"), ns, Nv2x(), nullptr);
  auto article = SearchDesign(*FindDesign("article"), ns, Nv2x(), nullptr);
  ASSERT_TRUE(split && article);
  EXPECT_LE(split->worst, 0.03);
  EXPECT_GT(article->worst, 0.08);
  for (const auto& e : split->entries)  // the float-free check of every n
    EXPECT_NEAR(e.error, static_cast<double>(HandError(e.a_texel, 45, e.flag, e.n)), 1e-12);
  EXPECT_EQ(split->c, 45);
}

TEST(Design, Refusals) {
  Diagnostics d;
  EXPECT_FALSE(SearchDesign(*FindDesign("split"), {16}, *FindBuiltinProfile("float"), &d));
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d.back().code, "T050");
  EXPECT_EQ(FindDesign("no-such"), nullptr);
  ShaderOptions o;
  o.design = "no-such";
  o.profile = Nv2x();
  Diagnostics d2;
  EXPECT_FALSE(GeneratePowerShader(o, &d2));
  ASSERT_FALSE(d2.empty());
  EXPECT_EQ(d2.back().code, "T043");
}

// pow texture --design: the texel of each n is the search's (same c), n outside the range is
// counted and left 0, and the flag follows the regime.
TEST(Design, TranslateForDesignUsesTheSearchTexels) {
  const Design& d = *FindDesign("split");
  std::vector<double> ns;
  for (int n = 8; n <= 116; ++n) ns.push_back(n);
  auto r = SearchDesign(d, ns, Nv2x(), nullptr);
  ASSERT_TRUE(r);
  std::vector<float> map = {8, 9, 50, 116, 7.5f, 117, NAN, 116};
  auto t = TranslateForDesign(map, 4, 2, d, 8, 116, Nv2x(), nullptr);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->c, r->c);
  EXPECT_EQ(t->out_of_range, 3);
  EXPECT_EQ(t->first_out_of_range, std::make_pair(0, 1));  // 7.5 at (0, 1)
  EXPECT_EQ(t->distinct_n, 4);                             // 8, 9, 50, 116
  const int index[] = {0, 1, 2, 3};
  for (int i : index) {
    const DesignEntry& e = r->entries[static_cast<size_t>(map[i] - 8)];
    EXPECT_EQ(t->alpha[i], e.a_texel) << "n=" << map[i];
    EXPECT_EQ(t->flag[i], e.flag ? 255 : 0) << "n=" << map[i];
  }
  EXPECT_EQ(t->alpha[4], 0);
  EXPECT_EQ(t->alpha[5], 0);
  // Designs without a split carry no flag.
  auto u = TranslateForDesign({50}, 1, 1, *FindDesign("pre2"), 8, 116, Nv2x(), nullptr);
  ASSERT_TRUE(u);
  EXPECT_TRUE(u->flag.empty());
  // The article's design keeps its own texels, A' = round(255 A K^(-1/m)), the ones whose error
  // SearchDesign reports for it, not the exhaustive best (which is article-opt's business).
  const Design& article = *FindDesign("article");
  auto ra = SearchDesign(article, {20, 64, 101}, Nv2x(), nullptr);
  auto ta = TranslateForDesign({20, 64, 101}, 3, 1, article, 20, 101, Nv2x(), nullptr);
  ASSERT_TRUE(ra && ta);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(ta->alpha[i], ra->entries[i].a_texel) << i;
}

#if defined(PS1X_POWER_HAVE_PARSER) && defined(PS1X_POWER_HAVE_VALIDATOR) && \
    defined(PS1X_POWER_HAVE_REFERENCE)
// A 256x256 frame: pixel (x, y) samples x on stage 0 (red), A' = y on stage 1 (alpha) and the
// flag on stage 2 (alpha).
ShaderInputs GridInputs(int flag) {
  ShaderInputs in;
  in.pixels.width = 256;
  in.pixels.height = 256;
  for (int s = 0; s < 3; ++s) {
    in.pixels.texcoord[s].resize(256 * 256);
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x)
        in.pixels.texcoord[s][y * 256 + x] = glm::vec4((static_cast<float>(x) + 0.5f) / 256,
                                                       (static_cast<float>(y) + 0.5f) / 256, 0, 1);
  }
  auto bind = [&](int s, auto texel) {
    StageBinding& b = in.stages[s];
    b.bound = true;
    b.sampler.wrap = Wrap::kClamp;
    b.texture.width = 256;
    b.texture.height = 256;
    b.texture.texels.resize(4 * 256 * 256);
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x)
        for (int c = 0; c < 4; ++c)
          b.texture.texels[4 * (y * 256 + x) + c] = static_cast<uint8_t>(texel(x, y, c));
  };
  bind(0, [](int x, int, int c) { return c == 3 ? 255 : x; });
  bind(1, [](int, int y, int) { return y; });
  bind(2, [&](int, int, int) { return flag ? 255 : 0; });
  return in;
}

// Every named design's plain shader on the reference interpreter equals EvalDesign at every
// (x, A') and regime: the search evaluates what the engines run.
TEST(Design, PlainShaderOnReferenceMatchesEvalDesign) {
  for (const auto& design : NamedDesigns())
    for (int flag : {0, 1}) {
      if (!design.low_prescale && flag == 0) continue;
      ShaderOptions o;
      o.use = ShaderUse::kPlain;
      o.design = design.name;
      o.profile = Nv2x();
      o.n_min = 100;  // the constants do not change what is compared; a short range is fast
      o.n_max = 101;
      Diagnostics d;
      auto g = GeneratePowerShader(o, &d);
      ASSERT_TRUE(g) << design.name << ": " << (d.empty() ? "" : d.back().message);
      ParseResult pr = Parse(g->text, "gen.psh");
      ASSERT_TRUE(pr.program) << g->text;
      ValidationResult v = Validate(*pr.program, &o.profile);
      ASSERT_TRUE(v.valid() && v.report.plan) << design.name << "\n" << g->text;
      ReferenceOutput out = RunReference(*pr.program, *v.report.plan, o.profile, GridInputs(flag));
      ASSERT_EQ(out.result.r0.values.size(), 256u * 256u);
      for (int a = 0; a < 256; ++a)
        for (int x = 0; x < 256; ++x)
          ASSERT_EQ(out.result.r0.values[a * 256 + x][0],
                    static_cast<double>(EvalDesign(design, x, a, g->c_count, o.profile, flag)))
              << design.name << " x=" << x << " a=" << a << " flag=" << flag;
    }
}
#endif

}  // namespace
}  // namespace ps1x::power
