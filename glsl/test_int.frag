// Integer exactness probe (src/gl/int_exactness_test.cpp): GLSL 1.20 only promises 16-bit
// ints; glsl/int.glsl needs two's-complement 32-bit ones. Each pixel computes, in int,
// p = a b + c and q = p / d (a, b, c, d exact floats below 2^24) and returns them as 16-bit
// halves, so that any rounding of a float-emulated int past 2^24 shows.
uniform sampler2D ps_in;

void main() {
  ivec4 v = ps_fetch_counts(ps_in);
  int p = v.x * v.y + v.z;
  int q = p / v.w;
  int p_hi = p / 65536;
  int q_hi = q / 65536;
  gl_FragData[0] = vec4(float(p_hi), float(p - 65536 * p_hi), float(q_hi), float(q - 65536 * q_hi));
}
