#include "gl/texel_image.h"

#include <algorithm>

namespace ps1x::gl {

namespace {

struct FormatRow {
  TexelFormat format;
  std::array<bool, 4> is_signed;  // per channel r, g, b, a
  std::array<bool, 4> one;        // channel reads as 255 whatever is stored
};
constexpr FormatRow kFormats[] = {
    {TexelFormat::kRgba8, {false, false, false, false}, {false, false, false, false}},
    {TexelFormat::kV8U8, {true, true, false, false}, {false, false, true, true}},
    {TexelFormat::kQ8W8V8U8, {true, true, true, true}, {false, false, false, false}},
};

const FormatRow& Row(TexelFormat format) {
  for (const FormatRow& row : kFormats)
    if (row.format == format) return row;
  return kFormats[0];
}

}  // namespace

std::array<bool, 4> SignedChannels(TexelFormat format) {
  return Row(format).is_signed;
}

std::vector<glm::vec4> TexelImage(const Texture& texture, int* width, int* height) {
  const size_t count = static_cast<size_t>(texture.width) * static_cast<size_t>(texture.height);
  if (texture.width <= 0 || texture.height <= 0 || texture.texels.size() < 4 * count) {
    *width = *height = 1;
    return {glm::vec4(0, 0, 0, 255)};
  }
  *width = texture.width;
  *height = texture.height;
  const FormatRow& row = Row(texture.format);
  std::vector<glm::vec4> out(count);
  for (size_t i = 0; i < count; ++i) {
    for (int c = 0; c < 4; ++c) {
      const uint8_t byte = texture.texels[4 * i + static_cast<size_t>(c)];
      const int k = row.one[c] ? 255 : row.is_signed[c] ? static_cast<int8_t>(byte) : byte;
      out[i][c] = static_cast<float>(k);
    }
  }
  return out;
}

std::vector<glm::vec4> TexelStack(const Texture& texture, bool bound, int* width, int* height,
                                  glm::vec4* size) {
  const int faces = texture.type == TextureType::kCube ? 6 : 1;
  const int depth = texture.type == TextureType::kVolume ? texture.depth : 1;
  const size_t count = static_cast<size_t>(texture.width) * static_cast<size_t>(texture.height) *
                       static_cast<size_t>(std::max(depth, 0)) * static_cast<size_t>(faces);
  if (!bound || texture.width <= 0 || texture.height <= 0 || depth <= 0 ||
      texture.texels.size() < 4 * count) {
    *width = *height = 1;
    *size = glm::vec4(1, 1, 1, 1);
    return {glm::vec4(0, 0, 0, 255)};
  }
  *width = texture.width;
  *height = texture.height * depth * faces;
  *size = glm::vec4(static_cast<float>(texture.width), static_cast<float>(texture.height),
                    static_cast<float>(depth), static_cast<float>(faces));
  const FormatRow& row = Row(texture.format);
  std::vector<glm::vec4> out(count);
  for (size_t i = 0; i < count; ++i) {
    for (int c = 0; c < 4; ++c) {
      const uint8_t byte = texture.texels[4 * i + static_cast<size_t>(c)];
      const int k = row.one[c] ? 255 : row.is_signed[c] ? static_cast<int8_t>(byte) : byte;
      out[i][c] = static_cast<float>(k);
    }
  }
  return out;
}

}  // namespace ps1x::gl
