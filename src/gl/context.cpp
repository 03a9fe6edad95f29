#include "gl/context.h"

#include <fmt/format.h>

#include <cstdio>

#include "gl/egl_context.h"
#include "gl/osmesa_context.h"

namespace ps1x::gl {

namespace {

// Features ps1x needs, checked by name (docs/design.md pitfall 2: the version number lies).
constexpr std::string_view kRequiredExtensions[] = {
    "GL_ARB_texture_float",       // RGBA32F register textures
    "GL_ARB_framebuffer_object",  // render into register textures
};

std::string GetGlString(const GladGLContext& gl, GLenum name) {
  const GLubyte* s = gl.GetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace

bool GlContext::HasExtension(std::string_view name) const {
  return m_extensions.find(fmt::format(" {} ", name)) != std::string::npos;
}

bool GlContext::Initialize(GLADuserptrloadfunc load, void* userptr, std::string* reason) {
  if (gladLoadGLContextUserPtr(&m_gl, load, userptr) == 0) {
    *reason = fmt::format("{}: could not load GL entry points (glGetString missing or failing)",
                          m_info.platform);
    return false;
  }
  m_info.vendor = GetGlString(m_gl, GL_VENDOR);
  m_info.renderer = GetGlString(m_gl, GL_RENDERER);
  m_info.version = GetGlString(m_gl, GL_VERSION);
  m_info.glsl_version = GetGlString(m_gl, GL_SHADING_LANGUAGE_VERSION);
  m_extensions = " " + GetGlString(m_gl, GL_EXTENSIONS) + " ";

  for (std::string_view ext : kRequiredExtensions) {
    if (!HasExtension(ext)) {
      *reason = fmt::format("{} ({}): missing required extension {}", m_info.platform,
                            m_info.renderer, ext);
      return false;
    }
  }
  // The GLSL version string starts "major.minor"; #version 120 needs at least 1.20.
  int major = 0, minor = 0;
  if (std::sscanf(m_info.glsl_version.c_str(), "%d.%d", &major, &minor) != 2 ||
      major * 100 + minor < 120) {
    *reason = fmt::format("{} ({}): GLSL 1.20 is required, found '{}'", m_info.platform,
                          m_info.renderer, m_info.glsl_version);
    return false;
  }

  // docs/design.md pitfall 5: float render targets hold values outside [0,1] only without
  // fragment colour clamping; readback must not clamp either.
  if (m_gl.ClampColorARB) {
    for (GLenum target :
         {GL_CLAMP_VERTEX_COLOR_ARB, GL_CLAMP_FRAGMENT_COLOR_ARB, GL_CLAMP_READ_COLOR_ARB})
      m_gl.ClampColorARB(target, GL_FALSE);
  }
  // Nothing between the fragment shader and the register texture may alter the value.
  for (GLenum cap : {GL_DITHER, GL_BLEND, GL_DEPTH_TEST, GL_STENCIL_TEST, GL_SCISSOR_TEST,
                     GL_ALPHA_TEST, GL_CULL_FACE})
    m_gl.Disable(cap);
  m_gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  m_gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (GLenum err = m_gl.GetError(); err != GL_NO_ERROR) {
    *reason =
        fmt::format("{}: GL error 0x{:04x} while setting up the context", m_info.platform, err);
    return false;
  }
  return true;
}

std::unique_ptr<GlContext> CreateContext(Backend backend, std::string* reason,
                                         const ContextOptions& options) {
  switch (backend) {
    case Backend::kOsMesa: return OsMesaContext::Create(reason);
    case Backend::kEgl: return EglContext::Create(options.egl_platform, reason);
  }
  *reason = "unknown backend";
  return nullptr;
}

}  // namespace ps1x::gl
