#include "power/translate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "power/fit.h"

namespace ps1x::power {
namespace {

TEST(Translate, SeedEndpoints) {
  // n = m gives A = 1, A' = K^(-1/m) = 0.074325 -> round(18.95) = 19; n = MaxN gives A' = 1.
  ModifierChain chain = UniformChain(8, 2);
  auto maxn = MaxN(chain, nullptr);
  ASSERT_TRUE(maxn);
  EXPECT_EQ(EncodeExponent(8, chain, maxn->max_n), 19);
  EXPECT_EQ(EncodeExponent(maxn->max_n, chain, maxn->max_n), 255);
  // n = 100: A = 11.576 (docs/technique.md 2) -> A' = 0.8604 -> 219.4 -> 219.
  EXPECT_EQ(EncodeExponent(100, chain, maxn->max_n), 219);
  EXPECT_FALSE(EncodeExponent(7.9, chain, maxn->max_n));
  EXPECT_FALSE(EncodeExponent(117, chain, maxn->max_n));
  EXPECT_FALSE(EncodeExponent(NAN, chain, maxn->max_n));
}

TEST(Translate, RoundTrip_EncodeDecodeEncode) {
  ModifierChain chain = UniformChain(8, 2);
  auto maxn = MaxN(chain, nullptr);
  ASSERT_TRUE(maxn);
  for (double n : {8.5, 20.0, 47.25, 100.0, 116.0}) {
    auto code = EncodeExponent(n, chain, maxn->max_n);
    ASSERT_TRUE(code) << n;
    auto back = DecodeTexel(*code, chain, maxn->max_n);
    ASSERT_TRUE(back) << n;
    // The decoded n has A' = code/255 exactly (up to the bisection), within half a code of n's.
    double a_back = Fit(*back, 8).fit->a * maxn->k_inv_root;
    EXPECT_NEAR(a_back * 255.0, *code, 1e-6) << n;
    double a_n = Fit(n, 8).fit->a * maxn->k_inv_root;
    EXPECT_LE(std::fabs(a_back - a_n), 0.5 / 255 + 1e-12) << n;
    EXPECT_EQ(EncodeExponent(*back, chain, maxn->max_n), code) << n;
  }
}

TEST(Translate, MapReportsOutOfRangeTexels_NotClamped) {
  ModifierChain chain = UniformChain(4, 2);  // MaxN ~ 52.87
  ExponentMap map;
  map.width = 3;
  map.height = 2;
  map.n = {4, 30, 60, 30, NAN, 2};
  Diagnostics d;
  auto r = TranslateTexture(map, chain, &d);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->out_of_range, 3);
  ASSERT_EQ(r->first_out_of_range.size(), 3u);
  EXPECT_EQ(r->first_out_of_range[0], std::make_pair(2, 0));
  EXPECT_EQ(r->first_out_of_range[1], std::make_pair(1, 1));
  EXPECT_EQ(r->first_out_of_range[2], std::make_pair(2, 1));
  EXPECT_EQ(r->distinct_n, 4);  // 4, 30, 60, 2 (NaN is never fitted)
  EXPECT_EQ(r->alpha[0], EncodeExponent(4, chain, r->max_n));
  EXPECT_EQ(r->alpha[1], r->alpha[3]);
  EXPECT_NEAR(r->c, 0.0883883, 1e-6);
}

TEST(Translate, RejectsInconsistentMap) {
  ExponentMap map;
  map.width = 2;
  map.height = 2;
  map.n = {8, 9};
  Diagnostics d;
  EXPECT_FALSE(TranslateTexture(map, UniformChain(8, 2), &d));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].code, "T030");
}

}  // namespace
}  // namespace ps1x::power
