#include "gl/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>
#include <fmt/format.h>

#include <string_view>
#include <vector>

namespace ps1x::gl {

namespace {

bool HasWord(const char* list, std::string_view word) {
  if (!list) return false;
  std::string_view s(list);
  for (size_t pos = 0; (pos = s.find(word, pos)) != std::string_view::npos; pos += word.size()) {
    const bool starts = pos == 0 || s[pos - 1] == ' ';
    const bool ends = pos + word.size() == s.size() || s[pos + word.size()] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

template <typename Fn>
Fn EglProc(const char* name) {
  return reinterpret_cast<Fn>(eglGetProcAddress(name));
}

// The loader state glad's user pointer carries. With EGL_KHR_get_all_proc_addresses,
// eglGetProcAddress answers core functions too; without it the core functions come from
// libOpenGL (glvnd), never from libGL or libOSMesa (docs/design.md pitfall 1).
struct EglLoader {
  void* libopengl = nullptr;
};

GLADapiproc LoadEgl(void* userptr, const char* name) {
  const auto* loader = static_cast<const EglLoader*>(userptr);
  if (loader->libopengl) {
    if (void* p = dlsym(loader->libopengl, name)) return reinterpret_cast<GLADapiproc>(p);
  }
  return reinterpret_cast<GLADapiproc>(eglGetProcAddress(name));
}

std::string EglErrorText() {
  return fmt::format("EGL error 0x{:04x}", eglGetError());
}

// Picks a display on the requested platform, or says which extension is missing.
EGLDisplay OpenDisplay(EglPlatform platform, std::string* platform_name, std::string* reason) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!HasWord(client, "EGL_EXT_platform_base")) {
    *reason = "egl: client extension EGL_EXT_platform_base is missing";
    return EGL_NO_DISPLAY;
  }
  auto get_platform_display = EglProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (!get_platform_display) {
    *reason = "egl: eglGetPlatformDisplayEXT not found";
    return EGL_NO_DISPLAY;
  }

  std::string device_why;
  if (platform == EglPlatform::kAuto || platform == EglPlatform::kDevice) {
    auto query_devices = EglProc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
    auto query_device_string = EglProc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
    if (!HasWord(client, "EGL_EXT_platform_device")) {
      device_why = "client extension EGL_EXT_platform_device is missing";
    } else if (!query_devices || !query_device_string) {
      device_why = "EGL_EXT_device_enumeration (eglQueryDevicesEXT) is missing";
    } else {
      EGLint count = 0;
      std::vector<EGLDeviceEXT> devices(16);
      query_devices(static_cast<EGLint>(devices.size()), devices.data(), &count);
      devices.resize(count > 0 ? static_cast<size_t>(count) : 0);
      // A hardware device first; Mesa's software device only when a device was asked for,
      // because under kAuto surfaceless Mesa is the same renderer.
      EGLDeviceEXT chosen = nullptr;
      for (EGLDeviceEXT d : devices) {
        if (!HasWord(query_device_string(d, EGL_EXTENSIONS), "EGL_MESA_device_software")) {
          chosen = d;
          break;
        }
      }
      if (!chosen && platform == EglPlatform::kDevice && !devices.empty()) chosen = devices[0];
      if (chosen) {
        EGLDisplay dpy = get_platform_display(EGL_PLATFORM_DEVICE_EXT, chosen, nullptr);
        if (dpy != EGL_NO_DISPLAY) {
          *platform_name = "egl-device";
          return dpy;
        }
        device_why = "eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT) failed: " + EglErrorText();
      } else {
        device_why = fmt::format("no hardware EGL device among {} enumerated", devices.size());
      }
    }
    if (platform == EglPlatform::kDevice) {
      *reason = "egl device platform: " + device_why;
      return EGL_NO_DISPLAY;
    }
  }

  if (!HasWord(client, "EGL_MESA_platform_surfaceless")) {
    *reason = "egl: client extension EGL_MESA_platform_surfaceless is missing" +
              (device_why.empty() ? std::string() : "; device platform: " + device_why);
    return EGL_NO_DISPLAY;
  }
  EGLDisplay dpy =
      get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY) {
    *reason =
        "egl: eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA) failed: " + EglErrorText();
    return EGL_NO_DISPLAY;
  }
  *platform_name = "egl-surfaceless";
  return dpy;
}

}  // namespace

