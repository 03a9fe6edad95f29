#include "power/chain.h"

#include <gtest/gtest.h>

#include <cmath>

#include "power/fit.h"

namespace ps1x::power {
namespace {

TEST(Chain, KForAllX4_IsFourToThe2mMinus1) {
  // docs/technique.md section 3: with _x4 everywhere K = 4^(2m-1).
  for (int m : {1, 2, 4, 8, 16, 32, 64}) {
    ModifierChain c = UniformChain(m, 2);
    EXPECT_EQ(c.m(), m);
    EXPECT_DOUBLE_EQ(static_cast<double>(Log2K(c)), 2.0 * (2 * m - 1));
  }
  // The article's constant: K^(-1/8) = 4^(-15/8) = 0.074325 for m = 8.
  EXPECT_NEAR(KInvRoot(UniformChain(8, 2)), 0.074325, 5e-7);
}

TEST(Chain, MixedShifts_FollowRecurrence) {
  // Hand derivation for x2,x4,x1: K0 = 2, K1 = 4 * 2^2 = 16, K2 = 1 * 16^2 = 256; m = 4.
  Diagnostics d;
  auto c = ParseChain("x2,x4,x1", 0, &d);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->m(), 4);
  EXPECT_DOUBLE_EQ(static_cast<double>(Log2K(*c)), 8.0);
  EXPECT_DOUBLE_EQ(KInvRoot(*c), std::pow(256.0, -0.25));
  EXPECT_EQ(ChainText(*c), "x2,x4,x1");
}

TEST(Chain, ParseRejectsBadText) {
  Diagnostics d;
  EXPECT_FALSE(ParseChain("x4,x3", 0, &d));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].code, "T010");
  d.clear();
  EXPECT_FALSE(ParseChain("x4,x4", 8, &d));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].code, "T011");
  d.clear();
  auto all = ParseChain("_x8", 4, &d);
  ASSERT_TRUE(all);
  EXPECT_EQ(ChainText(*all), "x8,x8,x8");
}

TEST(Chain, MaxN_MatchesSeedTable) {
  // docs/technique.md section 3 table (seed: 116.34 for m = 8 all _x4).
  struct Row {
    int m;
    double k_inv_root;
    double max_n;
  };
  for (Row r : {Row{1, 0.25, 7.12}, Row{2, 0.125, 21.81}, Row{4, 0.08839, 52.87},
                Row{8, 0.074325, 116.34}, Row{16, 0.06816, 244.05}}) {
    Diagnostics d;
    auto res = MaxN(UniformChain(r.m, 2), &d);
    ASSERT_TRUE(res) << r.m;
    EXPECT_NEAR(res->k_inv_root, r.k_inv_root, 5e-6) << r.m;
    EXPECT_NEAR(res->max_n, r.max_n, 0.005 + 0.0001 * r.max_n) << r.m;
    EXPECT_FALSE(res->capped);
    // At max n the scaled slope is exactly 1: A' = A K^(-1/m).
    EXPECT_NEAR(res->a_at_max * res->k_inv_root, 1.0, 1e-8) << r.m;
    // Just above it, A' > 1.
    auto above = Fit(res->max_n * (1 + 1e-6), r.m);
    ASSERT_TRUE(above.fit);
    EXPECT_GT(above.fit->a * res->k_inv_root, 1.0);
  }
}

TEST(Chain, MaxN_AllX1_IsM) {
  // K = 1: only A = 1 fits, i.e. n = m.
  Diagnostics d;
  auto res = MaxN(UniformChain(4, 0), &d);
  ASSERT_TRUE(res);
  EXPECT_NEAR(res->max_n, 4.0, 1e-6);
}

}  // namespace
}  // namespace ps1x::power
