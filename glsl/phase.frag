// ps.1.4 `phase` (docs/hardware.md 2.5, docs/arithmetic.md "Values the spec leaves undefined"):
// the multipass engine copies each r# it holds with the alpha set to 0. Appended to a prelude.
uniform sampler2D ps_src;

void main() {
  vec4 v = ps_fetch(ps_src);
  gl_FragData[0] = vec4(v.rgb, 0.0);
}
