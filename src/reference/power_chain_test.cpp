// The article's power chain (docs/technique.md sections 2, 3, 6): x^n ~= max(A x + B, 0)^m with m =
// 8, run as  tex t0; mad_x4_sat r0, t0, c0, c1; mul_x4 r0, r0, r0 (x3)  over a 256x1 ramp texture.
// A and B come from a small minimax fit written here (independent of src/power), checked
// against docs/technique.md's *checked* figures.
#include <gtest/gtest.h>

#include <cmath>

#include "reference/interpreter.h"
#include "reference/test_programs.h"

namespace ps1x {
namespace {

using namespace ps1x::testing;

struct Fit {
  double a = 0, b = 0, max_error = 0;
};

// max |max(A x + B, 0)^m - x^n| over [lo, hi], by dense sampling (the lobes are smooth).
double LobeMax(double a, double b, double n, int m, double lo, double hi) {
  const int kSteps = 4000;
  double worst = 0;
  for (int i = 0; i <= kSteps; ++i) {
    double x = lo + (hi - lo) * i / kSteps;
    double approx = std::pow(std::max(a * x + b, 0.0), m);
    worst = std::max(worst, std::fabs(approx - std::pow(x, n)));
  }
  return worst;
}

// docs/technique.md 2: A = (k^(n/m) - 1) / (k - 1), B = 1 - A, with k chosen so that the largest
// error left of k equals the largest error right of k (bisection on the difference).
Fit MinimaxFit(double n, int m) {
  auto coeffs = [&](double k, double* a, double* b) {
    *a = (std::pow(k, n / m) - 1) / (k - 1);
    *b = 1 - *a;
  };
  auto diff = [&](double k) {
    double a, b;
    coeffs(k, &a, &b);
    return LobeMax(a, b, n, m, 0, k) - LobeMax(a, b, n, m, k, 1);
  };
  double lo = 1e-3, hi = 1 - 1e-6;  // left lobe grows with k, right lobe shrinks
  for (int it = 0; it < 60; ++it) {
    double mid = 0.5 * (lo + hi);
    (diff(mid) > 0 ? hi : lo) = mid;
  }
  Fit f;
  coeffs(0.5 * (lo + hi), &f.a, &f.b);
  f.max_error = std::max(LobeMax(f.a, f.b, n, m, 0, 0.5 * (lo + hi)),
                         LobeMax(f.a, f.b, n, m, 0.5 * (lo + hi), 1));
  return f;
}

TEST(PowerChainFit, MatchesTechniqueChecks) {
  // docs/technique.md 2 (*checked*): n = 16: A ~= 1.918, error ~= 0.0082; n = 100: A ~= 11.576,
  // error ~= 0.0149.
  Fit f16 = MinimaxFit(16, 8);
  EXPECT_NEAR(f16.a, 1.918, 0.002);
  EXPECT_NEAR(f16.max_error, 0.0082, 0.0003);
  Fit f100 = MinimaxFit(100, 8);
  EXPECT_NEAR(f100.a, 11.576, 0.01);
  EXPECT_NEAR(f100.max_error, 0.0149, 0.0003);
}

// The 256-level table out[k] (real values) of the chain under a profile.
std::vector<double> RunChain(const Profile& profile, float a_scaled, float b_scaled) {
  ShaderInputs in = Frame(256, 1);
  std::vector<uint8_t> ramp;
  for (int k = 0; k < 256; ++k) ramp.insert(ramp.end(), {static_cast<uint8_t>(k), 0, 0, 255});
  in.stages[0] = Texture2D(256, 1, ramp);  // pixel x samples texel floor((x + 0.5) / 256 * 256) = x
  SetConst(&in, 0, a_scaled, a_scaled, a_scaled, a_scaled);
  SetConst(&in, 1, b_scaled, b_scaled, b_scaled, b_scaled);
  std::vector<Instruction> list = {Ins(Opcode::kTex, DT(0), {}),
                                   Ins(Opcode::kMad, DR(0), {T(0), C(0), C(1)}, {2, true})};
  for (int i = 0; i < 3; ++i) list.push_back(Ins(Opcode::kMul, DR(0), {R(0), R(0)}, {2}));
  Program p = MakeProgram(11, list);
  ReferenceOutput out = RunReference(p, SimplePlan(p), profile, in, {std::nullopt, false});
  std::vector<double> table;
  double d = profile.IsFloat() ? 1.0 : profile.grid_denominator;
  for (int k = 0; k < 256; ++k) table.push_back(out.result.r0.values[static_cast<size_t>(k)].x / d);
  return table;
}

struct ChainRow {
  double n;
  double nv2x_table_error;  // docs/technique.md 6, "1/255 grid, float-fit constants" (*checked*
                            // simulation)
};

TEST(PowerChain, FloatMatchesFitAndNv2xShowsQuantization) {
  // docs/technique.md 3: with _x4 on all four instructions K = 4^(2m-1) = 4^15 and A' = A K^(-1/m),
  // B' = B K^(-1/m); K^(-1/8) = 0.074325.
  const int m = 8;
  const double k_root = std::pow(4.0, -15.0 / m);
  ASSERT_NEAR(k_root, 0.074325, 5e-7);
  const ChainRow rows[] = {{16, 0.074}, {64, 0.050}, {116, 0.034}};
  for (const auto& row : rows) {
    Fit fit = MinimaxFit(row.n, m);
    auto a_scaled = static_cast<float>(fit.a * k_root);
    auto b_scaled = static_cast<float>(fit.b * k_root);
    ASSERT_LE(std::fabs(a_scaled), 1.0f) << "n = " << row.n << " is within max n = 116.34";

    // float: out = 4^15 max(A' x + B', 0)^8 = max(A x + B, 0)^8 with A = A' K^(1/m) for the
    // float constants A', B' the shader holds and x = k/255 as the 8-bit texel gives it (in
    // float), evaluated here in double. The chain itself runs in float32, so it matches only to
    // float32's rounding: with u = 2^-24, the mad rounds z = A'x + B' to a relative error of at
    // most u (|A'x| + |z|) / |z|, and each of the 3 squarings doubles the relative error and adds
    // u: |out - expected| <= out (8 u (|A'x| + |z|) / |z| + 7 u). That first-order bound, not a
    // fixed 1e-6, is what can be asserted (observed: up to ~1.6e-6 at n = 64).
    std::vector<double> f = RunChain(Prof("float"), a_scaled, b_scaled);
    double float_vs_fit = 0, float_vs_pow = 0;
    const double u = std::ldexp(1.0, -24);
    for (int k = 0; k < 256; ++k) {
      double x = static_cast<double>(static_cast<float>(k) / 255.0f);
      double z = a_scaled * x + b_scaled;
      double expected = std::pow(std::max(z / k_root, 0.0), m);
      double got = f[static_cast<size_t>(k)];
      double bound =
          z > 0 ? expected * (8 * u * (std::fabs(a_scaled * x) + z) / z + 7 * u) * 1.01 + 1e-12
                : 1e-12;
      EXPECT_LE(std::fabs(got - expected), bound) << "n = " << row.n << " k = " << k;
      float_vs_fit = std::max(float_vs_fit, std::fabs(got - expected));
      float_vs_pow = std::max(float_vs_pow, std::fabs(got - std::pow(k / 255.0, row.n)));
    }
    EXPECT_LT(float_vs_fit, 1e-5) << "n = " << row.n;
    EXPECT_LE(float_vs_pow, fit.max_error + 1e-5) << "n = " << row.n;

    // nv2x: every stage rounds to 1/255; the error against x^n is dominated by quantization.
    std::vector<double> q = RunChain(Prof("nv2x"), a_scaled, b_scaled);
    double nv_vs_pow = 0;
    for (int k = 0; k < 256; ++k)
      nv_vs_pow =
          std::max(nv_vs_pow, std::fabs(q[static_cast<size_t>(k)] - std::pow(k / 255.0, row.n)));
    RecordProperty("nv2x_max_error_n" + std::to_string(static_cast<int>(row.n)),
                   std::to_string(nv_vs_pow));
    std::printf(
        "power chain m = 8, n = %g: float max error %.5f (fit %.5f, float32 deviation %.2e), "
        "nv2x max error %.5f\n",
        row.n, float_vs_pow, fit.max_error, float_vs_fit, nv_vs_pow);
    EXPECT_GT(nv_vs_pow, float_vs_pow) << "n = " << row.n;
    // Cross-check against docs/technique.md 6's independent simulation of the same chain (1/255
    // grid, round to nearest, float-fit constants): 0.074, 0.050, 0.034.
    EXPECT_NEAR(nv_vs_pow, row.nv2x_table_error, 0.001) << "n = " << row.n;
    EXPECT_LT(nv_vs_pow, 0.1) << "n = " << row.n << " (docs/technique.md 6 bound)";
  }
}

}  // namespace
}  // namespace ps1x
