// A scene texture as glsl/sampling.glsl reads it: an RGBA32F image of the raw 8-bit channel
// values (common/inputs.h Texture), signed channels as -128..127, V8U8's b and a as 255
// (src/reference/sampling.h "Formats").
#pragma once

#include <array>
#include <glm/vec4.hpp>
#include <vector>

#include "common/inputs.h"

namespace ps1x::gl {

// Which channels of a format are signed (the `is_signed` of ps_texel_to_register).
std::array<bool, 4> SignedChannels(TexelFormat format);

// One 2D image (the first, for volumes and cubes), width * height texels from the top row; an
// empty texture gives a 1x1 opaque black image, as an unbound stage samples (docs/hardware.md
// 2.4).
std::vector<glm::vec4> TexelImage(const Texture& texture, int* width, int* height);

// Every image of a texture as glsl/sampling.glsl ps_sample reads it: one W x (H * D * faces)
// image, slice z of face f from row (f * D + z) * H (the order of Texture::texels). `size`
// receives (W, H, D, faces). An empty or unbound texture gives the 1x1 opaque black image.
std::vector<glm::vec4> TexelStack(const Texture& texture, bool bound, int* width, int* height,
                                  glm::vec4* size);

}  // namespace ps1x::gl
