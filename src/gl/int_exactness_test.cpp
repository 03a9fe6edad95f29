// glsl/int.glsl assumes two's-complement 32-bit ints (GLSL 1.20 promises 16 bits). This test
// proves it on the running stack: products, sums and quotients past 2^24, where an int held in
// a float would round, computed in GLSL and in int64 here.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "gl/gl_test_util.h"
#include "profile/profile.h"

namespace ps1x::gl {
namespace {

using testing::GlHarness;

struct IntCase {
  int32_t a, b, c, d;
};

TEST(IntExactness, Glsl120Int_Is32BitExact_PastFloatPrecision) {
  GlHarness h;
  ASSERT_NE(h.context, nullptr) << h.reason;
  std::vector<IntCase> cases = {
      {46340, 46340, 0, 1},        // 2147395600: just below 2^31
      {16777215, 127, 127, 3},     // 2^31 - 2 (odd neighbours of float-representable values)
      {8191, 8191, 1, 8192},       // r200 r*r products (< W^2)
      {4097, 4097, 0, 4096},       // 2^24 + 2^13 + 1: not a float
      {-16777215, 128, -1, 7},     // most negative region, truncating division
      {-46340, 46340, -7, -13},    // negative divisor
      {16777213, 1, 0, 16777213},  // quotient exactly 1
      {12345, 54321, 999, 1000003},
  };
  std::mt19937 rng(20240601);
  std::uniform_int_distribution<int32_t> factor(-(1 << 15), 1 << 15), add(-(1 << 23), 1 << 23),
      div(1, 1 << 14);
  while (cases.size() < 4096)
    cases.push_back({factor(rng), factor(rng), add(rng), cases.size() % 2 ? div(rng) : -div(rng)});

  const int w = 64, hgt = static_cast<int>(cases.size()) / w;
  std::vector<glm::vec4> in;
  for (const IntCase& ic : cases)
    in.push_back({static_cast<float>(ic.a), static_cast<float>(ic.b), static_cast<float>(ic.c),
                  static_cast<float>(ic.d)});
  auto input = h.Texture(w, hgt, in);
  auto out = h.Texture(w, hgt);
  const GlProgram* program =
      h.Program(FragmentPrelude(*FindBuiltinProfile("r200")), "test_int.frag");
  ASSERT_NE(program, nullptr);
  Pass pass;
  pass.program = program;
  pass.inputs = {{"ps_in", input.get()}};
  pass.outputs = {out.get()};
  std::string why;
  ASSERT_TRUE(h.runner->Run(pass, &why)) << why;
  const auto got = out->Read();

  int past_float = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    const IntCase& ic = cases[i];
    const int64_t p = int64_t{ic.a} * ic.b + ic.c;
    ASSERT_LT(p, int64_t{1} << 31);
    ASSERT_GE(p, -(int64_t{1} << 31));
    const int64_t q = p / ic.d;  // C++ truncates toward zero, as GLSL 1.30+ and Mesa do
    const int64_t expect[4] = {p / 65536, p % 65536, q / 65536, q % 65536};
    for (int c = 0; c < 4; ++c)
      ASSERT_EQ(static_cast<int64_t>(got[i][c]), expect[c])
          << "case " << i << ": a=" << ic.a << " b=" << ic.b << " c=" << ic.c << " d=" << ic.d
          << " component " << c;
    if (p > (int64_t{1} << 24) || p < -(int64_t{1} << 24)) ++past_float;
  }
  // The random cases must really reach beyond float's exact integers.
  EXPECT_GT(past_float, 1000);
}

}  // namespace
}  // namespace ps1x::gl
