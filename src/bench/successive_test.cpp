#include "bench/successive.h"

#include <gtest/gtest.h>

#include <cmath>

#include "asm/parser.h"
#include "bench/methods.h"
#include "reference/interpreter.h"
#include "validate/validate.h"

namespace ps1x::bench {
namespace {

TEST(Successive, Decompose_Thirteen_IsEightFourOne) {
  // 13 = 0b1101 = 8 + 4 + 1.
  EXPECT_EQ(DecomposeExponent(13), (std::vector<int>{1, 4, 8}));
  EXPECT_EQ(DecomposeExponent(20), (std::vector<int>{4, 16}));  // 0b10100
  EXPECT_EQ(DecomposeExponent(16), (std::vector<int>{16}));
  EXPECT_EQ(DecomposeExponent(1), (std::vector<int>{1}));
  EXPECT_TRUE(DecomposeExponent(0).empty());
}

TEST(Successive, Count_ThirteenAndTwenty_ByHand) {
  // x^13: x^2, x^4, x^8 (3 squarings), x^1 x^4 then x^5 x^8 (2 products).
  EXPECT_EQ(CountSuccessive(13).squarings, 3);
  EXPECT_EQ(CountSuccessive(13).products, 2);
  // x^20: four squarings to x^16, one product x^4 x^16.
  EXPECT_EQ(CountSuccessive(20).slots(), 5);
  // x^255 = 7 squarings + 7 products: 14 > 8 slots.
  EXPECT_EQ(CountSuccessive(255).slots(), 14);
}

TEST(Successive, Generate_Thirteen_StepsAreTheHandDerivation) {
  auto s = GenerateSuccessive(13, 11);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->steps, (std::vector<std::string>{"x^2 = x^1 x^1", "x^4 = x^2 x^2", "x^5 = x^1 x^4",
                                                "x^8 = x^4 x^4", "x^13 = x^5 x^8"}));
  EXPECT_EQ(s->arithmetic_slots, 5);
  EXPECT_TRUE(s->fits);
}

TEST(Successive, Generate_TooManyBits_DoesNotFit) {
  auto s = GenerateSuccessive(255, 14);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->arithmetic_slots, 14);
  EXPECT_FALSE(s->fits);
}

// Runs the generated shader on the float profile: the products are then plain float products,
// so r0 must be x^n to float precision, against std::pow in double.
void ExpectComputesPower(int n, int version) {
  auto s = GenerateSuccessive(n, version);
  ASSERT_TRUE(s);
  ParseResult parsed = Parse(s->text, "succ.psh");
  ASSERT_TRUE(parsed.program) << s->text;
  const Profile& p = *FindBuiltinProfile("float");
  ValidationResult v = Validate(*parsed.program, &p);
  ASSERT_TRUE(v.valid()) << s->text << FormatDiagnostic(v.diagnostics.front());
  Method m;
  m.ns = {static_cast<double>(n)};
  ShaderInputs in = MakeInputs(m, kSweepLevels, 1);
  ReferenceOutput out = RunReference(*parsed.program, *v.report.plan, p, in);
  ASSERT_EQ(out.result.r0.values.size(), 256u);
  for (int k = 0; k < 256; ++k) {
    double want = std::pow(k / 255.0, n);
    EXPECT_NEAR(out.result.r0.values[static_cast<size_t>(k)].r, want, 1e-6 * (1 + n))
        << "n=" << n << " k=" << k << "\n"
        << s->text;
  }
}

TEST(Successive, Generated_EveryExponentToThirtyOne_ComputesPower_ps11) {
  for (int n = 1; n <= 31; ++n) ExpectComputesPower(n, 11);
}

TEST(Successive, Generated_SomeExponents_ComputesPower_ps14) {
  for (int n : {1, 2, 3, 13, 20, 64, 100}) ExpectComputesPower(n, 14);
}

}  // namespace
}  // namespace ps1x::bench
