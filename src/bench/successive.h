// Successive multiplications (docs/technique.md section 1, "traditional answers"): x^n for an
// integer n by repeated squaring, x, x^2, x^4, ..., plus one product for every further set bit
// of n. x^16 is four squarings; x^13 = x^8 x^4 x^1 is three squarings and two products. Every
// product is quantized, and the count of slots grows with the bits of n.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace ps1x::bench {

// The powers of two whose product is x^n, lowest first: 13 -> {1, 4, 8}. Empty for n < 1.
std::vector<int> DecomposeExponent(int n);

struct SuccessiveCount {
  int squarings = 0;  // floor(log2 n)
  int products = 0;   // set bits of n minus one
  int slots() const { return squarings + products; }
};
SuccessiveCount CountSuccessive(int n);

struct SuccessiveShader {
  std::string text;  // ps.1.x assembly, r0 = x^n (x = stage 0 red, every channel)
  int version = 11;
  int arithmetic_slots = 0;  // instructions the chain needs (may exceed 8: then it cannot run)
  bool fits = true;          // arithmetic_slots <= 8 (docs/hardware.md 1)
  std::vector<std::string> steps;  // "x^2 = x^1 x^1", ... in emission order, for tests
};

// ps.1.1 (x read from t0 directly) or ps.1.4 (`texld r0, t0` first). nullopt for n < 1 or
// another version. Registers: ps.1.1 has r0 and r1, enough because at most two powers are live.
std::optional<SuccessiveShader> GenerateSuccessive(int n, int version);

}  // namespace ps1x::bench
