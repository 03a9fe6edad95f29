// Register fetch (docs/design.md decision 2). Register textures are RGBA32F with nearest filtering,
// the same size as the target: the fragment at pixel (x, y) reads texel (x, y) at its centre,
// ((x + 0.5) / W, (y + 0.5) / H), and gets the stored float bit for bit.
uniform vec2 ps_target_size;  // set by the pass runner

vec4 ps_fetch(sampler2D s) {
  return texture2D(s, gl_FragCoord.xy / ps_target_size);
}

// A register of a quantized profile holds integer counts; the conversion is exact below 2^24.
ivec4 ps_fetch_counts(sampler2D s) {
  return ivec4(ps_fetch(s));
}
