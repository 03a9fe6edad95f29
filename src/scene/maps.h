// Procedural maps for the article's Figure 12 (docs/technique.md section 5): wrinkled normal maps,
// faceted per-pixel exponent maps, spotted specular maps. Deterministic for a given seed on
// every platform (a hash, not <random>'s implementation-defined distributions).
#pragma once

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vector>

#include "scene/scene.h"

namespace ps1x::scene {

// A size x size plane of values, row-major from the top row (v = (row + 0.5) / size).
template <typename T>
struct Plane {
  int size = 0;
  std::vector<T> values;
  const T& At(int x, int y) const { return values[static_cast<size_t>(y * size + x)]; }
};

// Tangent-space unit normals (x along +u, y along +v, z out of the surface) of a bumpy height
// field h(u, v) = amplitude * mean of seeded sinusoids; kNone gives (0, 0, 1) everywhere.
Plane<glm::vec3> NormalMap(const TextureSpec& spec);

// Per-texel exponent n: Voronoi facets (facets x facets jittered sites per unit square), each
// with its own n uniformly spread over [n_min, n_max]; a constant `n` when spec is kNone.
Plane<float> ExponentMap(const TextureSpec& spec, double constant_n);

// RGBA colours in [0,1]: solid colour, or `color` with round spots of `spot_color`.
Plane<glm::vec4> ColorMap(const TextureSpec& spec, const glm::vec3& fallback);

// A value in [0,1) from integers, the same on every platform.
float Hash01(int x, int y, unsigned seed);

}  // namespace ps1x::scene
