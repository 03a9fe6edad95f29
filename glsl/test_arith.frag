// Differential-test harness for the quantized helpers (src/gl/arith_test.cpp): one case per
// pixel, every operation and modifier chosen per pixel from the inputs, so that one pass checks
// thousands of combinations against the test's int64 statement of docs/arithmetic.md.
// Appended to FragmentPrelude(profile).
//
// ps_k0..ps_k2  source counts (after any selector)
// ps_ctl        x, y, z: source modifier bits of s0..s2 (1 invert, 2 bias, 4 bx2, 8 x2,
//               16 negate); w: shift + 7 sat + 14 op, shift 0..6 = none x2 x4 x8 d2 d4 d8,
//               op 0..10 = mov add sub mul mad lrp dp3 dp4 cnd cmp bem, 11 = the modified
//               half-steps of s0 themselves
// gl_FragData   0: the result after _sat and the range clamp; 1: saturated + 2 clipped;
//               2, 3: the rounded count before _sat as hi 4096 + lo (exact past 2^24)
uniform sampler2D ps_k0;
uniform sampler2D ps_k1;
uniform sampler2D ps_k2;
uniform sampler2D ps_ctl;

bool ps_test_bit(int bits, int bit) {
  return bits / bit - 2 * (bits / (2 * bit)) == 1;
}

ivec4 ps_test_source(ivec4 k, int bits) {
  return ps_source(k, ps_test_bit(bits, 1), ps_test_bit(bits, 2), ps_test_bit(bits, 4),
                   ps_test_bit(bits, 8), ps_test_bit(bits, 16));
}

void main() {
  ivec4 ctl = ps_fetch_counts(ps_ctl);
  int shift = ctl.w - 7 * (ctl.w / 7);
  bool sat = ps_test_bit(ctl.w / 7, 1);
  int op = ctl.w / 14;
  // ops 12.. are ops 0.. through the narrow forms (ps_nop_*, ps_nround); bem has none.
  bool narrow = op >= 12;
  if (narrow) op -= 12;
  int up = shift == 1 ? 2 : shift == 2 ? 4 : shift == 3 ? 8 : 1;
  int down = shift == 4 ? 2 : shift == 5 ? 4 : shift == 6 ? 8 : 1;

  ivec4 h0 = ps_test_source(ps_fetch_counts(ps_k0), ctl.x);
  ivec4 h1 = ps_test_source(ps_fetch_counts(ps_k1), ctl.y);
  ivec4 k2 = ps_fetch_counts(ps_k2);
  ivec4 h2 = ps_test_source(k2, ctl.z);

  ps_wide n = ps_op_mov(h0);
  if (op == 1) n = ps_op_add(h0, h1);
  if (op == 2) n = ps_op_sub(h0, h1);
  if (op == 3) n = ps_op_mul(h0, h1);
  if (op == 4) n = ps_op_mad(h0, h1, h2);
  if (op == 5) n = ps_op_lrp(h0, h1, h2);
  if (op == 6) n = ps_op_dp3(h0, h1);
  if (op == 7) n = ps_op_dp4(h0, h1);
  if (op == 8) n = ps_op_cnd(h0, h1, h2);
  if (op == 9) n = ps_op_cmp(h0, h1, h2);
  if (op == 10) n = ps_op_bem(h0, h1, k2);  // k2 holds the matrix counts, unmodified

  ivec4 nn = ps_nop_mov(h0);
  if (op == 1) nn = ps_nop_add(h0, h1);
  if (op == 2) nn = ps_nop_sub(h0, h1);
  if (op == 3) nn = ps_nop_mul(h0, h1);
  if (op == 4) nn = ps_nop_mad(h0, h1, h2);
  if (op == 5) nn = ps_nop_lrp(h0, h1, h2);
  if (op == 6) nn = ps_nop_dp3(h0, h1);
  if (op == 7) nn = ps_nop_dp4(h0, h1);
  if (op == 8) nn = ps_nop_cnd(h0, h1, h2);
  if (op == 9) nn = ps_nop_cmp(h0, h1, h2);

  ivec4 k = op == 11 ? h0 : (narrow && op < 10 ? ps_nround(nn, up, down) : ps_round(n, up, down));
  ivec4 saturated;
  ivec4 clipped;
  ivec4 result = ps_clamp_range(ps_saturate(k, sat, saturated), clipped);
  ivec4 hi = ps_floor_div(k, 4096);
  gl_FragData[0] = vec4(result);
  gl_FragData[1] = vec4(saturated + 2 * clipped);
  gl_FragData[2] = vec4(hi);
  gl_FragData[3] = vec4(k - 4096 * hi);
}
