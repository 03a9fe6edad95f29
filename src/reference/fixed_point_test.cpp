// The arithmetic core against hand derivations (docs/arithmetic.md). Every expected integer is
// derived in the row's comment from the rule, never printed by the code.
#include "reference/fixed_point.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "reference/test_programs.h"

namespace ps1x::ref {
namespace {

using ps1x::testing::Prof;

struct RoundRow {
  int64_t n, q;
  Rounding rounding;
  int64_t expected;
  const char* why;
};

TEST(Round, TiesAndNegativesOnBothRules) {
  const RoundRow rows[] = {
      {1, 2, Rounding::kNearest, 1, "0.5: nearest ties up -> 1"},
      {-1, 2, Rounding::kNearest, 0, "-0.5: ties toward +inf -> 0"},
      {3, 2, Rounding::kNearest, 2, "1.5 -> 2"},
      {-3, 2, Rounding::kNearest, -1, "-1.5 -> -1"},
      {5, 4, Rounding::kNearest, 1, "1.25 -> 1"},
      {-5, 4, Rounding::kNearest, -1, "-1.25 -> -1"},
      {1, 2, Rounding::kTruncate, 0, "0.5: floor -> 0"},
      {-1, 2, Rounding::kTruncate, -1, "-0.5: floor -> -1 (truncate floors negatives)"},
      {-3, 2, Rounding::kTruncate, -2, "-1.5: floor -> -2"},
      {7, 7, Rounding::kTruncate, 1, "exact 1"},
      {-7, 7, Rounding::kTruncate, -1, "exact -1"},
  };
  for (const auto& r : rows) EXPECT_EQ(Round(r.n, r.q, r.rounding), r.expected) << r.why;
}

TEST(FloorDiv, ExactForNegatives) {
  EXPECT_EQ(FloorDiv(-7, 2), -4);  // -3.5 -> -4
  EXPECT_EQ(FloorDiv(7, 2), 3);
  EXPECT_EQ(FloorDiv(-8, 2), -4);
}

struct InputRow {
  const char* profile;
  int k;
  bool is_signed;
  double expected;
  const char* why;
};

TEST(TexelValue, EightBitToGrid) {
  const InputRow rows[] = {
      {"nv2x", 0x80, false, 128, "D = 255: Round(128 * 255 / 255) = 128"},
      {"nv2x", 255, false, 255, "1.0 = 255"},
      {"d3d8-min", 0x80, false, 129, "D = 256: 128 * 256 / 255 = 128.502 -> 129"},
      {"d3d8-min", 255, false, 256, "255 * 256 / 255 = 256"},
      {"d3d8-min", 1, false, 1, "256 / 255 = 1.004 -> 1"},
      {"r200", 0x80, false, 2056, "128 * 4096 / 255 = 2056.03 -> 2056"},
      {"nv2x", -128, true, -255, "signed: -128 * 255 / 128 = -255"},
      {"nv2x", 64, true, 128, "64 * 255 / 128 = 127.5 -> tie up -> 128"},
      {"nv2x", -64, true, -127, "-127.5 -> tie up -> -127"},
      {"d3d8-min", 127, true, 254, "127 * 256 / 128 = 254"},
  };
  for (const auto& r : rows)
    EXPECT_EQ(TexelValue(r.k, r.is_signed, Prof(r.profile)), r.expected) << r.why;
  // float: k / 255 in float
  EXPECT_FLOAT_EQ(static_cast<float>(TexelValue(0x80, false, Prof("float"))), 128.0f / 255.0f);
}

struct ConstRow {
  const char* profile;
  float c;
  double expected;
  const char* why;
};

TEST(ConstantValue, ClampedThenRounded) {
  const ConstRow rows[] = {
      {"nv2x", 1.5f, 255, "def 1.5 -> clamp 1.0 (2.1) -> 255"},
      {"nv2x", -1.5f, -255, "-1.5 -> -1.0 -> -255 (not -256: clamp is to [-1,1])"},
      {"nv2x", 0.5f, 128, "0.5 * 255 = 127.5 -> tie up -> 128"},
      {"nv2x", -0.25f, -64, "-63.75 -> floor(-63.25) = -64"},
      {"d3d8-min", 0.5f, 128, "0.5 * 256 = 128 exactly"},
      {"d3d8-min", 1.5f, 256, "-> 1.0 -> 256"},
      {"r200", 2.0f, 4096, "constants clamp to 1 even where the range is [-8,8]"},
  };
  for (const auto& r : rows) EXPECT_EQ(ConstantValue(r.c, Prof(r.profile)), r.expected) << r.why;
  EXPECT_EQ(ConstantValue(1.5f, Prof("float")), 1.0) << "float still clamps constants";

  Profile trunc = Prof("nv2x");
  trunc.rounding = Rounding::kTruncate;
  EXPECT_EQ(ConstantValue(0.5f, trunc), 127) << "floor(127.5)";
  EXPECT_EQ(ConstantValue(-0.25f, trunc), -64) << "floor(-63.75)";
}

TEST(ColorValue, SaturatedAndEightBit) {
  // q = floor(0.5 * 255 + 0.5) = 128; nv2x: 128; d3d8-min: Round(128 * 256 / 255) = 128.502 -> 129
  EXPECT_EQ(ColorValue(0.5f, Prof("nv2x")), 128);
  EXPECT_EQ(ColorValue(0.5f, Prof("d3d8-min")), 129);
  EXPECT_EQ(ColorValue(-0.3f, Prof("nv2x")), 0) << "saturated to 0";
  EXPECT_EQ(ColorValue(1.7f, Prof("nv2x")), 255) << "saturated to 1";
}

TEST(ColorTable, ConvertMatchesColorValueAtEveryLevelEdge) {
  // The frame-wide conversion against the one-value rule, at each level's rounding edges
  // (k + 0.5) / 255 and one float step either side, and at the values saturation and NaN reach.
  std::vector<float> in = {std::nanf(""),
                           -0.0f,
                           -1e-30f,
                           -2.0f,
                           1.0f,
                           1.0f + 1e-6f,
                           1e30f,
                           std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity()};
  for (int k = 0; k < 255; ++k) {
    const float edge = (static_cast<float>(k) + 0.5f) / 255.0f;
    in.push_back(edge);
    in.push_back(std::nextafter(edge, 0.0f));
    in.push_back(std::nextafter(edge, 1.0f));
  }
  for (const char* name : {"nv2x", "r200", "d3d8-min", "float"}) {
    const Profile& p = Prof(name);
    const ColorTable table(p);
    std::vector<float> out(in.size());
    table.Convert(in.data(), in.size(), out.data());
    for (size_t i = 0; i < in.size(); ++i)
      EXPECT_EQ(out[i], static_cast<float>(ColorValue(in[i], p))) << name << " v=" << in[i];
  }
  EXPECT_EQ(ColorValue(std::nanf(""), Prof("nv2x")), 0) << "NaN reads as 0";
}

struct ModRow {
  const char* profile;
  int64_t count;  // register count read
  uint8_t mods;
  int64_t expected_h;  // half-steps
  const char* why;
};

TEST(ApplySourceModifiers, SpecOrderInHalfSteps) {
  const ModRow rows[] = {
      // 0x80 on 1/255: h = 256; bx2: 2 * (256 - 255) = 2 half-steps (1 count)
      {"nv2x", 128, kModBx2, 2, "bx2 of 0x80 on 1/255"},
      // 0x80 on 1/256 is 129 counts: h = 258; bx2: 2 * (258 - 256) = 4 half-steps (2 counts)
      {"d3d8-min", 129, kModBx2, 4, "bx2 of 0x80 on 1/256"},
      {"nv2x", 128, kModBias, 1, "bias: 256 - 255"},
      {"nv2x", 64, kModInvert, 382, "1-x: 510 - 128"},
      {"nv2x", 64, kModNegate | kModBx2, 254, "-(2 (128 - 255)) = 254"},
      // NV clamps (NVRC Table 4): negative inputs floor at 0 first
      {"nv2x", -128, kModBx2, -510, "2 (max(-256,0) - 255) = -510 (-1.0)"},
      {"nv2x", -128, kModBias, -255, "max(-256,0) - 255 = -255 (-0.5)"},
      {"nv2x", -128, kModInvert, 510, "510 - clamp(-256, 0, 510) = 510 (1.0)"},
      {"nv2x", -128, kModNegate | kModBx2, 510, "-(2 (0 - 255)) = 510"},
      {"nv2x", -128, kModNegate, 256, "plain negate has no clamp"},
      // r200 has no clamps: -0.5 = -2048 counts, h = -4096, D = 4096
      {"r200", -2048, kModBx2, -16384, "2 (-4096 - 4096) = -16384 (-2.0)"},
      {"r200", -2048, kModBias, -8192, "-4096 - 4096 (-1.0)"},
      {"r200", -2048, kModInvert, 12288, "8192 + 4096 (1.5)"},
      {"r200", 2048, kModX2, 8192, "_x2 (1.4): 2 * 4096"},
      {"r200", 2048, kModNegate | kModX2, -8192, "negate last"},
  };
  for (const auto& r : rows)
    EXPECT_EQ(ApplySourceModifiers(2 * r.count, r.mods, Prof(r.profile)), r.expected_h) << r.why;
}

TEST(ApplySourceModifiersFloat, AsWritten) {
  EXPECT_FLOAT_EQ(ApplySourceModifiersFloat(-0.5f, kModBx2), -2.0f) << "no NV clamp under float";
  EXPECT_FLOAT_EQ(ApplySourceModifiersFloat(0.25f, kModInvert), 0.75f);
  EXPECT_FLOAT_EQ(ApplySourceModifiersFloat(0.25f, kModBias | kModNegate), 0.25f);
}

TEST(FinishExact, ShiftRoundSatClampOrder) {
  const Profile& nv = Prof("nv2x");
  // mul of 0.75 * 0.75 on nv2x: 0.75 -> 191 counts (191.25), h = 382, n = 382^2 = 145924,
  // q = 4 * 255^2 = 260100; _x4: n = 583696 -> count = 583696 * 255 / 260100 = 583696 / 1020 =
  // 572.25098 -> 572.
  Exact v{145924, 260100};
  Finished plain = FinishExact(v, 2, false, nv);
  EXPECT_EQ(plain.value, 255) << "572 clips at 255";
  EXPECT_TRUE(plain.clipped);
  EXPECT_FALSE(plain.saturated);
  EXPECT_NEAR(plain.exact, 583696.0 / 1020.0, 1e-9);
  Finished sat = FinishExact(v, 2, true, nv);
  EXPECT_EQ(sat.value, 255) << "_sat takes it to 255 first, so the range clamp has nothing to do";
  EXPECT_TRUE(sat.saturated);
  EXPECT_FALSE(sat.clipped);
  // Shift before sat (6.2): 0.25 real with _x4 = 1.0 exactly, not saturated; without the shift
  // first it would read 0.25. n/q = 1/4 -> * 4 -> 255.
  Finished order = FinishExact({1, 4}, 2, true, nv);
  EXPECT_EQ(order.value, 255);
  EXPECT_FALSE(order.saturated);
  // _d2 of -1/255 on nv2x: -0.5 count -> tie up -> 0
  EXPECT_EQ(FinishExact({-1, 255}, -1, false, nv).value, 0);
}

TEST(FinishExact, LargestR200ProductNeedsInt64) {
  const Profile& r = Prof("r200");
  // 8.0 = 32768 counts, h = 65536; 8 * 8: n = 2^32 (overflows int32), q = 4 * 4096^2 = 2^26;
  // _x8: 2^35. count = 2^35 * 4096 / 2^26 = 2^21 -> clipped at 32768.
  Exact v = Exact{65536, 8192} * Exact{65536, 8192};
  EXPECT_EQ(v.n, int64_t{1} << 32);
  Finished f = FinishExact(v, 3, false, r);
  EXPECT_EQ(f.value, 32768);
  EXPECT_TRUE(f.clipped);
  EXPECT_EQ(f.exact, 2097152.0);
  Finished neg = FinishExact(Exact{-65536, 8192} * Exact{65536, 8192}, 0, false, r);
  EXPECT_EQ(neg.value, -32768) << "-64 clips at -8";
}

TEST(RegisterToUnorm8, ExactOnTheGrid) {
  EXPECT_EQ(RegisterToUnorm8(128, Prof("nv2x")), 128);
  EXPECT_EQ(RegisterToUnorm8(-3, Prof("nv2x")), 0);
  // d3d8-min: 129 * 255 / 256 = 128.496 -> 128; 128 * 255 / 256 = 127.5 -> tie up -> 128
  EXPECT_EQ(RegisterToUnorm8(129, Prof("d3d8-min")), 128);
  EXPECT_EQ(RegisterToUnorm8(128, Prof("d3d8-min")), 128);
  EXPECT_EQ(RegisterToUnorm8(40000, Prof("r200")), 255);
  EXPECT_EQ(RegisterToUnorm8(0.5, Prof("float")), 128);  // 127.5 + 0.5
}

}  // namespace
}  // namespace ps1x::ref
