// 2D texture sampling exactly as src/reference/sampling.h states it (docs/arithmetic.md
// "Inputs"): every step an integer operation or one float operation, so that the GL engines and
// the reference agree bit for bit. Volumes and cube maps are not here yet.
//
// A texture image is an RGBA32F texture holding the raw 8-bit channel values (0..255, signed
// channels as -128..127; V8U8's b and a as 255), nearest filtered; `size` is (W, H). Texel rows
// run from the top row (v = 0) down, and image row 0 is texture row 0 (src/gl/texture.h).

// One texel by integer index, fetched at its centre.
ivec4 ps_texel8(sampler2D image, vec2 size, int x, int y) {
  return ivec4(texture2D(image, (vec2(float(x), float(y)) + 0.5) / size));
}

// WRAP: index mod N (non-negative). CLAMP: index clamped to [0, N - 1] (GL CLAMP_TO_EDGE).
int ps_wrap_index(int i, int n, bool wrap) {
  if (wrap) return i - n * ps_floor_div(i, n);
  return i < 0 ? 0 : (i > n - 1 ? n - 1 : i);
}

// NEAREST, per axis: i = floor(u N) (float product, then floor), then the wrap rule.
ivec4 ps_sample_nearest(sampler2D image, vec2 size, vec2 uv, bool wrap) {
  ivec2 n = ivec2(size);
  int x = ps_wrap_index(int(floor(uv.x * size.x)), n.x, wrap);
  int y = ps_wrap_index(int(floor(uv.y * size.y)), n.y, wrap);
  return ps_texel8(image, size, x, y);
}

// BILINEAR, per axis: x = u N - 0.5 (float), i = floor(x), f8 = floor((x - i) 256) (exact: x - i
// is exact and the product a power of two), weights 256 - f8 for texel i and f8 for i + 1. The
// sum of weights k over both axes (weights summing to 65536) rounds to the nearest 8-bit value,
// ties up: floor((sum + 32768) / 65536).
ivec4 ps_sample_bilinear(sampler2D image, vec2 size, vec2 uv, bool wrap) {
  ivec2 n = ivec2(size);
  float fx = uv.x * size.x - 0.5;
  float fy = uv.y * size.y - 0.5;
  float ix = floor(fx);
  float iy = floor(fy);
  int f8x = int(floor((fx - ix) * 256.0));
  int f8y = int(floor((fy - iy) * 256.0));
  int x0 = ps_wrap_index(int(ix), n.x, wrap);
  int x1 = ps_wrap_index(int(ix) + 1, n.x, wrap);
  int y0 = ps_wrap_index(int(iy), n.y, wrap);
  int y1 = ps_wrap_index(int(iy) + 1, n.y, wrap);
  ivec4 top = (256 - f8x) * ps_texel8(image, size, x0, y0) + f8x * ps_texel8(image, size, x1, y0);
  ivec4 bottom =
      (256 - f8x) * ps_texel8(image, size, x0, y1) + f8x * ps_texel8(image, size, x1, y1);
  ivec4 sum = (256 - f8y) * top + f8y * bottom;
  return ps_floor_div(sum + 32768, 65536);
}

// The filtered 8-bit texel as register values (reference fixed_point.h TexelValue):
// unsigned k -> Round(k D / 255), signed s -> Round(s D / 128), with the profile's rounding;
// under `float`, k / 255.0 and s / 128.0.
#ifdef PS_FLOAT
vec4 ps_texel_to_register(ivec4 k, bvec4 is_signed) {
  vec4 scale = vec4(255.0);
  for (int i = 0; i < 4; ++i) {
    if (is_signed[i]) scale[i] = 128.0;
  }
  return vec4(k) / scale;
}
#else
ivec4 ps_texel_to_register(ivec4 k, bvec4 is_signed) {
  ivec4 full = ps_select(is_signed, ivec4(128), ivec4(255));
  ivec4 kd = k * PS_D;
  ivec4 r;
  for (int i = 0; i < 4; ++i) {
#if PS_NEAREST
    r[i] = ps_floor_div(2 * kd[i] + full[i], 2 * full[i]);
#else
    r[i] = ps_floor_div(kd[i], full[i]);
#endif
  }
  return r;
}
#endif
