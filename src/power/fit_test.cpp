#include "power/fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ps1x::power {
namespace {

// Independent check: brute-force max |error| on a uniform grid of `points` in long double.
// Points cover [lo, 1]; callers only narrow it where x^n is provably negligible below lo.
long double BruteForceMaxError(double n, int m, double a, int points, long double lo = 0) {
  long double best = 0;
  for (int i = 0; i <= points; ++i) {
    long double x = lo + (1 - lo) * static_cast<long double>(i) / points;
    long double t = a * x + (1 - static_cast<long double>(a));
    long double approx = t > 0 ? std::pow(t, static_cast<long double>(m)) : 0;
    best = std::max(best, std::fabs(approx - std::pow(x, static_cast<long double>(n))));
  }
  return best;
}

PowerFit MustFit(double n, int m) {
  FitOutcome o = Fit(n, m);
  EXPECT_TRUE(o.fit.has_value()) << "n=" << n << " m=" << m;
  return o.fit.value_or(PowerFit{});
}

TEST(Fit, SeedValues_N16M8_And_N100M8) {
  // docs/technique.md section 2 (*checked* values): A ~= 1.918, err ~= 0.0082; A ~= 11.576, 0.0149.
  PowerFit f16 = MustFit(16, 8);
  EXPECT_NEAR(f16.a, 1.918, 0.0005);
  EXPECT_NEAR(f16.b, 1 - f16.a, 1e-15);
  EXPECT_NEAR(f16.max_error, 0.0082, 0.00005);
  PowerFit f100 = MustFit(100, 8);
  EXPECT_NEAR(f100.a, 11.576, 0.0005);
  EXPECT_NEAR(f100.max_error, 0.0149, 0.00005);
}

TEST(Fit, LobesBalanced_AndCrossingAtK) {
  for (double n : {3.5, 16.0, 100.0, 1000.0}) {
    PowerFit f = MustFit(n, 2);
    EXPECT_NEAR(f.left_error, f.right_error, 1e-12 + 1e-9 * f.max_error) << n;
    // The approximation equals x^n at k (the definition of k).
    long double at_k = Approximation(f.k, f.a, f.m);
    EXPECT_NEAR(static_cast<double>(at_k), std::pow(f.k, n), 1e-12) << n;
  }
}

// Fits computed ahead on several threads are the fits: their lobes balance, the approximation
// crosses x^n at k, and the error agrees with a brute-force scan; asking again gives the same.
TEST(Fit, PrefetchedOnThreads_AreRightAndStable) {
  const std::vector<double> ns = {20.5, 33.25, 47.0, 61.75, 20.5};  // a repeat is fitted once
  PrefetchFits(ns, 4);
  for (double n : ns) {
    PowerFit f = MustFit(n, 4);
    EXPECT_NEAR(f.left_error, f.right_error, 1e-12 + 1e-9 * f.max_error) << n;
    EXPECT_NEAR(static_cast<double>(Approximation(f.k, f.a, f.m)), std::pow(f.k, n), 1e-12) << n;
    EXPECT_NEAR(f.max_error, static_cast<double>(BruteForceMaxError(n, 4, f.a, 200000)),
                1e-6 * f.max_error + 1e-9)
        << n;
    PowerFit again = MustFit(n, 4);
    EXPECT_EQ(again.a, f.a);
    EXPECT_EQ(again.max_error, f.max_error);
  }
}

TEST(Fit, MatchesBruteForce_2e6Points) {
  // The dense evaluation is claimed right to 1e-6; a 2e6-point grid is itself right to about
  // (lobe curvature) * (step/2)^2, far below 1e-6 for these n (the lobes are >= 1e-4 wide).
  struct Case {
    double n;
    int m;
    int points;
  };
  for (Case c : {Case{16, 8, 200000}, Case{100, 8, 2000000}, Case{7.3, 1, 200000},
                 Case{10000, 4, 2000000}}) {
    PowerFit f = MustFit(c.n, c.m);
    long double brute = BruteForceMaxError(c.n, c.m, f.a, c.points);
    EXPECT_NEAR(f.max_error, static_cast<double>(brute), 1e-6) << "n=" << c.n << " m=" << c.m;
    // The fit's own error is never below what the grid finds (it is a maximum).
    EXPECT_GE(f.max_error, static_cast<double>(brute) - 1e-12);
    EXPECT_NEAR(MaxErrorForSlope(c.n, c.m, f.a), f.max_error, 1e-9);
  }
}

TEST(Fit, MinimaxIsBetterThanNearbySlopes) {
  // Equioscillation: moving A either way raises the max error.
  PowerFit f = MustFit(40, 4);
  for (double d : {-1e-3, 1e-3}) EXPECT_GT(MaxErrorForSlope(40, 4, f.a + d), f.max_error) << d;
}

TEST(Fit, ErrorFallsAsMGrows) {
  for (double n : {64.0, 100.0, 500.0}) {
    double prev = 1;
    for (int m : {1, 2, 4, 8, 16, 32, 64}) {
      PowerFit f = MustFit(n, m);
      EXPECT_LT(f.max_error, prev) << "n=" << n << " m=" << m;
      prev = f.max_error;
    }
  }
}

TEST(Fit, NEqualsM_IsExact) {
  for (int m : {1, 8, 64}) {
    PowerFit f = MustFit(m, m);
    EXPECT_EQ(f.a, 1.0);
    EXPECT_EQ(f.b, 0.0);
    EXPECT_EQ(f.max_error, 0.0);
  }
}

TEST(Fit, NJustAboveM_IsTinyAndFinite) {
  PowerFit f = MustFit(8 + 1e-9, 8);
  EXPECT_TRUE(std::isfinite(f.a));
  EXPECT_NEAR(f.a, 1.0, 1e-8);
  EXPECT_LT(f.max_error, 1e-9);
  EXPECT_GE(f.max_error, 0.0);
}

TEST(Fit, LargeNAndNonInteger) {
  PowerFit big = MustFit(1e4, 1);
  EXPECT_TRUE(std::isfinite(big.max_error));
  EXPECT_GT(big.max_error, 0.0);
  EXPECT_LT(big.max_error, 0.5);
  // For m = 1 the left lobe peaks at the clamp's kink (x0 = -B/A), where the error's slope is
  // ~n x0^(n-1) ~ 1.4e3, so a grid is only right to slope * step: use 2e6 points on
  // [0.999, 1] (step 5e-10). Below 0.999 the error is at most 0.999^1e4 = 4.5e-5.
  EXPECT_NEAR(big.max_error,
              static_cast<double>(BruteForceMaxError(1e4, 1, big.a, 2000000, 0.999L)), 1e-6);
  PowerFit frac = MustFit(12.75, 8);
  EXPECT_GT(frac.a, 1.0);
  EXPECT_LT(frac.max_error, MustFit(16, 8).max_error);
  PowerFit m64 = MustFit(1e4, 64);
  EXPECT_LT(m64.max_error, big.max_error);
}

TEST(Fit, RejectsBadInput) {
  struct Case {
    double n;
    int m;
    const char* code;
  };
  for (Case c : {Case{NAN, 8, "T001"}, Case{INFINITY, 8, "T001"}, Case{-INFINITY, 8, "T001"},
                 Case{0, 8, "T001"}, Case{-3, 1, "T001"}, Case{1e9, 8, "T001"}, Case{16, 0, "T002"},
                 Case{16, -2, "T002"}, Case{7.99, 8, "T003"}}) {
    FitOutcome o = Fit(c.n, c.m);
    EXPECT_FALSE(o.fit.has_value()) << c.n << " " << c.m;
    ASSERT_EQ(o.diagnostics.size(), 1u);
    EXPECT_EQ(o.diagnostics[0].code, c.code);
    EXPECT_FALSE(o.diagnostics[0].message.empty());
  }
}

}  // namespace
}  // namespace ps1x::power
