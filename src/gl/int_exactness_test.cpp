// glsl/int.glsl assumes two's-complement 32-bit ints (GLSL 1.20 promises 16 bits). This test
// proves it on the running stack: products, sums and quotients past 2^24, where an int held in
// a float would round, computed in GLSL and in int64 here.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "gl/gl_test_util.h"
#include "profile/profile.h"

namespace ps1x::gl {
namespace {

using testing::GlHarness;

struct IntCase {
  int32_t a, b, c, d;
};

// One pass of `program` over a w x h texture `ps_in`; its output read back (empty on failure).
std::vector<glm::vec4> RunProbe(GlHarness* h, const GlProgram* program, int w, int hgt,
                                const std::vector<glm::vec4>& in) {
  auto input = h->Texture(w, hgt, in);
  auto out = h->Texture(w, hgt);
  Pass pass;
  pass.program = program;
  pass.inputs = {{"ps_in", input.get()}};
  pass.outputs = {out.get()};
  std::string why;
  if (!h->runner->Run(pass, &why)) {
    ADD_FAILURE() << why;
    return {};
  }
  return out->Read();
}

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
  const GlProgram* program =
      h.Program(FragmentPrelude(*FindBuiltinProfile("r200")), "test_int.frag");
  ASSERT_NE(program, nullptr);
  const auto got = RunProbe(&h, program, w, hgt, in);
  ASSERT_EQ(got.size(), cases.size());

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

// glsl/int.glsl ps_floor_div(ivec4, int): floor(n / d) by a reciprocal multiply and one integer
// correction, claimed exact for d > 0, |n / d| < 2^20 and |n| + 2d < 2^31. Adversarial cases at
// that contract's edges - exact multiples, one below and one above them (where a float estimate
// lands on the wrong side), negative n, the largest quotients - for the grids' divisors, each
// passed at run time (a uniform-like texel) and as a constant (folded reciprocal), against an
// int64 floor division written here.
constexpr int kConstDivisors[] = {1, 2, 3, 7, 255, 256, 510, 1020, 2040, 4080, 8160, 16320, 65536};

std::string FloorDivProbe() {
  std::string s =
      "uniform sampler2D ps_in;\n"
      "void main() {\n"
      "  ivec4 v = ps_fetch_counts(ps_in);\n"
      "  ivec4 n = ivec4(v.x * 4096 + v.y);\n"
      "  ivec4 q_run = ps_floor_div(n, v.z);\n"
      "  ivec4 q_const = ivec4(0);\n";
  for (size_t i = 0; i < std::size(kConstDivisors); ++i)
    s += "  if (v.w == " + std::to_string(i) + ") q_const = ps_floor_div(n, " +
         std::to_string(kConstDivisors[i]) + ");\n";
  s += "  ivec4 a = ps_floor_div_exact(q_run, 4096);\n"
       "  ivec4 b = ps_floor_div_exact(q_const, 4096);\n"
       "  gl_FragData[0] = vec4(float(a.x), float(q_run.x - 4096 * a.x), float(b.x),\n"
       "                        float(q_const.x - 4096 * b.x));\n"
       "}\n";
  return s;
}

int64_t FloorDiv64(int64_t n, int64_t d) {
  int64_t q = n / d;
  if (n % d != 0 && (n < 0) != (d < 0)) --q;
  return q;
}

TEST(IntExactness, FloorDivByReciprocal_ExactAtMultiplesAndNeighbours_UpToQuotient2To20) {
  GlHarness h;
  ASSERT_NE(h.context, nullptr) << h.reason;
  struct DivCase {
    int64_t n;
    int divisor_index;
  };
  std::vector<DivCase> cases;
  std::mt19937 rng(1320);
  const int64_t qmax = (int64_t{1} << 20) - 1;
  for (int di = 0; di < static_cast<int>(std::size(kConstDivisors)); ++di) {
    const int64_t d = kConstDivisors[di];
    std::uniform_int_distribution<int64_t> any_q(-qmax, qmax);
    std::vector<int64_t> qs = {0, 1, -1, 2, -2, qmax, -qmax, qmax - 1, -qmax + 1, 4095, -4097};
    for (int r = 0; r < 80; ++r) qs.push_back(any_q(rng));
    for (int64_t q : qs)
      for (int64_t off : {int64_t{0}, int64_t{1}, int64_t{-1}, d - 1, d / 2}) {
        const int64_t n = q * d + off;
        if (std::llabs(n) >= qmax * d || std::llabs(n) + 2 * d >= (int64_t{1} << 31)) continue;
        cases.push_back({n, di});
      }
  }
  const int w = 64;
  while (cases.size() % w != 0) cases.push_back({0, 0});
  const int hgt = static_cast<int>(cases.size()) / w;
  std::vector<glm::vec4> in;
  for (const DivCase& c : cases) {
    const int64_t hi = FloorDiv64(c.n, 4096);
    in.push_back({static_cast<float>(hi), static_cast<float>(c.n - 4096 * hi),
                  static_cast<float>(kConstDivisors[c.divisor_index]),
                  static_cast<float>(c.divisor_index)});
  }
  std::string log;
  const GlProgram* program =
      h.cache->Get(FullScreenVertexShader(),
                   FragmentPrelude(*FindBuiltinProfile("nv2x")) + FloorDivProbe(), &log);
  ASSERT_NE(program, nullptr) << log;
  const auto got = RunProbe(&h, program, w, hgt, in);
  ASSERT_EQ(got.size(), cases.size());
  int past_float = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    const int64_t d = kConstDivisors[cases[i].divisor_index];
    const int64_t q = FloorDiv64(cases[i].n, d);
    const int64_t run = int64_t{static_cast<int64_t>(got[i][0])} * 4096 + int64_t(got[i][1]);
    const int64_t folded = int64_t{static_cast<int64_t>(got[i][2])} * 4096 + int64_t(got[i][3]);
    ASSERT_EQ(run, q) << "n=" << cases[i].n << " d=" << d << " (divisor at run time)";
    ASSERT_EQ(folded, q) << "n=" << cases[i].n << " d=" << d << " (constant divisor)";
    past_float += std::llabs(cases[i].n) > (int64_t{1} << 24);
  }
  EXPECT_GT(cases.size(), 3000u);
  EXPECT_GT(past_float, 500);  // numerators a float cannot hold exactly
}

}  // namespace
}  // namespace ps1x::gl
