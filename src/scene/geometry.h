// Object tessellation with tangent frames (GLM on the CPU). Tangent space is
// (T, B, N) with T = dP/du and B = dP/dv, so a normal map's x runs along +u and y along +v
// (v grows downwards in the texture, from the top row).
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "scene/scene.h"

namespace ps1x::scene {

struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec3 tangent;    // unit, along +u, orthogonal to normal
  glm::vec3 bitangent;  // unit, along +v, orthogonal to normal and tangent
  glm::vec2 uv;
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;  // triangles, counter-clockwise seen from outside
};

Mesh Tessellate(const Object& object);

}  // namespace ps1x::scene
