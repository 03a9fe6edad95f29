#include "reference/fixed_point.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ps1x::ref {

namespace {
__extension__ using Int128 = __int128;  // GCC and Clang; exact n * D products

Int128 FloorDiv128(Int128 a, Int128 b) {
  Int128 quotient = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --quotient;
  return quotient;
}

// Brings two rationals to one denominator without growing it when one divides the other
// (the usual case: 2D and 4D^2), so that n stays small.
void Align(Exact* a, Exact* b) {
  if (a->q == b->q) return;
  if (a->q % b->q == 0) {
    b->n *= a->q / b->q;
    b->q = a->q;
  } else if (b->q % a->q == 0) {
    a->n *= b->q / a->q;
    a->q = b->q;
  } else {
    int64_t qa = a->q;
    a->n *= b->q;
    a->q *= b->q;
    b->n *= qa;
    b->q = a->q;
  }
}
}  // namespace

int64_t FloorDiv(int64_t a, int64_t b) {
  return static_cast<int64_t>(FloorDiv128(a, b));
}

Exact operator+(Exact a, Exact b) {
  Align(&a, &b);
  return {a.n + b.n, a.q};
}
Exact operator-(Exact a, Exact b) {
  Align(&a, &b);
  return {a.n - b.n, a.q};
}
Exact operator*(Exact a, Exact b) {
  return {a.n * b.n, a.q * b.q};
}

Exact Shift(Exact v, int shift) {
  if (shift > 0) v.n *= int64_t{1} << shift;
  if (shift < 0) v.q *= int64_t{1} << -shift;
  return v;
}

double ToDouble(Exact v) {
  return static_cast<double>(v.n) / static_cast<double>(v.q);
}

int64_t Round(int64_t n, int64_t q, Rounding rounding) {
  switch (rounding) {
    case Rounding::kNearest:
      return static_cast<int64_t>(FloorDiv128(Int128{2} * n + q, Int128{2} * q));
    case Rounding::kTruncate: return static_cast<int64_t>(FloorDiv128(n, q));
  }
  return 0;
}

int64_t RealToCount(double x, const Profile& profile) {
  double scaled = x * profile.grid_denominator;
  switch (profile.rounding) {
    case Rounding::kNearest: return static_cast<int64_t>(std::floor(scaled + 0.5));
    case Rounding::kTruncate: return static_cast<int64_t>(std::floor(scaled));
  }
  return 0;
}

int64_t ClampToRange(int64_t count, const Profile& profile, bool* clipped) {
  int64_t clamped = std::clamp<int64_t>(count, profile.range_min, profile.range_max);
  if (clipped) *clipped = clamped != count;
  return clamped;
}

double ConstantValue(float c, const Profile& profile) {
  // docs/hardware.md 2.1: real hardware clamps constants (def included) to [-1,1] on 1.x.
  double clamped = profile.clamp_constants ? std::clamp(static_cast<double>(c), -1.0, 1.0) : c;
  if (profile.IsFloat()) return FlushDenormal(static_cast<float>(clamped));
  return static_cast<double>(ClampToRange(RealToCount(clamped, profile), profile, nullptr));
}

namespace {
int64_t ColorLevels(const Profile& profile) {
  return (int64_t{1} << profile.color_bits) - 1;
}
// docs/hardware.md 2.2: v# is saturated on input and iterated at low precision.
int64_t ColorLevel(float v, int64_t levels) {
  // Saturated without branches to libm: NaN and negatives fail `v >= 0` and read as 0.
  const double saturated = v >= 0.0f ? (v <= 1.0f ? static_cast<double>(v) : 1.0) : 0.0;
  // floor of a value >= 0.5: truncation (ColorTable::Convert runs this per pixel).
  return static_cast<int64_t>(saturated * static_cast<double>(levels) + 0.5);
}
double LevelValue(int64_t q, int64_t levels, const Profile& profile) {
  if (profile.IsFloat())
    return static_cast<float>(static_cast<double>(q) / static_cast<double>(levels));
  return static_cast<double>(Round(q * profile.grid_denominator, levels, profile.rounding));
}
}  // namespace

double ColorValue(float v, const Profile& profile) {
  const int64_t levels = ColorLevels(profile);
  return LevelValue(ColorLevel(v, levels), levels, profile);
}

ColorTable::ColorTable(const Profile& profile) : m_levels(ColorLevels(profile)) {
  m_values.resize(static_cast<size_t>(m_levels) + 1);
  for (int64_t q = 0; q <= m_levels; ++q)
    m_values[static_cast<size_t>(q)] = LevelValue(q, m_levels, profile);
  m_floats.assign(m_values.begin(), m_values.end());
}

