// The modifier chain that grows the scaled z = A' x + B' back to the approximation
// (docs/technique.md section 3): instruction 0 (the mad) has shift s_0, instructions 1..L
// square, y_i = s_i * y_(i-1)^2, so y_L = K z^m with K_0 = s_0, K_i = s_i K_(i-1)^2, m = 2^L.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/diagnostic.h"

namespace ps1x::power {

struct ModifierChain {
  // log2 of each instruction's multiplier: 0 = none (x1), 1 = _x2, 2 = _x4, 3 = _x8 (ps.1.4).
  std::vector<int> shifts;
  int m() const { return shifts.empty() ? 0 : 1 << (shifts.size() - 1); }
  int Length() const { return static_cast<int>(shifts.size()); }
  int MaxShift() const;
};

// log2(m) when m is a power of two in [1, 64], else nullopt.
std::optional<int> ChainLevels(int m);

// Every instruction with the same shift: the article's all-_x4 chain is UniformChain(8, 2).
ModifierChain UniformChain(int m, int shift);

// "x4,x4,x4,x4" (one entry per instruction, m = 2^(count-1)) or one entry "x4" applied to
// every instruction of the chain for `m` (m <= 0: the list must give every instruction).
// Accepts x1 x2 x4 x8. T010 bad syntax, T011 length does not match m.
std::optional<ModifierChain> ParseChain(const std::string& text, int m, Diagnostics* diags);
std::string ChainText(const ModifierChain& chain);  // "x4,x4,x4,x4"

// log2 K, exact in binary: log2 K_0 = s_0, log2 K_i = s_i + 2 log2 K_(i-1).
long double Log2K(const ModifierChain& chain);
// K^(-1/m): the per-pixel constant c (seed: 0.074325 for m = 8, all _x4).
double KInvRoot(const ModifierChain& chain);

struct MaxNResult {
  int m = 0;
  double k_inv_root = 0;  // K^(-1/m)
  double log2_k = 0;
  double max_n = 0;     // the largest n with A' = A K^(-1/m) <= 1 and |B'| <= 1
  double a_at_max = 0;  // A at max_n (= K^(1/m) up to the bisection tolerance)
  bool capped = false;  // A never exceeded K^(1/m) below kMaxExponent
};

// Root finding on n (A grows with n and |B| = A - 1 < A, so A' <= 1 is the binding
// constraint), to a relative tolerance of 1e-10 in n or 1e-13 in A, at most 200 steps. T012 for an
// empty or bad chain.
std::optional<MaxNResult> MaxN(const ModifierChain& chain, Diagnostics* diags);

}  // namespace ps1x::power
