// A GL context is an object passed in (CONTRIBUTING.md style rule 2): no current-context globals,
// no singletons. Every GL entry point is called through the context's own function table, loaded
// from the active backend (docs/design.md "Pitfalls" 1): libOSMesa for OSMesa, libEGL/libOpenGL for
// EGL. The binary never links libGL's dispatcher for GL calls.
#pragma once

#include <glad/gl.h>

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "common/run_kinds.h"

namespace ps1x::gl {

// Which EGL display to open. kAuto prefers a hardware device (EGL_EXT_platform_device without
// EGL_MESA_device_software), then surfaceless Mesa (EGL_MESA_platform_surfaceless).
enum class EglPlatform { kAuto, kDevice, kSurfaceless };

struct ContextOptions {
  EglPlatform egl_platform = EglPlatform::kAuto;
};

// What was actually obtained; OSMesa answers 4.5 compatibility when 2.1 is asked for, so
// callers check features by name (HasExtension), never by this version string.
struct ContextInfo {
  Backend backend = Backend::kOsMesa;
  std::string platform;  // "osmesa", "egl-device", "egl-surfaceless"
  std::string vendor, renderer, version, glsl_version;
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // The function table: `ctx.gl().Clear(GL_COLOR_BUFFER_BIT)`.
  const GladGLContext& gl() const { return m_gl; }
  const ContextInfo& info() const { return m_info; }
  Backend backend() const { return m_info.backend; }

  // By name, from the GL_EXTENSIONS string of this context.
  bool HasExtension(std::string_view name) const;

  // Makes this context current on the calling thread. Needed only when a thread switches
  // between contexts; CreateContext returns a current context.
  virtual bool MakeCurrent(std::string* reason) = 0;

 protected:
  GlContext() = default;
  // Loads the table through `load` (backend's GetProcAddress), checks GLSL 1.20, float
  // textures and framebuffer objects by name, and sets the fixed pipeline state ps1x relies on.
  bool Initialize(GLADuserptrloadfunc load, void* userptr, std::string* reason);

  GladGLContext m_gl{};
  ContextInfo m_info;
  std::string m_extensions;  // " ext1 ext2 ... " with spaces at both ends
};

// Returns a current context, or nullptr and a one-line reason that names the missing backend,
// platform or extension.
std::unique_ptr<GlContext> CreateContext(Backend backend, std::string* reason,
                                         const ContextOptions& options = {});

}  // namespace ps1x::gl
