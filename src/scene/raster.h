// The scene rasterizer: geometry -> per-pixel shader inputs. It runs once on the CPU,
// before any engine, so that the reference, multipass and fused engines (and OSMesa and EGL)
// consume identical inputs: ps1x studies the pixel shader's arithmetic, not a GL
// implementation's rasterization rules, and golden images must not depend on the latter.
//
// Conventions: pixel centres at (x + 0.5, y + 0.5), y down; the top-left fill rule; back faces
// culled; depth test nearest-wins; attributes interpolated perspective-correctly.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
#include <vector>

#include "scene/geometry.h"

namespace ps1x::scene {

// Per-vertex shader inputs: interpolated colours v0, v1 and texture coordinates (same set for
// every stage).
struct VertexInputs {
  glm::vec4 color0, color1, texcoord;
};

struct Framebuffer {
  int width = 0, height = 0;
  std::vector<float> depth;  // NDC z in [-1, 1]; +inf where empty
  std::vector<int> owner;    // object index that won the depth test, -1 where empty
  std::vector<glm::vec4> color0, color1, texcoord;
};

Framebuffer MakeFramebuffer(int width, int height);

// Rasterizes one mesh (with its per-vertex inputs, same order as mesh.vertices) for object
// `object_index` into `fb`.
void Rasterize(const Mesh& mesh, const std::vector<VertexInputs>& inputs, const glm::mat4& mvp,
               int object_index, Framebuffer* fb);

}  // namespace ps1x::scene
