// The `float` profile (docs/arithmetic.md "Float profile", grid_denominator 0): the same order
// of operations on real values in 32-bit float: modifiers as written in docs/hardware.md 6.3
// (no NV clamps), the operation (4), the shift, _sat (6.2); no rounding and no range clamp.
// The write mask is ps_write_mask(vec4, vec4, bvec4) of result.glsl.
//
// Caution (docs/design.md pitfall 3): a compiler may contract a * b + c into a fused multiply-add
// or reorder sums, so this profile is bit-identical between engines only where the compiled
// code agrees; the quantized profiles are immune.

// PS_PRECISE (glsl_library.cpp) on every local keeps each step one rounded float operation.
// Every step's result goes through ps_ftz: a denormal becomes a zero of its sign, as
// ref::FlushDenormal does (docs/arithmetic.md "Float profile"), whether or not this GPU flushes.

// Per component c ? x : y, selected (a blend s2 + (s1 - s2) c would round).
vec4 ps_fselect(bvec4 c, vec4 x, vec4 y) {
  vec4 r = y;
  for (int i = 0; i < 4; ++i) {
    if (c[i]) r[i] = x[i];
  }
  return r;
}

// 1.1754943508222875e-38 = 2^-126, the smallest normal float. A zero (of either sign) stays
// as it is; a denormal becomes -0.0 or 0.0 by its sign (x * 0.0 would be folded to 0.0).
vec4 ps_ftz(vec4 x) {
  vec4 r = x;
  for (int i = 0; i < 4; ++i) {
    if (abs(x[i]) < 1.1754943508222875e-38 && x[i] != 0.0) r[i] = x[i] < 0.0 ? -0.0 : 0.0;
  }
  return r;
}
float ps_ftz(float x) {
  return ps_ftz(vec4(x)).x;
}

// Source modifiers: operands are never denormal and 1 - x, x - 0.5 and the powers of two
// cannot make one from a normal float, so no flush here (as ref::ApplySourceModifiersFloat).
vec4 ps_fsource(vec4 x, bool invert, bool bias, bool bx2, bool x2, bool negate) {
  PS_PRECISE vec4 y = x;
  if (invert) y = 1.0 - y;
  if (bias) y = y - 0.5;
  if (bx2) y = 2.0 * (y - 0.5);
  if (x2) y = 2.0 * y;
  if (negate) y = -y;
  return y;
}

vec4 ps_fop_mov(vec4 s0) { return s0; }
vec4 ps_fop_add(vec4 s0, vec4 s1) {
  PS_PRECISE vec4 r = s0 + s1;
  return ps_ftz(r);
}
vec4 ps_fop_sub(vec4 s0, vec4 s1) {
  PS_PRECISE vec4 r = s0 - s1;
  return ps_ftz(r);
}
vec4 ps_fop_mul(vec4 s0, vec4 s1) {
  PS_PRECISE vec4 r = s0 * s1;
  return ps_ftz(r);
}
vec4 ps_fop_mad(vec4 s0, vec4 s1, vec4 s2) {
  return ps_fop_add(ps_fop_mul(s0, s1), s2);
}
vec4 ps_fop_lrp(vec4 s0, vec4 s1, vec4 s2) {
  return ps_fop_add(ps_fop_mul(s0, s1), ps_fop_mul(ps_fop_sub(vec4(1.0), s0), s2));
}
// Summed left to right like src/reference/arith.cpp, not with dot() (whose order is the
// compiler's).
vec4 ps_fop_dp3(vec4 s0, vec4 s1) {
  vec4 p = ps_fop_mul(s0, s1);
  return ps_fop_add(ps_fop_add(p.rrrr, p.gggg), p.bbbb);
}
vec4 ps_fop_dp4(vec4 s0, vec4 s1) {
  vec4 p = ps_fop_mul(s0, s1);
  return ps_fop_add(ps_fop_add(ps_fop_add(p.rrrr, p.gggg), p.bbbb), p.aaaa);
}

vec4 ps_fop_cnd(vec4 s0, vec4 s1, vec4 s2) {
  return ps_fselect(greaterThan(s0, vec4(0.5)), s1, s2);
}

vec4 ps_fop_cmp(vec4 s0, vec4 s1, vec4 s2) {
  return ps_fselect(greaterThanEqual(s0, vec4(0.0)), s1, s2);
}

// m = (M00, M01, M10, M11) as reals.
vec4 ps_fop_bem(vec4 s0, vec4 s1, vec4 m) {
  vec4 rg = ps_fop_add(ps_fop_add(s0, ps_fop_mul(m.xyxy, s1.rrrr)), ps_fop_mul(m.zwzw, s1.gggg));
  return vec4(rg.rg, s0.b, s0.a);
}

// Shift (multiply by up = 1, 2, 4, 8, divide by down = 1, 2, 4, 8: exact powers of two), then
// _sat to [0, 1].
vec4 ps_fresult(vec4 x, float up, float down, bool sat, out ivec4 saturated) {
  PS_PRECISE vec4 y = x * up / down;
  x = ps_ftz(y);
  // std::clamp of the reference: x < 0 gives 0, x > 1 gives 1, else x itself, so -0.0 stays
  // -0.0 (GLSL clamp() may return +0.0 there).
  vec4 clamped = ps_fselect(lessThan(x, vec4(0.0)), vec4(0.0),
                            ps_fselect(greaterThan(x, vec4(1.0)), vec4(1.0), x));
  saturated = sat ? ivec4(notEqual(clamped, x)) : ivec4(0);
  return sat ? clamped : x;
}
