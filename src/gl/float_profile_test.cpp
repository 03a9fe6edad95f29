// The `float` profile's helpers (glsl/float.glsl) against the same order of float operations in
// C++ (docs/arithmetic.md "Float profile": left to right, no fused multiply-add), bit for bit.
// Includes cases where a fused multiply-add or a reordered sum would give another float.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>

#include "gl/gl_test_util.h"
#include "profile/profile.h"

namespace ps1x::gl {
namespace {

using testing::GlHarness;
using V = std::array<float, 4>;

enum Op { kMov, kAdd, kSub, kMul, kMad, kLrp, kDp3, kDp4, kCnd, kCmp, kBem, kOpCount };
enum : int { kInvert = 1, kBias = 2, kBx2 = 4, kX2 = 8, kNegate = 16, kModCount = 32 };

struct Case {
  Op op = kMov;
  std::array<int, 3> mods{};
  int shift = 0;
  bool sat = false;
  std::array<V, 3> s{};
};

// docs/arithmetic.md "Float profile": a denormal result becomes a zero of its sign (the D3D10+
// rule; llvmpipe runs with FTZ/DAZ).
float Flush(float x) {
  return std::fabs(x) < std::ldexp(1.0f, -126) ? (std::signbit(x) ? -0.0f : 0.0f) : x;
}

float Modify(float x, int bits) {
  if (bits & kInvert) x = 1.0f - x;
  if (bits & kBias) x = x - 0.5f;
  if (bits & kBx2) x = 2.0f * (x - 0.5f);
  if (bits & kX2) x = 2.0f * x;
  if (bits & kNegate) x = -x;
  return x;
}

// docs/hardware.md 4, evaluated as written; returns the value after shift and _sat.
V Evaluate(const Case& c, V* saturated) {
  std::array<V, 3> s{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) s[i][j] = Modify(c.s[i][j], c.mods[i]);
  const V& m = c.s[2];
  V d{};
  for (int j = 0; j < 4; ++j) {
    const float a = s[0][j], b = s[1][j], e = s[2][j];
    // Each product and sum is one rounded float operation, flushed.
    auto mul = [](float x, float y) { return Flush(x * y); };
    auto add = [](float x, float y) { return Flush(x + y); };
    auto dot = [&](int n) {
      float sum = mul(s[0][0], s[1][0]);
      for (int k = 1; k < n; ++k) sum = add(sum, mul(s[0][k], s[1][k]));
      return sum;
    };
    switch (c.op) {
      case kMov: d[j] = a; break;
      case kAdd: d[j] = add(a, b); break;
      case kSub: d[j] = Flush(a - b); break;
      case kMul: d[j] = mul(a, b); break;
      case kMad: d[j] = add(mul(a, b), e); break;
      case kLrp: d[j] = add(mul(a, b), mul(Flush(1.0f - a), e)); break;
      case kDp3: d[j] = dot(3); break;
      case kDp4: d[j] = dot(4); break;
      case kCnd: d[j] = a > 0.5f ? b : e; break;
      case kCmp: d[j] = a >= 0.0f ? b : e; break;
      case kBem:
        d[j] = j == 0   ? add(add(s[0][0], mul(m[0], s[1][0])), mul(m[2], s[1][1]))
               : j == 1 ? add(add(s[0][1], mul(m[1], s[1][0])), mul(m[3], s[1][1]))
                        : s[0][j];
        break;
      case kOpCount: break;
    }
    const int shift = c.shift <= 3 ? c.shift : 3 - c.shift;  // d2..d8 as -1..-3
    float v = Flush(std::ldexp(d[j], shift));
    (*saturated)[j] = 0;
    if (c.sat) {
      // As src/reference/fixed_point.cpp FinishFloat: std::clamp keeps -0.0 (fmax would not).
      const float clamped = std::clamp(v, 0.0f, 1.0f);
      (*saturated)[j] = clamped != v ? 1.0f : 0.0f;
      v = clamped;
    }
    d[j] = v;
  }
  return d;
}

bool SameBits(float a, float b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(FloatProfile, Helpers_MatchLeftToRightFloat_NoFusedMultiplyAdd) {
  GlHarness h;
  ASSERT_NE(h.context, nullptr) << h.reason;
  std::vector<Case> cases;
  // a * b is inexact here (1 + 2^-11 + 2^-24 rounds to 1 + 2^-11); a fused a * b - 1 keeps
  // the 2^-24.
  const float a = 1.0f + std::ldexp(1.0f, -12);
  ASSERT_NE(std::fma(a, a, -1.0f), a * a - 1.0f) << "the case must tell fused from unfused";
  for (Op op : {kMad, kLrp, kDp3, kDp4, kBem}) {
    Case c;
    c.op = op;
    c.s = {V{a, a, a, a}, V{a, a, a, a}, V{-1.0f, -1.0f, -1.0f, -1.0f}};
    if (op == kLrp) c.s[2] = V{0.0f, 0.0f, 0.0f, 0.0f};
    cases.push_back(c);
  }
  // Underflow: products below 2^-126 are flushed to a zero of their sign, also inside mad and
  // dp3 (1.5 2^-126 + 2^-128 would be 1.75 2^-126 with gradual underflow), and d8 of 2^-126.
  const float t = std::ldexp(1.0f, -64), tiny = std::ldexp(1.5f, -126);
  ASSERT_NE(t * t + tiny, tiny) << "the case must tell flushed from gradual underflow";
  for (Op op : {kMul, kMad, kDp3, kDp4, kLrp}) {
    Case c;
    c.op = op;
    c.s = {V{t, -t, t, tiny}, V{t, t, -t, 1.0f}, V{tiny, -tiny, 0.0f, tiny}};
    cases.push_back(c);
  }
  {
    Case c;
    c.op = kMul;
    c.shift = 6;  // _d8
    const float u = std::ldexp(1.0f, -63);
    c.s = {V{u, -u, u, 1.0f}, V{u, u, 1.0f, 1.0f}, V{}};
    cases.push_back(c);
  }
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> value(-2.0f, 2.0f);
  std::uniform_int_distribution<int> mod(0, kModCount - 1), shift(0, 6), coin(0, 1), eight(0, 255);
  for (int r = 0; r < 60000; ++r) {
    Case c;
    c.op = static_cast<Op>(r % kOpCount);
    c.mods = {mod(rng), mod(rng), mod(rng)};
    c.shift = shift(rng);
    c.sat = coin(rng) == 1;
    for (auto& s : c.s)
      for (float& x : s) x = r % 2 ? value(rng) : static_cast<float>(eight(rng)) / 255.0f;
    cases.push_back(c);
  }

  const int w = 509, rows = static_cast<int>((cases.size() + w - 1) / w);
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(rows);
  std::array<std::vector<glm::vec4>, 4> in;
  for (auto& v : in) v.assign(n, glm::vec4(0));
  for (size_t i = 0; i < cases.size(); ++i) {
    for (int s = 0; s < 3; ++s)
      for (int j = 0; j < 4; ++j) in[s][i][j] = cases[i].s[s][j];
    in[3][i] = glm::vec4(static_cast<float>(cases[i].mods[0]), static_cast<float>(cases[i].mods[1]),
                         static_cast<float>(cases[i].mods[2]),
                         static_cast<float>(cases[i].shift + 7 * cases[i].sat + 14 * cases[i].op));
  }
  std::array<std::unique_ptr<FloatTexture>, 4> inputs;
  for (int i = 0; i < 4; ++i) inputs[i] = h.Texture(w, rows, in[i]);
  auto value_out = h.Texture(w, rows), sat_out = h.Texture(w, rows);
  const GlProgram* program =
      h.Program(FragmentPrelude(*FindBuiltinProfile("float")), "test_float.frag");
  ASSERT_NE(program, nullptr);
  Pass pass;
  pass.program = program;
  pass.inputs = {{"ps_s0", inputs[0].get()},
                 {"ps_s1", inputs[1].get()},
                 {"ps_s2", inputs[2].get()},
                 {"ps_ctl", inputs[3].get()}};
  pass.outputs = {value_out.get(), sat_out.get()};
  std::string why;
  ASSERT_TRUE(h.runner->Run(pass, &why)) << why;
  const auto got = value_out->Read(), got_sat = sat_out->Read();
  int failures = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    V sat{};
    const V expect = Evaluate(cases[i], &sat);
    for (int j = 0; j < 4; ++j) {
      if (!SameBits(got[i][j], expect[j]) || got_sat[i][j] != sat[j]) {
        if (++failures <= 10)
          ADD_FAILURE() << "case " << i << " op " << cases[i].op << " component " << j
                        << ": expected " << expect[j] << " (sat " << sat[j] << "), found "
                        << got[i][j] << " (sat " << got_sat[i][j] << "), diff "
                        << got[i][j] - expect[j];
      }
    }
  }
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace ps1x::gl
