// Sampling probe (src/gl/sampling_test.cpp), appended to a prelude: one coordinate per pixel,
// sampled from one texture image with the sampler state of the uniforms.
uniform sampler2D ps_image;
uniform sampler2D ps_coord;
uniform vec4 ps_image_state;  // (W, H, wrap, bilinear)
uniform vec4 ps_signed;       // 1 where the channel is signed

void main() {
  vec2 uv = ps_fetch(ps_coord).xy;
  bool wrap = ps_image_state.z > 0.5;
  ivec4 k = ps_image_state.w > 0.5 ? ps_sample_bilinear(ps_image, ps_image_state.xy, uv, wrap)
                                   : ps_sample_nearest(ps_image, ps_image_state.xy, uv, wrap);
  gl_FragData[0] = vec4(k);
  gl_FragData[1] = vec4(ps_texel_to_register(k, greaterThan(ps_signed, vec4(0.5))));
}
