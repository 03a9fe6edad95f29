// The arithmetic core: the single C++ statement of every fixed-point rule of docs/arithmetic.md,
// in the spec's order (docs/hardware.md 6.1): input conversion, replicate selector, source
// modifiers, the operation (arith.h), shift, round once, _sat, range clamp, write mask.
//
// Units. A register component is an integer count k of grid steps 1/D (D = grid_denominator).
// Source modifiers work in half-steps h = 2k (units of 1/(2D)) so that `_bias` (-0.5 = -D
// half-steps) stays exact. An operation's exact result is a rational `Exact{n, q}` in REAL units
// (value = n / q); rounding to the grid is count = Round(n * D, q). All of it is exact integer
// arithmetic: int64 for the operands, __int128 for the final n * D (a custom profile may have
// D = 2^16 and counts up to 2^20, whose dp4 with _x8 reaches 2^47 before the * D).
//
// The `float` profile (D = 0) follows the same order in 32-bit float on real values with no
// rounding and no range clamp (docs/arithmetic.md "Float profile").
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "asm/program.h"
#include "profile/profile.h"

namespace ps1x::ref {

using Vec4d = std::array<double, 4>;  // one register: counts (quantized) or reals (float)

// floor(a / b) for b > 0, exact for every int64 a.
int64_t FloorDiv(int64_t a, int64_t b);

// An exact rational value n / q (q > 0) in real units.
struct Exact {
  int64_t n = 0;
  int64_t q = 1;
};
Exact operator+(Exact a, Exact b);
Exact operator-(Exact a, Exact b);
Exact operator*(Exact a, Exact b);
// The instruction shift (docs/arithmetic.md step 5): _x2.._x8 multiply n, _d2.._d8 multiply q.
Exact Shift(Exact v, int shift);
double ToDouble(Exact v);  // real value, for traces

// Rounds the rational n / q (q > 0) to an integer with the profile's rule (docs/arithmetic.md
// step 6): nearest = floor((2n + q) / (2q)), ties toward +infinity; truncate = floor(n / q).
int64_t Round(int64_t n, int64_t q, Rounding rounding);

// Rounds a real value to a grid count: Round(x * D) evaluated in double (exact for the float
// operands it is given: x * D has at most 24 + 17 significant bits). Used for constants,
// texture-addressing results stored in registers, and the background colour.
int64_t RealToCount(double x, const Profile& profile);

// Clamps a count to [range_min, range_max]; *clipped is set when it had to.
int64_t ClampToRange(int64_t count, const Profile& profile, bool* clipped);

// ---- Inputs (docs/arithmetic.md "Inputs"), giving register values (counts, or reals for float).
// Constant: clamp to [-1,1] when the profile says so (docs/hardware.md 2.1, 11.2), then
// Round(c * D); the count is kept inside the register range.
double ConstantValue(float c, const Profile& profile);
// Colour v#: saturate to [0,1] (docs/hardware.md 2.2), quantize to color_bits
// (q = floor(v (2^b - 1) + 0.5)), then Round(q D / (2^b - 1)) exactly.
double ColorValue(float v, const Profile& profile);
// ColorValue for every pixel of a frame: Round(q D / (2^b - 1)) tabled once per profile.
class ColorTable {
 public:
  explicit ColorTable(const Profile& profile);
  double operator()(float v) const;  // ColorValue(v, profile), bit for bit
  // out[i] = ColorValue(in[i]) for n floats (a frame's planes; every value is exact in float).
  void Convert(const float* in, size_t n, float* out) const;

 private:
  int64_t m_levels;
  std::vector<double> m_values;  // per level q
  std::vector<float> m_floats;   // the same values as float
};
// Texel channel: unsigned 8-bit k -> Round(k D / 255); signed 8-bit s -> Round(s D / 128).
double TexelValue(int k, bool is_signed, const Profile& profile);

// ---- Selector and source modifiers (docs/hardware.md 6.1, 6.3, 6.4).
// Replicate selector: the component a result component c reads.
int SelectedComponent(Selector selector, int c);
// Source modifiers in half-steps, in spec order: NV unsigned-mapping clamp (profile), invert,
// bias, bx2, x2, negate last. `_dz`/`_dw` are not arithmetic modifiers and are ignored here.
int64_t ApplySourceModifiers(int64_t h, uint8_t mods, const Profile& profile);
// Float profile: a denormal becomes a zero of the same sign, as the D3D10+ float rules, GPU
// shader cores and llvmpipe (FTZ/DAZ) do; docs/arithmetic.md "Float profile".
float FlushDenormal(float x);
// The same on real values for the float profile (6.3 as written; NV clamps not applied).
// Operands are never denormal and the modifiers (1 - x, x - 0.5, powers of two) cannot make
// one from a normal float, so no flush is needed here.
float ApplySourceModifiersFloat(float x, uint8_t mods);
// A register value (count or real) after the modifiers, as the operand of an operation.
Exact ModifiedExact(double count, uint8_t mods, const Profile& profile);

// ---- Result: shift, round once, _sat, range clamp (docs/arithmetic.md steps 5-8).
struct Finished {
  double value = 0;        // count (quantized) or real (float): what the register receives
  double exact = 0;        // the exact result after the shift, in counts (reals for float)
  bool saturated = false;  // clamped by _sat
  bool clipped = false;    // clamped at the profile range
};
Finished FinishExact(Exact v, int shift, bool sat, const Profile& profile);
Finished FinishFloat(float v, int shift, bool sat);

}  // namespace ps1x::ref
