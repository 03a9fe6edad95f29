#include "scene/raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ps1x::scene {

Framebuffer MakeFramebuffer(int width, int height) {
  Framebuffer fb;
  fb.width = width;
  fb.height = height;
  size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  fb.depth.assign(n, std::numeric_limits<float>::infinity());
  fb.owner.assign(n, -1);
  fb.color0.assign(n, glm::vec4(0));
  fb.color1.assign(n, glm::vec4(0));
  fb.texcoord.assign(n, glm::vec4(0));
  return fb;
}

namespace {

struct ScreenVertex {
  double x, y, z, inv_w;  // pixel coordinates (y down), NDC depth, 1/w
};

// Edge function: positive when p is to the left of a->b in a y-down frame seen as clockwise...
// we only use its sign consistently with the triangle's orientation.
double Edge(const ScreenVertex& a, const ScreenVertex& b, double px, double py) {
  return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
}

// Top-left rule for a y-down raster with triangles of negative area (counter-clockwise in
// world space appears clockwise after the y flip): an edge owns its pixels when it is a top
// edge (horizontal, going right) or a left edge (going down).
bool IsTopLeft(const ScreenVertex& a, const ScreenVertex& b) {
  double dx = b.x - a.x, dy = b.y - a.y;
  return (dy == 0 && dx < 0) || dy > 0;
}

}  // namespace

void Rasterize(const Mesh& mesh, const std::vector<VertexInputs>& inputs, const glm::mat4& mvp,
               int object_index, Framebuffer* fb) {
  std::vector<ScreenVertex> sv(mesh.vertices.size());
  std::vector<bool> usable(mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    glm::vec4 c = mvp * glm::vec4(mesh.vertices[i].position, 1.0f);
    usable[i] = c.w > 1e-6f;  // in front of the eye; triangles crossing it are dropped
    double w = usable[i] ? c.w : 1.0;
    sv[i] = {(c.x / w * 0.5 + 0.5) * fb->width, (0.5 - c.y / w * 0.5) * fb->height, c.z / w,
             1.0 / w};
  }
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
    if (!usable[i0] || !usable[i1] || !usable[i2]) continue;
    const ScreenVertex &a = sv[i0], &b = sv[i1], &c = sv[i2];
    double area = Edge(a, b, c.x, c.y);
    // Counter-clockwise in world space becomes negative area after the y flip; cull the rest.
    if (!(area < 0)) continue;
    int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
    int x1 = std::min(fb->width - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
    int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
    int y1 = std::min(fb->height - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
    bool tl0 = IsTopLeft(b, c), tl1 = IsTopLeft(c, a), tl2 = IsTopLeft(a, b);
    for (int y = y0; y <= y1; ++y) {
      double py = y + 0.5;
      for (int x = x0; x <= x1; ++x) {
        double px = x + 0.5;
        double w0 = Edge(b, c, px, py), w1 = Edge(c, a, px, py), w2 = Edge(a, b, px, py);
        // Inside when all edge functions have the triangle's (negative) sign; zero counts only
        // on owned (top-left) edges.
        auto inside = [](double w, bool owned) { return w < 0 || (w == 0 && owned); };
        if (!inside(w0, tl0) || !inside(w1, tl1) || !inside(w2, tl2)) continue;
        double l0 = w0 / area, l1 = w1 / area, l2 = w2 / area;  // screen-space barycentrics
        double z = l0 * a.z + l1 * b.z + l2 * c.z;
        if (z < -1 || z > 1) continue;  // outside the near/far planes
        size_t idx =
            static_cast<size_t>(y) * static_cast<size_t>(fb->width) + static_cast<size_t>(x);
        if (!(z < fb->depth[idx])) continue;
        // Perspective-correct weights.
        double p0 = l0 * a.inv_w, p1 = l1 * b.inv_w, p2 = l2 * c.inv_w;
        double sum = p0 + p1 + p2;
        auto lerp = [&](const glm::vec4& va, const glm::vec4& vb, const glm::vec4& vc) {
          glm::dvec4 r = (p0 * glm::dvec4(va) + p1 * glm::dvec4(vb) + p2 * glm::dvec4(vc)) / sum;
          return glm::vec4(r);
        };
        fb->depth[idx] = static_cast<float>(z);
        fb->owner[idx] = object_index;
        fb->color0[idx] = lerp(inputs[i0].color0, inputs[i1].color0, inputs[i2].color0);
        fb->color1[idx] = lerp(inputs[i0].color1, inputs[i1].color1, inputs[i2].color1);
        fb->texcoord[idx] = lerp(inputs[i0].texcoord, inputs[i1].texcoord, inputs[i2].texcoord);
      }
    }
  }
}

}  // namespace ps1x::scene
