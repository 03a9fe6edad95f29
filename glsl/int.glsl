// Exact integer tools for the quantized helpers (docs/arithmetic.md, docs/design.md decision 2).
//
// A register count is an integer held in a float texel; inside a shader it is an `int`.
// GLSL 1.20 only promises 16-bit ints, but every GL stack ps1x runs on (Mesa with native
// integers, GPU drivers) has two's-complement 32-bit ints; src/gl/int_exactness_test.cpp proves
// it on the running stack with products and quotients past 2^24, where a float-emulated int
// would round. GLSL 1.20 has no integer min/max/mix/%, so the few needed are written here.

// floor(n / d) for d > 0 and any sign of n, exactly, by integer division. GLSL 1.20 leaves the
// rounding of a negative quotient open, so the quotient is corrected by comparing q d with n.
// llvmpipe scalarizes a vector integer division (one hardware divide per pixel and component),
// so the vector form below divides by multiplying with a reciprocal instead; this one stays for
// divisors known only at run time and for quotients that may reach 2^20 (round.glsl ps_round).
int ps_floor_div(int n, int d) {
  int q = n / d;
  if (q * d > n) q -= 1;
  if ((q + 1) * d <= n) q += 1;
  return q;
}

ivec4 ps_floor_div_exact(ivec4 n, int d) {
  ivec4 q = n / d;
  q -= ivec4(greaterThan(q * d, n));
  q += ivec4(lessThanEqual((q + 1) * d, n));
  return q;
}

// floor(n / d) for d > 0, exactly, where |n / d| < 2^20 and |n| + 2d < 2^31 (every caller
// states its bound). The generated stages pass a constant d, so 1.0 / float(d) is folded to the
// float nearest 1/d. The float estimate n (1/d) then carries three roundings (n to float, 1/d,
// the product), each at most 2^-24 relative (a GPU's division a few ulps more), so it is within
// |n / d| 2^-22 < 1/4 of n / d and its floor is the exact quotient or one off either way; the
// integer comparisons of q d with n (exact: |q d| <= |n| + d) correct that one step.
ivec4 ps_floor_div(ivec4 n, int d) {
  ivec4 q = ivec4(floor(vec4(n) * (1.0 / float(d))));
  q -= ivec4(greaterThan(q * d, n));
  q += ivec4(lessThanEqual((q + 1) * d, n));
  return q;
}

// Per component: c ? x : y. Operands stay below 2^20 in magnitude, so (x - y) is exact.
ivec4 ps_select(bvec4 c, ivec4 x, ivec4 y) {
  return y + (x - y) * ivec4(c);
}

ivec4 ps_imax(ivec4 x, ivec4 y) {
  return ps_select(greaterThan(x, y), x, y);
}

ivec4 ps_imin(ivec4 x, ivec4 y) {
  return ps_select(lessThan(x, y), x, y);
}
