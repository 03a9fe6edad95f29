#include "power/fit.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

namespace ps1x::power {

namespace {

using Real = long double;

Diagnostic Error(const char* code, std::string message) {
  return {Severity::kError, code, "", {}, std::move(message)};
}

// How a lobe's maximum is found, and why it is right to far better than 1e-6:
//  1. Coarse scan in long double over a sorted set of points: 128 uniform points plus, from
//     each end, 64 points geometric in the distance to that end from 1e-16 to the full width.
//     The geometric points matter for large n: the lobes then sit within ~1/n of k and of 1,
//     far narrower than a uniform step, and a relative spacing of 1.78 resolves them at any n.
//  2. Every sampled local maximum is refined by golden-section search between its two
//     neighbours (a bracket that holds the true maximum when the lobe is unimodal there),
//     72 steps, shrinking the bracket by 0.618^72 ~ 1e-15. Only local maxima within a factor
//     2 of the best sample are refined (rounding noise near the lobe's zeros makes many tiny
//     ones; refining a value can raise it by far less than a factor 2). Near a maximum the error is
//     flat (quadratic in x), so the value is then exact to ~1e-18; the coarse scan only has to land
//     in the right bracket. fit_test.cpp checks it against 2e6-point brute force.
constexpr int kUniformPoints = 128;
constexpr int kGeometricPoints = 64;
constexpr Real kGeometricDecades = 16;
constexpr int kGoldenSteps = 72;
constexpr int kMaxBisections = 200;
constexpr Real kKTolerance = 1e-16L;
constexpr Real kBalance = 1e-13L;

template <class F>
Real GoldenMax(const F& f, Real lo, Real hi) {
  const Real g = (std::sqrt(Real(5)) - 1) / 2;
  Real x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  Real f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < kGoldenSteps && hi - lo > 0; ++i) {
    if (f1 < f2) {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = f(x2);
    } else {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = f(x1);
    }
  }
  return std::max(f1, f2);
}

// Maximum of f over [lo, hi] (see the comment above for the method).
template <class F>
Real DenseMax(const F& f, Real lo, Real hi) {
  if (!(hi > lo)) return std::max(f(lo), f(hi));
  const Real w = hi - lo;
  std::vector<Real> xs;
  xs.reserve(kUniformPoints + 2 * kGeometricPoints + 2);
  for (int i = 0; i <= kUniformPoints; ++i) xs.push_back(lo + w * i / kUniformPoints);
  for (int j = 0; j < kGeometricPoints; ++j) {
    Real d = w * std::pow(Real(10), -kGeometricDecades + kGeometricDecades * j / kGeometricPoints);
    xs.push_back(lo + d);
    xs.push_back(hi - d);
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::vector<Real> fs(xs.size());
  for (size_t i = 0; i < xs.size(); ++i) fs[i] = f(xs[i]);
  Real best = *std::max_element(fs.begin(), fs.end());
  const Real sampled_best = best;
  for (size_t i = 0; i < xs.size(); ++i) {
    bool left_ok = i == 0 || fs[i] >= fs[i - 1];
    bool right_ok = i + 1 == xs.size() || fs[i] >= fs[i + 1];
    if (!left_ok || !right_ok || fs[i] < sampled_best / 2) continue;
    Real a = xs[i == 0 ? 0 : i - 1], b = xs[i + 1 == xs.size() ? i : i + 1];
    best = std::max(best, GoldenMax(f, a, b));
  }
  return best;
}

Real SlopeForCrossing(Real k, Real n, int m) {
  // A = (k^(n/m) - 1) / (k - 1): the line through (k, k^(n/m)) and (1, 1); its limits are
  // A = 1 at k = 0 and the tangent slope n/m at k = 1.
  if (k >= 1) return n / m;
  return (1 - std::pow(k, n / m)) / (1 - k);
}

}  // namespace

long double Approximation(long double x, long double a, int m) {
  Real t = a * x + (1 - a);
  if (t <= 0) return 0;
  Real y = 1;
  for (int i = 0; i < m; ++i) y *= t;  // exact integer power, cheaper than powl
  return y;
}

namespace {

FitOutcome ComputeFit(double n, int m) {
  FitOutcome out;
  if (!std::isfinite(n) || n <= 0 || n > kMaxExponent) {
    out.diagnostics.push_back(Error(
        "T001", fmt::format("expected an exponent n in (0, {:g}], found {}", kMaxExponent, n)));
    return out;
  }
  if (m < 1 || m > kMaxM) {
    out.diagnostics.push_back(
        Error("T002", fmt::format("expected m in [1, {}], found {}", kMaxM, m)));
    return out;
  }
  if (n < m) {
    out.diagnostics.push_back(
        Error("T003",
              fmt::format("expected n >= m (m bounds the smallest usable n), found n = {} < m = {}",
                          n, m)));
    return out;
  }
  PowerFit fit;
  fit.n = n;
  fit.m = m;
  if (n == m) {  // max(x, 0)^m = x^n exactly: A = 1, B = 0, no error
    out.fit = fit;
    return out;
  }
  const Real rn = n;
  // Left of k the chord is below x^(n/m) (convexity), right of k above: both lobes >= 0.
  auto lobes = [&](Real k, Real* left, Real* right) {
    Real a = SlopeForCrossing(k, rn, m);
    auto below = [&](Real x) { return std::pow(x, rn) - Approximation(x, a, m); };
    auto above = [&](Real x) { return Approximation(x, a, m) - std::pow(x, rn); };
    *left = DenseMax(below, 0, k);
    *right = DenseMax(above, k, 1);
    return a;
  };
  // f(k) = left(k) - right(k) rises from < 0 at k = 0 (approx = x^m > x^n, no left lobe) to
  // > 0 at k = 1 (the tangent at 1, A = n/m, no right lobe). Root by the Illinois variant of
  // regula falsi (kept bracketed, ~10 steps instead of ~55 for bisection; a step that falls
  // outside the bracket is a bisection). Stops when the lobes agree to 1e-13 relative, the
  // bracket is below 1e-16, or after the cap: never on float equality alone.
  Real lo = 0, hi = 1;
  Real left = 0, right = 0, a = 1, k = 0;
  a = lobes(lo, &left, &right);
  Real f_lo = left - right;
  a = lobes(hi, &left, &right);
  Real f_hi = left - right;
  int side = 0, it = 0;
  for (; it < kMaxBisections; ++it) {
    k = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(k > lo && k < hi)) k = lo + (hi - lo) / 2;
    a = lobes(k, &left, &right);
    Real f = left - right;
    if (std::fabs(f) <= kBalance * std::max(left, right) || hi - lo < kKTolerance) break;
    if (f < 0) {
      lo = k;
      f_lo = f;
      if (side == -1) f_hi /= 2;
      side = -1;
    } else {
      hi = k;
      f_hi = f;
      if (side == 1) f_lo /= 2;
      side = 1;
    }
  }
  fit.k = static_cast<double>(k);
  fit.a = static_cast<double>(a);
  fit.b = static_cast<double>(1 - a);
  fit.left_error = static_cast<double>(left);
  fit.right_error = static_cast<double>(right);
  fit.max_error = static_cast<double>(std::max(left, right));
  fit.iterations = it;
  out.fit = fit;
  return out;
}

// A fit costs tens of thousands of long-double powers, and its callers ask for the same (n, m)
// again and again (MaxN's root search per chain, each object of a scene, each texel value): the
// outcome is a pure function of (n, m), so it is computed once per distinct pair per process.
// The memo is bounded (root searches over n make many one-off values) and computed outside the
// lock, so concurrent callers do not wait on each other's fits.
class FitMemo {
 public:
  std::optional<FitOutcome> Find(double n, int m) {
    std::lock_guard<std::mutex> lock(m_mutex);
    auto it = m_memo.find({n, m});
    if (it == m_memo.end()) return std::nullopt;
    return it->second;
  }
  void Store(double n, int m, const FitOutcome& out) {
    constexpr size_t kMaxMemo = 1 << 16;
    std::lock_guard<std::mutex> lock(m_mutex);
    if (m_memo.size() >= kMaxMemo) m_memo.clear();
    m_memo.emplace(std::make_pair(n, m), out);
  }

