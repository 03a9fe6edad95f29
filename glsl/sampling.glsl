// Texture sampling exactly as src/reference/sampling.h states it (docs/arithmetic.md "Inputs"):
// every step an integer operation or one float operation, so that the GL engines and the
// reference agree bit for bit. 2D images, volumes and cube maps (ps_sample at the end).
//
// A texture image is an RGBA32F texture holding the raw 8-bit channel values (0..255, signed
// channels as -128..127; V8U8's b and a as 255), nearest filtered; `size` is (W, H). Texel rows
// run from the top row (v = 0) down, and image row 0 is texture row 0 (src/gl/texture.h).

// One texel by integer index, fetched at its centre.
ivec4 ps_texel8(sampler2D image, vec2 size, int x, int y) {
  return ivec4(texture2D(image, (vec2(float(x), float(y)) + 0.5) / size));
}

// WRAP: index mod N (non-negative). CLAMP: index clamped to [0, N - 1] (GL CLAMP_TO_EDGE).
// The modulo avoids an integer division by the (uniform, not constant) size: vector integer
// division by a variable is scalarized on llvmpipe. Two float estimates of i / n, each followed
// by an exact integer remainder, leave r within one n of [0, n) for |i| <= 2^30 and n <= 2^14
// (the first estimate is off by at most |i| 2^-23 / n + 1, the second by 1); the last two
// corrections are exact integer steps.
int ps_wrap_index(int i, int n, bool wrap) {
  if (wrap) {
    int r = i - n * int(floor(float(i) / float(n)));
    r -= n * int(floor(float(r) / float(n)));
    if (r < 0) r += n;
    if (r >= n) r -= n;
    return r;
  }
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
  PS_PRECISE float fx = uv.x * size.x - 0.5;
  PS_PRECISE float fy = uv.y * size.y - 0.5;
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

// ---- Every texture type (the engines' texture stages). An image is uploaded as one 2D
// texture of W x (H * D * faces) texels, rows of slice z of face f starting at row
// (f * D + z) * H, the order of common/inputs.h Texture::texels. `size` is (W, H, D, faces);
// `mode` is (wrap, bilinear, type, 0) with type 0 = 2D, 1 = cube, 2 = volume.

// floor() to an int that stays defined for huge coordinates (sampling.cpp SafeFloor).
int ps_safe_floor(float x) {
  return int(floor(clamp(x, -1073741824.0, 1073741824.0)));
}

ivec4 ps_texel_at(sampler2D image, vec4 size, int face, int x, int y, int z) {
  float row = float(y) + size.y * (float(face) * size.z + float(z));
  return ivec4(texture2D(image, (vec2(float(x), row) + 0.5) / vec2(size.x, size.y * size.z * size.w)));
}

// Cube-map face and face coordinates (sampling.h CubeFace: GL 2.1 table 3.19, ties to x then y,
// the zero vector samples +X at (0.5, 0.5)).
int ps_cube_face(vec3 d, out float s, out float t) {
  float ax = abs(d.x);
  float ay = abs(d.y);
  float az = abs(d.z);
  int face = 0;
  float sc = 0.0;
  float tc = 0.0;
  float ma = 0.0;
  if (ax >= ay && ax >= az) {
    face = d.x >= 0.0 ? 0 : 1;
    sc = d.x >= 0.0 ? -d.z : d.z;
    tc = -d.y;
    ma = ax;
  } else if (ay >= az) {
    face = d.y >= 0.0 ? 2 : 3;
    sc = d.x;
    tc = d.y >= 0.0 ? d.z : -d.z;
    ma = ay;
  } else {
    face = d.z >= 0.0 ? 4 : 5;
    sc = d.z >= 0.0 ? d.x : -d.x;
    tc = -d.y;
    ma = az;
  }
  if (ma == 0.0) {
    s = 0.5;
    t = 0.5;
    return 0;
  }
  PS_PRECISE float s_ = (sc / ma + 1.0) / 2.0;
  PS_PRECISE float t_ = (tc / ma + 1.0) / 2.0;
  s = s_;
  t = t_;
  return face;
}

// The bilinear sum of one slice: weights (256 - f8, f8) per axis, |sum| < 2^24.
ivec4 ps_slice_sum(sampler2D image, vec4 size, int face, ivec2 x, ivec2 y, ivec2 f8, int z) {
  ivec4 top = (256 - f8.x) * ps_texel_at(image, size, face, x.x, y.x, z) +
              f8.x * ps_texel_at(image, size, face, x.y, y.x, z);
  ivec4 bottom = (256 - f8.x) * ps_texel_at(image, size, face, x.x, y.y, z) +
                 f8.x * ps_texel_at(image, size, face, x.y, y.y, z);
  return (256 - f8.y) * top + f8.y * bottom;
}

// The filtered 8-bit texel at `coord` (sampling.h Sample).
ivec4 ps_sample(sampler2D image, vec4 size, vec4 mode, vec3 coord) {
  bool wrap = mode.x > 0.5;
  bool linear = mode.y > 0.5;
  int type = int(mode.z + 0.5);
  int face = 0;
  vec3 uvw = vec3(coord.xy, 0.0);
  if (type == 1) {
    float s;
    float t;
    face = ps_cube_face(coord, s, t);
    uvw.xy = vec2(s, t);
    wrap = false;  // within a face the sampler clamps to the edge
  }
  if (type == 2) uvw.z = coord.z;
  ivec3 n = ivec3(size.xyz + 0.5);
  if (!linear) {
    int x = ps_wrap_index(ps_safe_floor(uvw.x * size.x), n.x, wrap);
    int y = ps_wrap_index(ps_safe_floor(uvw.y * size.y), n.y, wrap);
    int z = type == 2 ? ps_wrap_index(ps_safe_floor(uvw.z * size.z), n.z, wrap) : 0;
    return ps_texel_at(image, size, face, x, y, z);
  }
  PS_PRECISE vec3 f = uvw * size.xyz - 0.5;
  ivec3 i = ivec3(ps_safe_floor(f.x), ps_safe_floor(f.y), ps_safe_floor(f.z));
  ivec3 f8;
  for (int a = 0; a < 3; ++a) {
    PS_PRECISE float frac = (f[a] - float(i[a])) * 256.0;
    int k = ps_safe_floor(frac);
    f8[a] = k < 0 ? 0 : (k > 255 ? 255 : k);
  }
  ivec2 x = ivec2(ps_wrap_index(i.x, n.x, wrap), ps_wrap_index(i.x + 1, n.x, wrap));
  ivec2 y = ivec2(ps_wrap_index(i.y, n.y, wrap), ps_wrap_index(i.y + 1, n.y, wrap));
  if (type != 2) {
    return ps_floor_div(ps_slice_sum(image, size, face, x, y, f8.xy, 0) + 32768, 65536);
  }
  // Trilinear: sum = (256 - fz) A + fz B with |A|, |B| < 2^24 reaches 2^32, so it is split
  // as 256 hi + lo and floor((sum + 2^23) / 2^24) = floor((hi + floor((lo + 2^23) / 256)) / 2^16).
  ivec4 a = ps_slice_sum(image, size, face, x, y, f8.xy, ps_wrap_index(i.z, n.z, wrap));
  ivec4 b = ps_slice_sum(image, size, face, x, y, f8.xy, ps_wrap_index(i.z + 1, n.z, wrap));
  ivec4 ah = ps_floor_div(a, 256);
  ivec4 bh = ps_floor_div(b, 256);
  ivec4 hi = (256 - f8.z) * ah + f8.z * bh;
  ivec4 lo = (256 - f8.z) * (a - 256 * ah) + f8.z * (b - 256 * bh);
  return ps_floor_div(hi + ps_floor_div(lo + 8388608, 256), 65536);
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
// Both scales are divided by as constants and the result selected: a division by a value
// chosen at run time is scalarized on llvmpipe.
ivec4 ps_texel_to_register(ivec4 k, bvec4 is_signed) {
  ivec4 kd = k * PS_D;
#if PS_NEAREST
  ivec4 as_signed = ps_floor_div(2 * kd + 128, 256);
  ivec4 as_unsigned = ps_floor_div(2 * kd + 255, 510);
#else
  ivec4 as_signed = ps_floor_div(kd, 128);
  ivec4 as_unsigned = ps_floor_div(kd, 255);
#endif
  return ps_select(is_signed, as_signed, as_unsigned);
}
#endif
