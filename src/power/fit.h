// The minimax fit of the article's approximation (docs/technique.md section 2):
//   x^n ~= max(A x + B, 0)^m   on [0,1],  A + B = 1,
// with the second crossing point k chosen so that the largest error left of k equals the
// largest error right of k (equioscillation).
#pragma once

#include <optional>
#include <vector>

#include "common/diagnostic.h"

namespace ps1x::power {

// Accepted ranges (Fit reports T001/T002 outside them). n up to 1e5 works; 1e4 is tested.
constexpr double kMaxExponent = 1e5;
constexpr int kMaxM = 1024;

struct PowerFit {
  double n = 0;
  int m = 1;
  double a = 1;            // slope A
  double b = 0;            // B = 1 - A
  double k = 0;            // crossing point in (0,1) (0 when n == m: the fit is exact everywhere)
  double max_error = 0;    // max |max(Ax+B,0)^m - x^n| over [0,1]
  double left_error = 0;   // max of x^n - approx on [0,k] (approx is below x^n there)
  double right_error = 0;  // max of approx - x^n on [k,1]
  int iterations = 0;      // root-finding steps on k
};

struct FitOutcome {
  std::optional<PowerFit> fit;
  Diagnostics diagnostics;  // T001 bad n, T002 bad m, T003 n < m
};

// Never throws; every loop is capped. Errors are right to about 1e-12 (see fit.cpp). Outcomes
// are memoized per (n, m) for the process.
FitOutcome Fit(double n, int m);

// Computes the fits of every n of `ns` with this m that are not memoized yet, spread over the
// machine's cores, so that a caller about to ask for many (a per-pixel search over n, a map's
// distinct exponents) pays for them in parallel. Only a hint: Fit's results do not change.
void PrefetchFits(const std::vector<double>& ns, int m);

// Max |max(a x + 1 - a, 0)^m - x^n| over [0,1] for an arbitrary slope a (a >= 1 assumed by
// nothing; any finite a works), evaluated the same dense way as Fit. For checking constants.
double MaxErrorForSlope(double n, int m, double a);

// The approximation and the exact function, in long double.
long double Approximation(long double x, long double a, int m);

}  // namespace ps1x::power
