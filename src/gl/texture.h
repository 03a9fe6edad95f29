// Register textures: RGBA32F, nearest filtering, clamp to edge, fetched at exact texel centres
// (docs/design.md decision 2: counts are exact integers held in float). Row 0 of an image is GL row
// 0; every pass addresses texels by gl_FragCoord, so no image is ever flipped.
#pragma once

#include <glm/vec4.hpp>
#include <memory>
#include <string>
#include <vector>

#include "gl/context.h"

namespace ps1x::gl {

class FloatTexture {
 public:
  // Allocated (contents undefined until Upload or a pass writes it). nullptr + reason on a GL
  // error (for example a size past GL_MAX_TEXTURE_SIZE).
  static std::unique_ptr<FloatTexture> Create(const GlContext& ctx, int width, int height,
                                              std::string* reason);
  ~FloatTexture();
  FloatTexture(const FloatTexture&) = delete;
  FloatTexture& operator=(const FloatTexture&) = delete;

  GLuint id() const { return m_id; }
  int width() const { return m_width; }
  int height() const { return m_height; }

  // width * height texels, row-major from row 0; false (nothing uploaded) on a size mismatch.
  bool Upload(const std::vector<glm::vec4>& texels);
  // Rows [y, y + rows) from `texels` (rows * width of them): a caller converting a frame band
  // by band needs no frame-sized staging buffer.
  void UploadRows(int y, int rows, const glm::vec4* texels);
  bool Fill(const glm::vec4& value);
  std::vector<glm::vec4> Read() const;
  // The same into *out, reusing its storage (a caller reading every frame saves the
  // allocation and its page faults).
  void ReadInto(std::vector<glm::vec4>* out) const;

 private:
  FloatTexture(const GlContext& ctx, int width, int height)
      : m_gl(&ctx.gl()), m_width(width), m_height(height) {}

  const GladGLContext* m_gl;  // the owning context's table; the context outlives its textures
  GLuint m_id = 0;
  int m_width, m_height;
};

}  // namespace ps1x::gl
