// EGL backend: a GPU through the EGL device platform (EGL_EXT_platform_device), or surfaceless
// Mesa (EGL_MESA_platform_surfaceless, llvmpipe on a machine without a GPU). No surface and no
// pbuffer: passes render into framebuffer objects.
#pragma once

#include <memory>
#include <string>

#include "gl/context.h"

namespace ps1x::gl {

class EglContext final : public GlContext {
 public:
  static std::unique_ptr<EglContext> Create(EglPlatform platform, std::string* reason);
  ~EglContext() override;

  bool MakeCurrent(std::string* reason) override;

 private:
  EglContext() = default;

  void* m_display = nullptr;    // EGLDisplay
  void* m_context = nullptr;    // EGLContext
  void* m_libopengl = nullptr;  // dlopen handle when core entry points come from libOpenGL
};

}  // namespace ps1x::gl