void ColorTable::Convert(const float* in, size_t n, float* out) const {
  for (size_t i = 0; i < n; ++i)
    out[i] = m_floats[static_cast<size_t>(ColorLevel(in[i], m_levels))];
}

double ColorTable::operator()(float v) const {
  return m_values[static_cast<size_t>(ColorLevel(v, m_levels))];
}

double TexelValue(int k, bool is_signed, const Profile& profile) {
  int64_t full_scale = is_signed ? 128 : 255;  // docs/hardware.md 8: signed texels are k/128
  if (profile.IsFloat()) return static_cast<float>(k) / static_cast<float>(full_scale);
  return static_cast<double>(
      Round(int64_t{k} * profile.grid_denominator, full_scale, profile.rounding));
}

int SelectedComponent(Selector selector, int c) {
  switch (selector) {
    case Selector::kNone: return c;
    case Selector::kR: return 0;
    case Selector::kG: return 1;
    case Selector::kB: return 2;
    case Selector::kA: return 3;
  }
  return c;
}

int64_t ApplySourceModifiers(int64_t h, uint8_t mods, const Profile& profile) {
  const int64_t d = profile.grid_denominator;  // 0.5 in half-steps; 1.0 is 2D
  // NVRC Table 4 (docs/hardware.md 6.3, 11.9): the unsigned input mappings behind 1-x, _bias and
  // _bx2 floor negative inputs at 0; UNSIGNED_INVERT also caps at 1.
  if (profile.unsigned_mapping_clamps && (mods & (kModInvert | kModBias | kModBx2))) {
    h = std::max<int64_t>(h, 0);
    if (mods & kModInvert) h = std::min<int64_t>(h, 2 * d);
  }
  // docs/hardware.md 6.1: complement, then bias, then x2, then negate.
  if (mods & kModInvert) h = 2 * d - h;
  if (mods & kModBias) h = h - d;
  if (mods & kModBx2) h = 2 * (h - d);
  if (mods & kModX2) h = 2 * h;
  if (mods & kModNegate) h = -h;
  return h;
}

float FlushDenormal(float x) {
  return std::fabs(x) < std::numeric_limits<float>::min() ? std::copysign(0.0f, x) : x;
}

float ApplySourceModifiersFloat(float x, uint8_t mods) {
  if (mods & kModInvert) x = 1.0f - x;
  if (mods & kModBias) x = x - 0.5f;
  if (mods & kModBx2) x = 2.0f * (x - 0.5f);
  if (mods & kModX2) x = 2.0f * x;
  if (mods & kModNegate) x = -x;
  return x;
}

Exact ModifiedExact(double count, uint8_t mods, const Profile& profile) {
  auto h = static_cast<int64_t>(2 * std::llround(count));
  return {ApplySourceModifiers(h, mods, profile), 2 * int64_t{profile.grid_denominator}};
}

Finished FinishExact(Exact v, int shift, bool sat, const Profile& profile) {
  Finished f;
  Exact shifted = Shift(v, shift);
  const int64_t d = profile.grid_denominator;
  f.exact = ToDouble(shifted) * static_cast<double>(d);
  // Round once (step 6); the count is n * D / q, formed in 128 bits.
  Int128 scaled = Int128{shifted.n} * d;
  Int128 count128 = profile.rounding == Rounding::kNearest
                        ? FloorDiv128(2 * scaled + shifted.q, Int128{2} * shifted.q)
                        : FloorDiv128(scaled, shifted.q);
  // A count beyond int64 is clipped by the range clamp below anyway.
  const Int128 kLimit = Int128{1} << 62;
  auto count = static_cast<int64_t>(std::clamp(count128, -kLimit, kLimit));
  if (sat) {  // docs/hardware.md 6.2: _sat clamps to [0,1] after the shift
    int64_t s = std::clamp<int64_t>(count, 0, d);
    f.saturated = s != count;
    count = s;
  }
  count = ClampToRange(count, profile, &f.clipped);  // docs/hardware.md 6.1 step 4, 7
  f.value = static_cast<double>(count);
  return f;
}

Finished FinishFloat(float v, int shift, bool sat) {
  Finished f;
  float shifted = FlushDenormal(std::ldexp(v, shift));
  f.exact = shifted;
  if (sat) {
    float s = std::clamp(shifted, 0.0f, 1.0f);
    f.saturated = s != shifted;
    shifted = s;
  }
  f.value = shifted;
  return f;
}

}  // namespace ps1x::ref
