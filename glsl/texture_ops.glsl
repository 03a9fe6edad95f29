// Texture-addressing values (docs/arithmetic.md "Inputs": addressing maths runs in 32-bit float
// on real values and is quantized only when stored; docs/hardware.md 7.1). The statements of
// each texture instruction are written by src/codegen/texture_emitter.cpp in the order of
// src/reference/interpreter.cpp RunTexture; these are the conversions they share.

// std::clamp(x, 0, 1) of the reference: -0.0 stays -0.0 (GLSL clamp() may give +0.0).
float ps_clamp01(float x) {
  return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
}

vec3 ps_clamp01(vec3 x) {
  return vec3(ps_clamp01(x.x), ps_clamp01(x.y), ps_clamp01(x.z));
}

#ifdef PS_FLOAT
// A register value as a real: registers hold reals under `float`.
vec4 ps_real(vec4 x) {
  return x;
}

// A texture instruction's source t(n) with its modifiers (only _bx2 is legal), as reals.
vec4 ps_tex_source(vec4 x, bool invert, bool bias, bool bx2, bool x2, bool negate) {
  return ps_fsource(x, invert, bias, bx2, x2, negate);
}

// A real stored into a register: unchanged under `float` (no grid, no range).
vec4 ps_store_real(vec4 x, bvec4 mask, inout ivec4 flags) {
  return x;
}

// texbeml: rgb times the luminance factor (the float product of the reference).
vec4 ps_luminance(vec4 v, float l) {
  PS_PRECISE vec3 r = v.rgb * l;
  return vec4(r, v.a);
}
#else
// Real(count) = count / D as a float: one correctly rounded division (the reference divides in
// double and rounds to float, which gives the same float: 53 >= 2 * 24 + 2).
vec4 ps_real(ivec4 k) {
  PS_PRECISE vec4 r = vec4(k) / float(PS_D);
  return r;
}

// TextureSource: the modified half-steps h over 2D, one division (exact operands below 2^24).
vec4 ps_tex_source(ivec4 k, bool invert, bool bias, bool bx2, bool x2, bool negate) {
  PS_PRECISE vec4 r = vec4(ps_source(k, invert, bias, bx2, x2, negate)) / float(2 * PS_D);
  return r;
}

// RealToCount (reference/fixed_point.h): Round(x D) of a float x, exactly. x D needs up to
// 24 + 13 bits, more than a float holds, so x is taken apart into m 2^-k with the 24-bit
// integer mantissa m (found by exact power-of-two scaling), and
//   nearest:  floor((m D + 2^(k-1)) / 2^k),   truncate: floor(m D / 2^k)
// is formed on limbs m = 4096 mh + ml: floor((4096 A + B + 4096 H) / 2^k)
// = floor((A + H + floor(B / 4096)) / 2^(k-12)) with A = mh D, B = ml D, H = 2^(k-13).
// |x| is capped at 64 first: every profile's range is inside [-64, 64] (the engines check), so
// the capped value clips exactly when the true one does. Below 2^-17 the count is 0 (nearest)
// or floor of a tiny value (truncate: -1 for negatives).
int ps_real_to_count(float x) {
  if (x == 0.0) return 0;
  float ax = min(abs(x), 64.0);
  int sign = x < 0.0 ? -1 : 1;
  if (ax < 7.62939453125e-06) {  // 2^-17
#if PS_NEAREST
    return 0;
#else
    return sign < 0 ? -1 : 0;
#endif
  }
  // y = ax 2^k in [2^23, 2^24): every multiplication is by a power of two, so exact.
  float y = ax * 131072.0;  // 2^17
  float p = 131072.0;       // 2^k
  if (y < 256.0) {
    y *= 65536.0;
    p *= 65536.0;
  }
  if (y < 16777216.0 / 256.0) {
    y *= 256.0;
    p *= 256.0;
  }
  if (y < 16777216.0 / 16.0) {
    y *= 16.0;
    p *= 16.0;
  }
  if (y < 16777216.0 / 4.0) {
    y *= 4.0;
    p *= 4.0;
  }
  if (y < 16777216.0 / 2.0) {
    y *= 2.0;
    p *= 2.0;
  }
  int m = int(y);
  int mh = m / 4096;
  int a = sign * mh * PS_D;
  int b = sign * (m - 4096 * mh) * PS_D;
  int d = int(p / 4096.0);  // 2^(k-12) <= 2^29
#if PS_NEAREST
  int h = int(p / 8192.0);  // 2^(k-13)
  return ps_floor_div(a + h + ps_floor_div(b, 4096), d);
#else
  return ps_floor_div(a + ps_floor_div(b, 4096), d);
#endif
}

// StoreReal: quantize, clamp to the range; clipped channels of `mask` add 2 to `flags`.
ivec4 ps_store_real(vec4 x, bvec4 mask, inout ivec4 flags) {
  ivec4 k;
  for (int i = 0; i < 4; ++i) {
    k[i] = ps_real_to_count(x[i]);
  }
  ivec4 clipped;
  k = ps_clamp_range(k, clipped);
  flags += 2 * clipped * ivec4(mask);
  return k;
}

// texbeml: round(count L) in float with the profile's rounding, rgb only (docs/arithmetic.md
// "Values the spec leaves undefined").
ivec4 ps_luminance(ivec4 k, float l) {
  PS_PRECISE vec3 scaled = vec3(k.rgb) * l;
#if PS_NEAREST
  PS_PRECISE vec3 half_up = scaled + 0.5;
  return ivec4(ivec3(floor(half_up)), k.a);
#else
  return ivec4(ivec3(floor(scaled)), k.a);
#endif
}
#endif
