#include "gl/texture.h"

#include <fmt/format.h>

namespace ps1x::gl {

std::unique_ptr<FloatTexture> FloatTexture::Create(const GlContext& ctx, int width, int height,
                                                   std::string* reason) {
  if (width <= 0 || height <= 0) {
    *reason = fmt::format("texture size must be positive, found {}x{}", width, height);
    return nullptr;
  }
  std::unique_ptr<FloatTexture> t(new FloatTexture(ctx, width, height));
  const GladGLContext& gl = *t->m_gl;
  while (gl.GetError() != GL_NO_ERROR) {
  }
  gl.GenTextures(1, &t->m_id);
  gl.BindTexture(GL_TEXTURE_2D, t->m_id);
  // Nearest and clamp: a fetch at a texel centre returns that texel's float bit for bit.
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F_ARB, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
  gl.BindTexture(GL_TEXTURE_2D, 0);
  if (GLenum err = gl.GetError(); err != GL_NO_ERROR) {
    *reason = fmt::format("RGBA32F texture {}x{}: GL error 0x{:04x}", width, height, err);
    return nullptr;
  }
  return t;
}

FloatTexture::~FloatTexture() {
  if (m_id) m_gl->DeleteTextures(1, &m_id);
}

bool FloatTexture::Upload(const std::vector<glm::vec4>& texels) {
  if (texels.size() != static_cast<size_t>(m_width) * static_cast<size_t>(m_height)) return false;
  m_gl->BindTexture(GL_TEXTURE_2D, m_id);
  m_gl->TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, m_width, m_height, GL_RGBA, GL_FLOAT, texels.data());
  m_gl->BindTexture(GL_TEXTURE_2D, 0);
  return true;
}

void FloatTexture::UploadRows(int y, int rows, const glm::vec4* texels) {
  m_gl->BindTexture(GL_TEXTURE_2D, m_id);
  m_gl->TexSubImage2D(GL_TEXTURE_2D, 0, 0, y, m_width, rows, GL_RGBA, GL_FLOAT, texels);
  m_gl->BindTexture(GL_TEXTURE_2D, 0);
}

bool FloatTexture::Fill(const glm::vec4& value) {
  return Upload(
      std::vector<glm::vec4>(static_cast<size_t>(m_width) * static_cast<size_t>(m_height), value));
}

std::vector<glm::vec4> FloatTexture::Read() const {
  std::vector<glm::vec4> out;
  ReadInto(&out);
  return out;
}

void FloatTexture::ReadInto(std::vector<glm::vec4>* out) const {
  out->resize(static_cast<size_t>(m_width) * static_cast<size_t>(m_height));
  // glGetTexImage returns the stored floats; unlike glReadPixels it is never subject to
  // read colour clamping.
  m_gl->BindTexture(GL_TEXTURE_2D, m_id);
  m_gl->GetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, out->data());
  m_gl->BindTexture(GL_TEXTURE_2D, 0);
}

}  // namespace ps1x::gl
