#include "scene/maps.h"

#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>

namespace ps1x::scene {

namespace {
constexpr double kTwoPi = 6.283185307179586;

float Coord(int i, int size) {
  return (static_cast<float>(i) + 0.5f) / static_cast<float>(size);
}
}  // namespace

float Hash01(int x, int y, unsigned seed) {
  // A 32-bit integer mix (lowbias32-style); only its determinism matters here.
  uint32_t h = static_cast<uint32_t>(x) * 0x8da6b343u ^ static_cast<uint32_t>(y) * 0xd8163841u ^
               seed * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return static_cast<float>(h >> 8) / 16777216.0f;
}

Plane<glm::vec3> NormalMap(const TextureSpec& spec) {
  Plane<glm::vec3> p;
  p.size = spec.kind == TextureSpec::Kind::kNone ? 1 : spec.size;
  p.values.assign(static_cast<size_t>(p.size * p.size), glm::vec3(0, 0, 1));
  if (spec.kind != TextureSpec::Kind::kWrinkled) return p;
  // h = A/K * sum_k sin(2 pi (fu_k u + phu_k)) * sin(2 pi (fv_k v + phv_k)), integer frequencies
  // so the map tiles; the gradient is analytic, so the normal has no finite-difference error.
  constexpr int kWaves = 6;
  double fu[kWaves], fv[kWaves], pu[kWaves], pv[kWaves];
  for (int k = 0; k < kWaves; ++k) {
    fu[k] = std::round(spec.frequency * (0.5 + Hash01(k, 0, spec.seed)));
    fv[k] = std::round(spec.frequency * (0.5 + Hash01(k, 1, spec.seed)));
    pu[k] = Hash01(k, 2, spec.seed);
    pv[k] = Hash01(k, 3, spec.seed);
  }
  double scale = spec.amplitude / kWaves;
  for (int y = 0; y < p.size; ++y)
    for (int x = 0; x < p.size; ++x) {
      double u = Coord(x, p.size), v = Coord(y, p.size), dhu = 0, dhv = 0;
      for (int k = 0; k < kWaves; ++k) {
        double au = kTwoPi * (fu[k] * u + pu[k]), av = kTwoPi * (fv[k] * v + pv[k]);
        dhu += scale * kTwoPi * fu[k] * std::cos(au) * std::sin(av) / spec.frequency;
        dhv += scale * kTwoPi * fv[k] * std::sin(au) * std::cos(av) / spec.frequency;
      }
      p.values[static_cast<size_t>(y * p.size + x)] =
          glm::normalize(glm::vec3(static_cast<float>(-dhu), static_cast<float>(-dhv), 1.0f));
    }
  return p;
}

Plane<float> ExponentMap(const TextureSpec& spec, double constant_n) {
  Plane<float> p;
  if (spec.kind != TextureSpec::Kind::kFaceted) {
    p.size = 1;
    p.values = {static_cast<float>(constant_n)};
    return p;
  }
  p.size = spec.size;
  p.values.resize(static_cast<size_t>(p.size * p.size));
  const int f = spec.facets;
  for (int y = 0; y < p.size; ++y)
    for (int x = 0; x < p.size; ++x) {
      float u = Coord(x, p.size) * static_cast<float>(f),
            v = Coord(y, p.size) * static_cast<float>(f);
      int cu = static_cast<int>(std::floor(u)), cv = static_cast<int>(std::floor(v));
      float best = 1e9f;
      int best_u = 0, best_v = 0;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          int su = cu + du, sv = cv + dv;
          int wu = ((su % f) + f) % f, wv = ((sv % f) + f) % f;  // tile
          float sx = static_cast<float>(su) + Hash01(wu, wv, spec.seed);
          float sy = static_cast<float>(sv) + Hash01(wu, wv, spec.seed + 7);
          float d = (sx - u) * (sx - u) + (sy - v) * (sy - v);
          if (d < best) best = d, best_u = wu, best_v = wv;
        }
      float t = Hash01(best_u, best_v, spec.seed + 13);
      p.values[static_cast<size_t>(y * p.size + x)] = spec.n_min + t * (spec.n_max - spec.n_min);
    }
  return p;
}

Plane<glm::vec4> ColorMap(const TextureSpec& spec, const glm::vec3& fallback) {
  Plane<glm::vec4> p;
  switch (spec.kind) {
    case TextureSpec::Kind::kSolid:
      p.size = 1;
      p.values = {spec.color};
      return p;
    case TextureSpec::Kind::kSpotted: {
      p.size = spec.size;
      p.values.resize(static_cast<size_t>(p.size * p.size));
      float f = spec.frequency;
      for (int y = 0; y < p.size; ++y)
        for (int x = 0; x < p.size; ++x) {
          float u = Coord(x, p.size) * f, v = Coord(y, p.size) * f;
          int cu = static_cast<int>(std::floor(u)), cv = static_cast<int>(std::floor(v));
          float cx = static_cast<float>(cu) + 0.25f + 0.5f * Hash01(cu, cv, spec.seed);
          float cy = static_cast<float>(cv) + 0.25f + 0.5f * Hash01(cu, cv, spec.seed + 3);
          float r = 0.12f + 0.12f * Hash01(cu, cv, spec.seed + 5);
          bool spot = (u - cx) * (u - cx) + (v - cy) * (v - cy) < r * r;
          p.values[static_cast<size_t>(y * p.size + x)] = spot ? spec.spot_color : spec.color;
        }
      return p;
    }
    case TextureSpec::Kind::kNone:
    case TextureSpec::Kind::kFile:  // files are read by the caller through OpenImageIO
    case TextureSpec::Kind::kWrinkled:
    case TextureSpec::Kind::kFaceted: break;
  }
  p.size = 1;
  p.values = {glm::vec4(fallback, 1.0f)};
  return p;
}

}  // namespace ps1x::scene
