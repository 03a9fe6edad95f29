#include "power/chain_eval.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ps1x::power {
namespace {

const Profile& Nv2x() {
  return *FindBuiltinProfile("nv2x");
}

// Independent statement in counts (hand derivation): with D = 255 and 8-bit inputs equal to
// their counts, the per-pixel mad_x4_sat is z = 4 (c D - a (D - x)) / D counts, rounded to
// nearest with ties up, saturated to [0, D]; each mul_x4 is y' = 4 y^2 / D, rounded, clamped
// to [-256, 255].
long double RoundUp(long double v) {
  return std::floor(v + 0.5L);
}
int HandChain(int x, int a, int c) {
  const long double d = 255;
  long double z = RoundUp(4 * (c * d - a * (d - x)) / d);
  z = std::min(std::max(z, 0.0L), d);
  for (int i = 0; i < 3; ++i) z = std::min(RoundUp(4 * z * z / d), 255.0L);
  return static_cast<int>(z);
}

TEST(ChainEval, PerPixelMatchesHandDerivation_Nv2x) {
  const Profile& p = Nv2x();
  ModifierChain chain = UniformChain(8, 2);
  for (int c : {17, 19, 21, 255})
    for (int a = 0; a < 256; a += 3)
      for (int x = 0; x < 256; ++x)
        ASSERT_EQ(EvalPerPixelChain(TexelValue(x, p), TexelValue(a, p), c, chain, p),
                  HandChain(x, a, c))
            << "x=" << x << " a=" << a << " c=" << c;
}

TEST(ChainEval, WorkedExample_XOne) {
  // x = 1, c = 19/255: z = 76; 4*76^2/255 = 90.6 -> 91; 4*91^2/255 = 129.9 -> 130;
  // 4*130^2/255 = 265.1 -> clamped to 255 (nv2x range max 1).
  const Profile& p = Nv2x();
  EXPECT_EQ(EvalPerPixelChain(255, 200, 19, UniformChain(8, 2), p), 255);
  EXPECT_EQ(EvalPerPixelChain(255, 200, 19, UniformChain(4, 2), p), 130);
  EXPECT_EQ(EvalPerPixelChain(255, 200, 19, UniformChain(1, 2), p), 76);
}

TEST(ChainEval, UniformForm_EqualsPerPixelWhenBIsCMinusA) {
  // A' x + B' with B' = c - A' is the same exact mad numerator as c - A'(1 - x).
  const Profile& p = Nv2x();
  ModifierChain chain = UniformChain(8, 2);
  for (int a = 20; a < 256; a += 7)
    for (int x = 0; x < 256; x += 5)
      EXPECT_EQ(EvalUniformChain(x, a, 19 - a, chain, p), EvalPerPixelChain(x, a, 19, chain, p));
}

TEST(ChainEval, InputsFollowArithmeticContract) {
  const Profile& r200 = *FindBuiltinProfile("r200");
  // Round(k * 4096 / 255): k = 1 -> 16.06 -> 16; k = 128 -> 2056.03 -> 2056; k = 255 -> 4096.
  EXPECT_EQ(TexelValue(1, r200), 16);
  EXPECT_EQ(TexelValue(128, r200), 2056);
  EXPECT_EQ(TexelValue(255, r200), 4096);
  // Constants clamp to [-1, 1] first (docs/hardware.md 2.1): 0.074325 * 255 = 18.95 -> 19.
  EXPECT_EQ(ConstantValue(0.074325, Nv2x()), 19);
  EXPECT_EQ(ConstantValue(-3.0, Nv2x()), -255);
  const Profile& f = *FindBuiltinProfile("float");
  EXPECT_FLOAT_EQ(static_cast<float>(ConstantValue(2.0, f)), 1.0f);
}

TEST(ChainEval, FloatProfileIsPlainArithmetic) {
  const Profile& f = *FindBuiltinProfile("float");
  // x = 0.5, A' = 0.5, c = 0.25: z = sat(4 (0.25 - 0.25)) = 0 -> 0; x = 1: z = 1, y = 4, 64...
  EXPECT_FLOAT_EQ(static_cast<float>(EvalPerPixelChain(0.5, 0.5, 0.25, UniformChain(2, 2), f)), 0);
  EXPECT_FLOAT_EQ(static_cast<float>(EvalPerPixelChain(1.0, 0.5, 0.25, UniformChain(2, 2), f)),
                  4.0f);  // sat(4*0.25) = 1, then 4 * 1^2 = 4 (no range clamp under float)
}

}  // namespace
}  // namespace ps1x::power
