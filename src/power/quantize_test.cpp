#include "power/quantize.h"

#include <gtest/gtest.h>

#include <cmath>

#include "power/chain_eval.h"

namespace ps1x::power {
namespace {

const Profile& Named(const char* name) {
  return *FindBuiltinProfile(name);
}

TEST(Quantize, FloatFitErrors_MatchTechniqueSimulation) {
  // docs/technique.md section 6 (an independent simulation): per-pixel form, m = 8, all _x4,
  // float-fit constants, max error over the 256 inputs.
  struct Row {
    double n;
    double grid255;
    double grid256;
  };
  ModifierChain chain = UniformChain(8, 2);
  for (Row r : {Row{16, 0.074, 0.048}, Row{64, 0.050, 0.044}, Row{100, 0.082, 0.036},
                Row{116, 0.034, 0.016}}) {
    Diagnostics d;
    // Windows of 0: only the float-fit constants are evaluated (the search is tested below).
    auto nv = OptimizePerPixel({r.n}, chain, Named("nv2x"), &d, 0, 0);
    auto dx = OptimizePerPixel({r.n}, chain, Named("d3d8-min"), &d, 0, 0);
    ASSERT_TRUE(nv && dx) << r.n;
    EXPECT_NEAR(nv->worst_fit, r.grid255, 0.001) << r.n;
    EXPECT_NEAR(dx->worst_fit, r.grid256, 0.001) << r.n;
    EXPECT_DOUBLE_EQ(nv->worst_best, nv->worst_fit);
  }
}

TEST(Quantize, OptimizedN100_MatchesTechnique) {
  // docs/technique.md section 6: on the 1/255 grid n = 100 goes from 0.082 to 0.024.
  Diagnostics d;
  auto q = OptimizePerPixel({100}, UniformChain(8, 2), Named("nv2x"), &d);
  ASSERT_TRUE(q);
  EXPECT_NEAR(q->worst_best, 0.024, 0.001);
  // The entry's texel and c reproduce the reported error when evaluated again.
  EXPECT_DOUBLE_EQ(PerPixelChainError(100, q->entries[0].best_texel, q->c_best, UniformChain(8, 2),
                                      Named("nv2x")),
                   q->worst_best);
}

TEST(Quantize, UniformWindowHoldsTheGlobalOptimum_N100) {
  // Exhaustive over every representable A' in [0,1] and B' in [-1,0] on nv2x: the windowed
  // search finds the same minimum.
  const Profile& p = Named("nv2x");
  ModifierChain chain = UniformChain(8, 2);
  PowerFit fit = *Fit(100, 8).fit;
  Diagnostics d;
  auto q = OptimizeUniform(fit, chain, p, &d);
  ASSERT_TRUE(q);
  double best = 1e9;
  for (int a = 0; a <= 255; ++a)
    for (int b = -255; b <= 0; ++b) {
      double worst = 0;
      for (int k = 0; k < 256 && worst < best; ++k)
        worst = std::max(worst, std::fabs(EvalUniformChain(k, a, b, chain, p) / 255.0 -
                                          std::pow(k / 255.0, 100.0)));
      best = std::min(best, worst);
    }
  EXPECT_DOUBLE_EQ(q->optimized.error, best);
  EXPECT_LE(q->optimized.error, q->float_fit.error);
  EXPECT_DOUBLE_EQ(UniformChainError(100, q->optimized.a_prime, q->optimized.b_prime, chain, p),
                   q->optimized.error);
}

TEST(Quantize, OptimizedNeverWorse_AllProfiles) {
  for (const char* name : {"nv2x", "d3d8-min", "r200", "float"}) {
    const Profile& p = Named(name);
    for (int m : {2, 8}) {
      ModifierChain chain = UniformChain(m, 2);
      for (double n : {double(m) + 0.5, 2.0 * m + 1.3, 3.0 * m}) {
        Diagnostics d;
        auto q = OptimizeUniform(*Fit(n, m).fit, chain, p, &d, 12);
        ASSERT_TRUE(q) << name << " " << n;
        EXPECT_LE(q->optimized.error, q->float_fit.error) << name << " n=" << n;
        EXPECT_GE(q->float_fit.error, 0.0);
      }
    }
  }
}

TEST(Quantize, PerPixelWorstCase_NeverWorse) {
  Diagnostics d;
  std::vector<double> ns;
  for (double n = 8; n <= 116; n += 12) ns.push_back(n);
  auto q = OptimizePerPixel(ns, UniformChain(8, 2), Named("nv2x"), &d, 8, 8);
  ASSERT_TRUE(q);
  EXPECT_LE(q->worst_best, q->worst_fit);
  ASSERT_EQ(q->entries.size(), ns.size());
  double worst = 0;
  for (const auto& e : q->entries) worst = std::max(worst, e.best_error);
  EXPECT_DOUBLE_EQ(worst, q->worst_best);
}

TEST(Quantize, RejectsNOutsideRange) {
  Diagnostics d;
  EXPECT_FALSE(OptimizePerPixel({120}, UniformChain(8, 2), Named("nv2x"), &d));
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d.back().code, "T021");
  d.clear();
  EXPECT_FALSE(OptimizeUniform(*Fit(200, 8).fit, UniformChain(8, 2), Named("nv2x"), &d));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].code, "T020");
}

}  // namespace
}  // namespace ps1x::power
