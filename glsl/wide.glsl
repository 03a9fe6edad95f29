// Wide numerators for the quantized profiles (docs/arithmetic.md step 4), on int.glsl.
//
// Profile constants, #defined by the prelude (src/gl/glsl_library.cpp):
//   PS_D          grid denominator D > 0 (a count k means k / D)
//   PS_RANGE_MIN  PS_RANGE_MAX   register range, inclusive, in counts
//   PS_NEAREST    1: round to nearest, ties toward +infinity; 0: truncate toward -infinity
//   PS_NV_CLAMPS  1: unsigned input mappings clamp first (NVRC Table 4)

// W = 2D, the denominator of a half-step h (docs/arithmetic.md step 3) and the limb base of
// ps_wide below.
const int ps_W = 2 * PS_D;

// A numerator over 4D^2 = W^2, written in base W: N = a W^2 + b W + c.
//
// docs/arithmetic.md step 4 computes N exactly in int64. Here N itself does not fit 32 bits
// (r200, D = 4096: |h| < 2^18, a dp4 of products reaches 2^38, _x8 makes it 2^41), but its
// limbs do: splitting every factor as h = q W + r with 0 <= r < W keeps |a| < 2^13,
// |b| < 2^22 and 0 <= c < 4 W^2 = 2^28 for D <= 4096 (GlArithmeticExact in
// src/gl/glsl_library.h checks a profile's bounds). Normalizing carries c into b and b into a
// so that 0 <= b, c < W, which round.glsl's exact division relies on.
struct ps_wide {
  ivec4 a;
  ivec4 b;
  ivec4 c;
};

ps_wide ps_wide_normalize(ps_wide n) {
  ivec4 carry = ps_floor_div(n.c, ps_W);
  n.c -= carry * ps_W;
  n.b += carry;
  carry = ps_floor_div(n.b, ps_W);
  n.b -= carry * ps_W;
  n.a += carry;
  return n;
}

ps_wide ps_wide_add(ps_wide x, ps_wide y) {
  return ps_wide(x.a + y.a, x.b + y.b, x.c + y.c);
}

// N = W h: a numerator over Q = 2D lifted onto Q = 4D^2 (the rounding of step 6 is unchanged
// when N and Q are scaled alike).
ps_wide ps_wide_from_half(ivec4 h) {
  ivec4 q = ps_floor_div(h, ps_W);
  return ps_wide(q, h - q * ps_W, ivec4(0));
}

// N = x y, exactly: (qx W + rx)(qy W + ry) = qx qy W^2 + (qx ry + rx qy) W + rx ry.
ps_wide ps_wide_mul(ivec4 x, ivec4 y) {
  ivec4 qx = ps_floor_div(x, ps_W);
  ivec4 qy = ps_floor_div(y, ps_W);
  ivec4 rx = x - qx * ps_W;
  ivec4 ry = y - qy * ps_W;
  return ps_wide(qx * qy, qx * ry + rx * qy, rx * ry);
}

// The scalar sum over rgb / rgba, copied to every component (dp3 / dp4).
ps_wide ps_wide_sum3(ps_wide n) {
  return ps_wide(ivec4(n.a.x + n.a.y + n.a.z), ivec4(n.b.x + n.b.y + n.b.z),
                 ivec4(n.c.x + n.c.y + n.c.z));
}

ps_wide ps_wide_sum4(ps_wide n) {
  return ps_wide(ivec4(n.a.x + n.a.y + n.a.z + n.a.w), ivec4(n.b.x + n.b.y + n.b.z + n.b.w),
                 ivec4(n.c.x + n.c.y + n.c.z + n.c.w));
}