std::unique_ptr<EglContext> EglContext::Create(EglPlatform platform, std::string* reason) {
  std::unique_ptr<EglContext> ctx(new EglContext());
  ctx->m_info.backend = Backend::kEgl;
  EGLDisplay dpy = OpenDisplay(platform, &ctx->m_info.platform, reason);
  if (dpy == EGL_NO_DISPLAY) return nullptr;
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) {
    *reason = fmt::format("{}: eglInitialize failed: {}", ctx->m_info.platform, EglErrorText());
    return nullptr;
  }
  ctx->m_display = dpy;
  const char* display_exts = eglQueryString(dpy, EGL_EXTENSIONS);
  for (std::string_view ext : {"EGL_KHR_surfaceless_context", "EGL_KHR_create_context"}) {
    if (!HasWord(display_exts, ext)) {
      *reason = fmt::format("{}: display extension {} is missing", ctx->m_info.platform, ext);
      return nullptr;
    }
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    *reason = fmt::format("{}: desktop OpenGL is not available (eglBindAPI(EGL_OPENGL_API))",
                          ctx->m_info.platform);
    return nullptr;
  }
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!HasWord(display_exts, "EGL_KHR_no_config_context")) {
    const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0,
                                     EGL_NONE};
    EGLint n = 0;
    if (!eglChooseConfig(dpy, config_attribs, &config, 1, &n) || n < 1) {
      *reason = fmt::format("{}: no EGL config renders desktop OpenGL", ctx->m_info.platform);
      return nullptr;
    }
  }
  // 2.1 requested; profile masks apply only from 3.2, so this is a compatibility context.
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION_KHR, 2, EGL_CONTEXT_MINOR_VERSION_KHR,
                                    1, EGL_NONE};
  ctx->m_context = eglCreateContext(dpy, config, EGL_NO_CONTEXT, context_attribs);
  if (ctx->m_context == EGL_NO_CONTEXT) {
    *reason = fmt::format("{}: eglCreateContext (OpenGL 2.1) failed: {}", ctx->m_info.platform,
                          EglErrorText());
    return nullptr;
  }
  if (!ctx->MakeCurrent(reason)) return nullptr;

  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  EglLoader loader;
  if (!HasWord(client, "EGL_KHR_get_all_proc_addresses") &&
      !HasWord(display_exts, "EGL_KHR_get_all_proc_addresses")) {
    ctx->m_libopengl = dlopen("libOpenGL.so.0", RTLD_NOW | RTLD_LOCAL);
    if (!ctx->m_libopengl) {
      *reason =
          fmt::format("{}: no EGL_KHR_get_all_proc_addresses and libOpenGL.so.0 cannot be opened",
                      ctx->m_info.platform);
      return nullptr;
    }
    loader.libopengl = ctx->m_libopengl;
  }
  if (!ctx->Initialize(LoadEgl, &loader, reason)) return nullptr;
  return ctx;
}

EglContext::~EglContext() {
  auto dpy = static_cast<EGLDisplay>(m_display);
  if (m_context) {
    if (eglGetCurrentContext() == m_context)
      eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(dpy, static_cast<EGLContext>(m_context));
  }
  // No eglTerminate: the display handle is shared by every context on the same platform and
  // EGL does not count references, so terminating here would break a sibling context.
  if (m_libopengl) dlclose(m_libopengl);
}

bool EglContext::MakeCurrent(std::string* reason) {
  if (!eglBindAPI(EGL_OPENGL_API) ||
      !eglMakeCurrent(static_cast<EGLDisplay>(m_display), EGL_NO_SURFACE, EGL_NO_SURFACE,
                      static_cast<EGLContext>(m_context))) {
    *reason = fmt::format("{}: eglMakeCurrent without a surface failed: {}", m_info.platform,
                          EglErrorText());
    return false;
  }
  return true;
}

}  // namespace ps1x::gl
