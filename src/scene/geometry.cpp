#include "scene/geometry.h"

#include <cmath>
#include <glm/geometric.hpp>

namespace ps1x::scene {

namespace {

constexpr float kPi = 3.14159265358979f;

// u runs west to east around the equator, v from the north pole (top) to the south pole.
Mesh Sphere(const Object& o) {
  Mesh mesh;
  for (int ring = 0; ring <= o.rings; ++ring) {
    float v = static_cast<float>(ring) / static_cast<float>(o.rings);
    float theta = v * kPi;  // polar angle from +y
    for (int seg = 0; seg <= o.segments; ++seg) {
      float u = static_cast<float>(seg) / static_cast<float>(o.segments);
      float phi = u * 2 * kPi;
      glm::vec3 n{std::sin(theta) * std::sin(phi), std::cos(theta),
                  std::sin(theta) * std::cos(phi)};
      // dP/du is along (cos phi, 0, -sin phi); dP/dv along (cos theta sin phi, -sin theta, cos
      // theta cos phi).
      glm::vec3 t{std::cos(phi), 0, -std::sin(phi)};
      glm::vec3 b{std::cos(theta) * std::sin(phi), -std::sin(theta),
                  std::cos(theta) * std::cos(phi)};
      mesh.vertices.push_back({o.center + o.radius * n, n, t, b, {u, v}});
    }
  }
  const uint32_t row = static_cast<uint32_t>(o.segments + 1);
  for (uint32_t ring = 0; ring < static_cast<uint32_t>(o.rings); ++ring) {
    for (uint32_t seg = 0; seg < static_cast<uint32_t>(o.segments); ++seg) {
      uint32_t a = ring * row + seg, b = a + 1, c = a + row, d = c + 1;
      // Seen from outside with u east and v south, (a, c, b) and (b, c, d) wind counter-clockwise.
      if (ring != 0) mesh.indices.insert(mesh.indices.end(), {a, c, b});
      if (ring + 1 != static_cast<uint32_t>(o.rings))
        mesh.indices.insert(mesh.indices.end(), {b, c, d});
    }
  }
  return mesh;
}

// A rectangle of extent.x by extent.y centred on `center`, facing `normal`, tessellated so that
// per-vertex light vectors interpolate smoothly.
Mesh Rectangle(const Object& o, int cells) {
  Mesh mesh;
  glm::vec3 n = glm::normalize(o.normal);
  glm::vec3 helper = std::fabs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, -1);
  // B (down the texture) is opposite to the helper "up"; T = N x B gives the same handedness
  // as the sphere's frame, where N = B x T.
  glm::vec3 b = glm::normalize(-(helper - glm::dot(helper, n) * n));
  glm::vec3 t = glm::normalize(glm::cross(n, b));
  for (int j = 0; j <= cells; ++j) {
    float v = static_cast<float>(j) / static_cast<float>(cells);
    for (int i = 0; i <= cells; ++i) {
      float u = static_cast<float>(i) / static_cast<float>(cells);
      glm::vec3 p = o.center + (u - 0.5f) * o.extent.x * t + (v - 0.5f) * o.extent.y * b;
      mesh.vertices.push_back({p, n, t, b, {u, v}});
    }
  }
  const uint32_t row = static_cast<uint32_t>(cells + 1);
  for (uint32_t j = 0; j < static_cast<uint32_t>(cells); ++j)
    for (uint32_t i = 0; i < static_cast<uint32_t>(cells); ++i) {
      uint32_t a = j * row + i, bb = a + 1, c = a + row, d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, c, bb, bb, c, d});
    }
  return mesh;
}

}  // namespace

Mesh Tessellate(const Object& object) {
  switch (object.type) {
    case Object::Type::kSphere: return Sphere(object);
    case Object::Type::kPlane: return Rectangle(object, 16);
    case Object::Type::kQuad: return Rectangle(object, 1);
  }
  return {};
}

}  // namespace ps1x::scene
