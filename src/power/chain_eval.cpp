#include "power/chain_eval.h"

#include <algorithm>
#include <cmath>

namespace ps1x::power {

namespace {

// Exact floor division for b > 0.
int64_t FloorDiv(int64_t a, int64_t b) {
  int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

// docs/arithmetic.md step 6: nearest = floor((2N + Q) / (2Q)) (ties up), truncate = floor(N/Q).
int64_t RoundQuotient(int64_t n, int64_t q, Rounding rounding) {
  switch (rounding) {
    case Rounding::kNearest: return FloorDiv(2 * n + q, 2 * q);
    case Rounding::kTruncate: return FloorDiv(n, q);
  }
  return 0;
}

// Steps 5-8 for a product-type result, the real value N / (4 D^2): shift, then round the count
// N D / (4 D^2) once, _sat, range clamp (fixed_point.h: count = Round(n * D, q)).
int64_t Finish(int64_t n, int shift, bool sat, const Profile& p) {
  const int64_t d = p.grid_denominator;
  int64_t q = 4 * d * d;
  n *= d;
  if (shift >= 0)
    n *= int64_t{1} << shift;
  else
    q *= int64_t{1} << -shift;
  int64_t k = RoundQuotient(n, q, p.rounding);
  if (sat) k = std::clamp<int64_t>(k, 0, d);
  return std::clamp<int64_t>(k, p.range_min, p.range_max);
}

float FinishFloat(float v, int shift, bool sat) {
  v = std::ldexp(v, shift);
  return sat ? std::clamp(v, 0.0f, 1.0f) : v;
}

// The squarings y_i = 2^s_i y^2 (mul_si y, y, y), each rounded once.
double Squarings(double z, const ModifierChain& chain, const Profile& p) {
  if (p.IsFloat()) {
    float y = static_cast<float>(z);
    for (size_t i = 1; i < chain.shifts.size(); ++i) y = FinishFloat(y * y, chain.shifts[i], false);
    return y;
  }
  int64_t k = static_cast<int64_t>(z);
  for (size_t i = 1; i < chain.shifts.size(); ++i) {
    int64_t h = 2 * k;
    k = Finish(h * h, chain.shifts[i], false, p);
  }
  return static_cast<double>(k);
}

}  // namespace

int64_t FinishProduct(int64_t n, int shift, bool sat, const Profile& p) {
  return Finish(n, shift, sat, p);
}

// Step 3 in half-steps: the NV unsigned-mapping clamp first (docs/hardware.md 6.3).
int64_t InvertHalfSteps(int64_t h, const Profile& p) {
  const int64_t two_d = 2 * int64_t{p.grid_denominator};
  if (p.unsigned_mapping_clamps) h = std::clamp<int64_t>(h, 0, two_d);
  return two_d - h;
}

int64_t BiasHalfSteps(int64_t h, const Profile& p) {
  const int64_t two_d = 2 * int64_t{p.grid_denominator};
  if (p.unsigned_mapping_clamps) h = std::max<int64_t>(h, 0);
  return h - two_d / 2;
}

double TexelValue(int k, const Profile& p) {
  if (p.IsFloat()) return static_cast<float>(k) / 255.0f;
  // Round(k D / 255) exactly (docs/arithmetic.md "Inputs").
  return static_cast<double>(RoundQuotient(int64_t{k} * p.grid_denominator, 255, p.rounding));
}

double ConstantValue(double c, const Profile& p) {
  if (p.clamp_constants) c = std::clamp(c, -1.0, 1.0);
  if (p.IsFloat()) return static_cast<float>(c);
  double scaled = static_cast<double>(static_cast<float>(c)) * p.grid_denominator;
  int64_t k = 0;
  switch (p.rounding) {
    case Rounding::kNearest: k = static_cast<int64_t>(std::floor(scaled + 0.5)); break;
    case Rounding::kTruncate: k = static_cast<int64_t>(std::floor(scaled)); break;
  }
  return static_cast<double>(std::clamp<int64_t>(k, p.range_min, p.range_max));
}

double RealValue(double value, const Profile& p) {
  return p.IsFloat() ? value : value / p.grid_denominator;
}

double EvalUniformChain(double x, double a_prime, double b_prime, const ModifierChain& chain,
                        const Profile& p) {
  if (chain.shifts.empty()) return 0;
  if (p.IsFloat()) {
    float z = static_cast<float>(x) * static_cast<float>(a_prime) + static_cast<float>(b_prime);
    return Squarings(FinishFloat(z, chain.shifts[0], true), chain, p);
  }
  // mad: N = h0 h1 + 2D h2 over Q = 4D^2 (docs/arithmetic.md step 4), h = 2k.
  const int64_t d = p.grid_denominator;
  int64_t n = (2 * static_cast<int64_t>(x)) * (2 * static_cast<int64_t>(a_prime)) +
              2 * d * (2 * static_cast<int64_t>(b_prime));
  return Squarings(static_cast<double>(Finish(n, chain.shifts[0], true, p)), chain, p);
}

double EvalPerPixelChain(double x, double a_prime, double c, const ModifierChain& chain,
                         const Profile& p) {
  if (chain.shifts.empty()) return 0;
  if (p.IsFloat()) {
    // 1-x, then -A' (negate last), the mad in float.
    float z = -static_cast<float>(a_prime) * (1.0f - static_cast<float>(x)) + static_cast<float>(c);
    return Squarings(FinishFloat(z, chain.shifts[0], true), chain, p);
  }
  const int64_t d = p.grid_denominator;
  int64_t h0 = -(2 * static_cast<int64_t>(a_prime));
  int64_t h1 = InvertHalfSteps(2 * static_cast<int64_t>(x), p);
  int64_t h2 = 2 * static_cast<int64_t>(c);
  int64_t n = h0 * h1 + 2 * d * h2;
  return Squarings(static_cast<double>(Finish(n, chain.shifts[0], true, p)), chain, p);
}

}  // namespace ps1x::power