 private:
  std::mutex m_mutex;
  std::map<std::pair<double, int>, FitOutcome> m_memo;
};

FitMemo& Memo() {
  static FitMemo memo;
  return memo;
}

}  // namespace

FitOutcome Fit(double n, int m) {
  if (!std::isfinite(n)) return ComputeFit(n, m);  // NaN is no map key; refused at once anyway
  if (auto hit = Memo().Find(n, m)) return *hit;
  FitOutcome out = ComputeFit(n, m);
  Memo().Store(n, m, out);
  return out;
}

void PrefetchFits(const std::vector<double>& ns, int m) {
  std::vector<double> missing;
  for (double n : ns)
    if (std::isfinite(n) && !Memo().Find(n, m)) missing.push_back(n);
  std::sort(missing.begin(), missing.end());
  missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i = next++; i < missing.size(); i = next++) Fit(missing[i], m);
  };
  // This thread works too: hardware_concurrency - 1 helpers, none for a single fit.
  const size_t helpers = std::min<size_t>(std::max(1u, std::thread::hardware_concurrency()) - 1,
                                          missing.size() > 1 ? missing.size() - 1 : 0);
  std::vector<std::thread> pool;
  try {
    for (size_t t = 0; t < helpers; ++t) pool.emplace_back(work);
  } catch (const std::system_error&) {  // no thread to be had: this one does the rest
  }
  work();
  for (auto& t : pool) t.join();
}

double MaxErrorForSlope(double n, int m, double a) {
  const Real rn = n, ra = a;
  auto err = [&](Real x) { return std::fabs(Approximation(x, ra, m) - std::pow(x, rn)); };
  // |error| has kinks at its zeros; DenseMax refines every sampled local maximum, and the
  // zeros are minima, so the maxima it refines are smooth ones.
  return static_cast<double>(DenseMax(err, 0, 1));
}

}  // namespace ps1x::power
