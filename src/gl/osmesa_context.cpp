#include "gl/osmesa_context.h"

// glad/gl.h (from context.h) stands in for GL/gl.h, which osmesa.h includes.
#include <GL/osmesa.h>

namespace ps1x::gl {

namespace {

constexpr int kBufferSize = 4;  // default framebuffer edge; passes render into FBOs

// glad's user-pointer loader: every entry point comes from libOSMesa (docs/design.md pitfall 1),
// including extension functions such as GL_ATI_fragment_shader's, which would otherwise bind
// silently to libGL's dispatcher and do nothing.
GLADapiproc LoadOsMesa(void*, const char* name) {
  return reinterpret_cast<GLADapiproc>(OSMesaGetProcAddress(name));
}

}  // namespace

std::unique_ptr<OsMesaContext> OsMesaContext::Create(std::string* reason) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_COMPAT_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         2,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         1,
                         0};
  std::unique_ptr<OsMesaContext> ctx(new OsMesaContext());
  ctx->m_info.backend = Backend::kOsMesa;
  ctx->m_info.platform = "osmesa";
  ctx->m_context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx->m_context) {
    *reason = "osmesa: OSMesaCreateContextAttribs failed (no compatibility context >= 2.1)";
    return nullptr;
  }
  ctx->m_buffer.assign(4 * kBufferSize * kBufferSize, 0);
  if (!ctx->MakeCurrent(reason)) return nullptr;
  if (!ctx->Initialize(LoadOsMesa, nullptr, reason)) return nullptr;
  return ctx;
}

OsMesaContext::~OsMesaContext() {
  if (m_context) OSMesaDestroyContext(static_cast<OSMesaContext>(m_context));
}

bool OsMesaContext::MakeCurrent(std::string* reason) {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(m_context), m_buffer.data(), GL_UNSIGNED_BYTE,
                         kBufferSize, kBufferSize)) {
    *reason = "osmesa: OSMesaMakeCurrent failed";
    return false;
  }
  return true;
}

}  // namespace ps1x::gl
