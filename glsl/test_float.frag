// Float-profile probe (src/gl/float_profile_test.cpp), appended to the float prelude: one case
// per pixel, same inputs and control encoding as test_arith.frag (ops 0..10).
uniform sampler2D ps_s0;
uniform sampler2D ps_s1;
uniform sampler2D ps_s2;
uniform sampler2D ps_ctl;

bool ps_test_bit(int bits, int bit) {
  return bits / bit - 2 * (bits / (2 * bit)) == 1;
}

vec4 ps_test_fsource(vec4 x, int bits) {
  return ps_fsource(x, ps_test_bit(bits, 1), ps_test_bit(bits, 2), ps_test_bit(bits, 4),
                    ps_test_bit(bits, 8), ps_test_bit(bits, 16));
}

void main() {
  ivec4 ctl = ivec4(ps_fetch(ps_ctl));
  int shift = ctl.w - 7 * (ctl.w / 7);
  bool sat = ps_test_bit(ctl.w / 7, 1);
  int op = ctl.w / 14;
  float up = shift == 1 ? 2.0 : shift == 2 ? 4.0 : shift == 3 ? 8.0 : 1.0;
  float down = shift == 4 ? 2.0 : shift == 5 ? 4.0 : shift == 6 ? 8.0 : 1.0;

  vec4 s0 = ps_test_fsource(ps_fetch(ps_s0), ctl.x);
  vec4 s1 = ps_test_fsource(ps_fetch(ps_s1), ctl.y);
  vec4 m = ps_fetch(ps_s2);
  vec4 s2 = ps_test_fsource(m, ctl.z);

  vec4 v = ps_fop_mov(s0);
  if (op == 1) v = ps_fop_add(s0, s1);
  if (op == 2) v = ps_fop_sub(s0, s1);
  if (op == 3) v = ps_fop_mul(s0, s1);
  if (op == 4) v = ps_fop_mad(s0, s1, s2);
  if (op == 5) v = ps_fop_lrp(s0, s1, s2);
  if (op == 6) v = ps_fop_dp3(s0, s1);
  if (op == 7) v = ps_fop_dp4(s0, s1);
  if (op == 8) v = ps_fop_cnd(s0, s1, s2);
  if (op == 9) v = ps_fop_cmp(s0, s1, s2);
  if (op == 10) v = ps_fop_bem(s0, s1, m);  // the matrix, unmodified

  ivec4 saturated;
  gl_FragData[0] = ps_fresult(v, up, down, sat, saturated);
  gl_FragData[1] = vec4(saturated);
}
