#include "reference/sampling.h"

#include <algorithm>
#include <cmath>

namespace ps1x::ref {

namespace {

// floor() to an int that stays defined for huge or NaN coordinates (NaN samples index 0).
int SafeFloor(float x) {
  if (!(x == x)) return 0;
  const float kLimit = 1073741824.0f;  // 2^30
  return static_cast<int>(std::floor(std::clamp(x, -kLimit, kLimit)));
}

int ApplyWrap(int i, int n, Wrap wrap) {
  switch (wrap) {
    case Wrap::kWrap: {
      int r = i % n;
      return r < 0 ? r + n : r;
    }
    case Wrap::kClamp: return std::clamp(i, 0, n - 1);
  }
  return 0;
}

// Per-format channel signedness (common/inputs.h TexelFormat).
std::array<bool, 4> SignedChannels(TexelFormat format) {
  switch (format) {
    case TexelFormat::kRgba8: return {false, false, false, false};
    case TexelFormat::kV8U8: return {true, true, false, false};
    case TexelFormat::kQ8W8V8U8: return {true, true, true, true};
  }
  return {};
}

// One stored texel as channel values; V8U8 has no b/a data: they read as 1.0 (255).
std::array<int, 4> Fetch(const Texture& tex, int face, int x, int y, int z) {
  size_t texel =
      ((static_cast<size_t>(face) * static_cast<size_t>(tex.depth) + static_cast<size_t>(z)) *
           static_cast<size_t>(tex.height) +
       static_cast<size_t>(y)) *
          static_cast<size_t>(tex.width) +
      static_cast<size_t>(x);
  std::array<int, 4> k{};
  std::array<bool, 4> is_signed = SignedChannels(tex.format);
  for (int c = 0; c < 4; ++c) {
    uint8_t byte = tex.texels[4 * texel + static_cast<size_t>(c)];
    k[c] = is_signed[c] ? static_cast<int>(static_cast<int8_t>(byte)) : static_cast<int>(byte);
  }
  if (tex.format == TexelFormat::kV8U8) k[2] = k[3] = 255;
  return k;
}

}  // namespace

int CubeFace(const glm::vec3& dir, float* s, float* t) {
  float ax = std::fabs(dir.x), ay = std::fabs(dir.y), az = std::fabs(dir.z);
  int face = 0;
  float sc = 0, tc = 0, ma = 0;
  if (ax >= ay && ax >= az) {
    face = dir.x >= 0 ? 0 : 1;
    sc = dir.x >= 0 ? -dir.z : dir.z;
    tc = -dir.y;
    ma = ax;
  } else if (ay >= az) {
    face = dir.y >= 0 ? 2 : 3;
    sc = dir.x;
    tc = dir.y >= 0 ? dir.z : -dir.z;
    ma = ay;
  } else {
    face = dir.z >= 0 ? 4 : 5;
    sc = dir.z >= 0 ? dir.x : -dir.x;
    tc = -dir.y;
    ma = az;
  }
  if (ma == 0.0f) {  // the zero vector: documented choice, face +X centre
    *s = *t = 0.5f;
    return 0;
  }
  *s = (sc / ma + 1.0f) / 2.0f;
  *t = (tc / ma + 1.0f) / 2.0f;
  return face;
}

bool Sampleable(const StageBinding& stage) {
  const Texture& tex = stage.texture;
  const size_t faces = tex.type == TextureType::kCube ? 6 : 1;
  const size_t depth =
      tex.type == TextureType::kVolume ? static_cast<size_t>(std::max(tex.depth, 0)) : 1;
  return stage.bound && tex.width > 0 && tex.height > 0 && depth > 0 &&
         tex.texels.size() >=
             4 * faces * depth * static_cast<size_t>(tex.width) * static_cast<size_t>(tex.height);
}

Texel8 Sample(const StageBinding& stage, const glm::vec3& coord, SampleInfo* info) {
  Texel8 out;  // opaque black, unsigned (docs/hardware.md 2.4)
  const Texture& tex = stage.texture;
  if (!Sampleable(stage)) return out;
  out.is_signed = SignedChannels(tex.format);
  if (tex.format == TexelFormat::kV8U8) out.is_signed[2] = out.is_signed[3] = false;

  int face = 0;
  int axes = 2;
  std::array<float, 3> uvw{coord.x, coord.y, 0.0f};
  std::array<int, 3> size{tex.width, tex.height, 1};
  Wrap wrap = stage.sampler.wrap;
  switch (tex.type) {
    case TextureType::k2D: break;
    case TextureType::kVolume:
      axes = 3;
      uvw[2] = coord.z;
      size[2] = tex.depth;
      break;
    case TextureType::kCube:
      face = CubeFace(coord, &uvw[0], &uvw[1]);
      wrap = Wrap::kClamp;
      break;
  }

  std::array<int, 3> base{};
  std::array<int, 3> frac{};
  bool linear = stage.sampler.filter == Filter::kLinear;
  for (int a = 0; a < axes; ++a) {
    float n = static_cast<float>(size[a]);
    if (linear) {
      float x = uvw[a] * n - 0.5f;
      int i = SafeFloor(x);
      base[a] = i;
      frac[a] = std::clamp(SafeFloor((x - static_cast<float>(i)) * 256.0f), 0, 255);
    } else {
      base[a] = SafeFloor(uvw[a] * n);
    }
  }
  if (info) *info = {face, base, frac};

  if (!linear) {
    out.k = Fetch(tex, face, ApplyWrap(base[0], size[0], wrap), ApplyWrap(base[1], size[1], wrap),
                  ApplyWrap(base[2], size[2], wrap));
    return out;
  }
  // Corners of the 2x2 (x2) footprint; weight = product over axes of (256 - f) or f.
  std::array<int64_t, 4> sum{};
  int corners = 1 << axes;
  for (int corner = 0; corner < corners; ++corner) {
    std::array<int, 3> idx{0, 0, 0};
    int64_t weight = 1;
    for (int a = 0; a < axes; ++a) {
      bool upper = (corner >> a) & 1;
      idx[a] = ApplyWrap(base[a] + (upper ? 1 : 0), size[a], wrap);
      weight *= upper ? frac[a] : 256 - frac[a];
    }
    if (weight == 0) continue;
    std::array<int, 4> k = Fetch(tex, face, idx[0], idx[1], idx[2]);
    for (int c = 0; c < 4; ++c) sum[c] += weight * k[c];
  }
  int64_t total = int64_t{1} << (8 * axes);
  for (int c = 0; c < 4; ++c) out.k[c] = static_cast<int>(FloorDiv(sum[c] + total / 2, total));
  return out;
}

Vec4d TexelToRegister(const Texel8& texel, const Profile& profile) {
  Vec4d v{};
  for (int c = 0; c < 4; ++c) v[c] = TexelValue(texel.k[c], texel.is_signed[c], profile);
  return v;
}

}  // namespace ps1x::ref
