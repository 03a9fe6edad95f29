#include "gl/pass.h"

#include <fmt/format.h>

#include <chrono>

namespace ps1x::gl {

namespace {

// Two triangles as a strip covering clip space; the diagonal's fragments belong to exactly one
// triangle (the rasterization rules), so every pixel runs once.
constexpr float kQuad[] = {-1, -1, 1, -1, -1, 1, 1, 1};

std::string FramebufferStatusText(GLenum status) {
  switch (status) {
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "incomplete attachment";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "missing attachment";
    case GL_FRAMEBUFFER_UNSUPPORTED: return "unsupported (RGBA32F not renderable?)";
    default: return fmt::format("status 0x{:04x}", status);
  }
}

}  // namespace

PassRunner::PassRunner(const GlContext& ctx, ProgramCache* cache)
    : m_gl(&ctx.gl()), m_cache(cache) {
  m_gl->GenFramebuffers(1, &m_fbo);
  m_gl->GenBuffers(1, &m_quad);
  m_gl->BindBuffer(GL_ARRAY_BUFFER, m_quad);
  m_gl->BufferData(GL_ARRAY_BUFFER, sizeof(kQuad), kQuad, GL_STATIC_DRAW);
  m_gl->BindBuffer(GL_ARRAY_BUFFER, 0);
}

PassRunner::~PassRunner() {
  m_gl->DeleteBuffers(1, &m_quad);
  m_gl->DeleteFramebuffers(1, &m_fbo);
}

bool PassRunner::Run(const Pass& pass, std::string* reason, double* ms) {
  const GladGLContext& gl = *m_gl;
  if (!pass.program) {
    *reason = "pass has no program";
    return false;
  }
  if (pass.outputs.empty() || pass.outputs.size() > static_cast<size_t>(kMaxPassOutputs)) {
    *reason =
        fmt::format("pass needs 1..{} outputs, found {}", kMaxPassOutputs, pass.outputs.size());
    return false;
  }
  const int width = pass.outputs[0]->width(), height = pass.outputs[0]->height();
  for (const FloatTexture* t : pass.outputs) {
    if (t->width() != width || t->height() != height) {
      *reason = fmt::format("pass outputs differ in size: {}x{} and {}x{}", width, height,
                            t->width(), t->height());
      return false;
    }
  }
  for (const PassInput& in : pass.inputs) {
    if (in.register_texture && (in.texture->width() != width || in.texture->height() != height)) {
      *reason = fmt::format("pass input '{}' is {}x{}, the outputs {}x{}", in.sampler,
                            in.texture->width(), in.texture->height(), width, height);
      return false;
    }
    for (const FloatTexture* out : pass.outputs) {
      // Reading the texture being written is undefined in GL: registers are ping-ponged.
      if (out == in.texture) {
        *reason = fmt::format("pass input '{}' is also an output", in.sampler);
        return false;
      }
    }
  }
  const auto start = std::chrono::steady_clock::now();
  while (gl.GetError() != GL_NO_ERROR) {
  }

  gl.BindFramebuffer(GL_FRAMEBUFFER, m_fbo);
  GLenum buffers[kMaxPassOutputs];
  for (int i = 0; i < kMaxPassOutputs; ++i) {
    const size_t n = static_cast<size_t>(i);
    const GLuint id = n < pass.outputs.size() ? pass.outputs[n]->id() : 0;
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + i),
                            GL_TEXTURE_2D, id, 0);
    buffers[i] = static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + i);
  }
  gl.DrawBuffers(static_cast<GLsizei>(pass.outputs.size()), buffers);
  if (GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
      status != GL_FRAMEBUFFER_COMPLETE) {
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    *reason = "pass framebuffer: " + FramebufferStatusText(status);
    return false;
  }
  gl.Viewport(0, 0, width, height);

  const GLuint program = pass.program->id();
  gl.UseProgram(program);
  for (size_t i = 0; i < pass.inputs.size(); ++i) {
    const PassInput& in = pass.inputs[i];
    const GLint loc = pass.program->UniformLocation(in.sampler);
    if (loc < 0) {
      // An input the shader does not read is a planning error (docs/design.md decision 4).
      *reason = fmt::format("pass input '{}' is not an active sampler of the program", in.sampler);
      gl.UseProgram(0);
      gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
      return false;
    }
    gl.ActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + i));
    gl.BindTexture(GL_TEXTURE_2D, in.texture->id());
    gl.Uniform1i(loc, static_cast<GLint>(i));
  }
  gl.ActiveTexture(GL_TEXTURE0);
  if (GLint loc = pass.program->UniformLocation(kTargetSizeUniform); loc >= 0)
    gl.Uniform2f(loc, static_cast<float>(width), static_cast<float>(height));
  for (const PassUniform& u : pass.uniforms) {
    if (GLint loc = pass.program->UniformLocation(u.name); loc >= 0)
      gl.Uniform4f(loc, u.value.x, u.value.y, u.value.z, u.value.w);
  }

  gl.BindBuffer(GL_ARRAY_BUFFER, m_quad);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  gl.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  gl.DisableVertexAttribArray(0);
  gl.BindBuffer(GL_ARRAY_BUFFER, 0);
  if (pass.finish) gl.Finish();

  for (size_t i = 0; i < pass.inputs.size(); ++i) {
    gl.ActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + i));
    gl.BindTexture(GL_TEXTURE_2D, 0);
  }
  gl.ActiveTexture(GL_TEXTURE0);
  gl.UseProgram(0);
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);

  const double elapsed =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (ms) *ms = elapsed;
  if (pass.finish && pass.program->first_draw_ms < 0) {
    pass.program->first_draw_ms = elapsed;
    if (m_cache) m_cache->AddFirstDraw(elapsed);
  }
  if (GLenum err = gl.GetError(); err != GL_NO_ERROR) {
    *reason = fmt::format("pass: GL error 0x{:04x}", err);
    return false;
  }
  return true;
}

bool PassRunner::Clear(FloatTexture* target, const glm::vec4& value, std::string* reason) {
  const GladGLContext& gl = *m_gl;
  while (gl.GetError() != GL_NO_ERROR) {
  }
  gl.BindFramebuffer(GL_FRAMEBUFFER, m_fbo);
  gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, target->id(), 0);
  for (int i = 1; i < kMaxPassOutputs; ++i)
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, static_cast<GLenum>(GL_COLOR_ATTACHMENT0 + i),
                            GL_TEXTURE_2D, 0, 0);
  const GLenum buffer = GL_COLOR_ATTACHMENT0;
  gl.DrawBuffers(1, &buffer);
  bool ok = true;
  if (GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
      status != GL_FRAMEBUFFER_COMPLETE) {
    *reason = "clear framebuffer: " + FramebufferStatusText(status);
    ok = false;
  } else {
    gl.Viewport(0, 0, target->width(), target->height());
    gl.ClearColor(value.x, value.y, value.z, value.w);
    gl.Clear(GL_COLOR_BUFFER_BIT);
  }
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  if (GLenum err = gl.GetError(); ok && err != GL_NO_ERROR) {
    *reason = fmt::format("clear: GL error 0x{:04x}", err);
    ok = false;
  }
  return ok;
}

}  // namespace ps1x::gl
