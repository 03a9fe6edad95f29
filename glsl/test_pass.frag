// Pass-runner probe (src/gl/pass_test.cpp), appended to a prelude: a copy of one register
// texture, a uniform written unclamped, and each pixel's own position.
uniform sampler2D ps_in;
uniform vec4 ps_value;

void main() {
  gl_FragData[0] = ps_fetch(ps_in);
  gl_FragData[1] = ps_value;
  gl_FragData[2] = vec4(gl_FragCoord.xy - 0.5, 0.0, 1.0);
}
