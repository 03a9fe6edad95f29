// OSMesa backend: offscreen Mesa (llvmpipe), no display, no GPU. The default backend.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "gl/context.h"

namespace ps1x::gl {

class OsMesaContext final : public GlContext {
 public:
  // A compatibility context (OSMesa answers 4.5 when 2.1 is asked for); its default framebuffer
  // is a tiny client buffer because every pass renders into a framebuffer object.
  static std::unique_ptr<OsMesaContext> Create(std::string* reason);
  ~OsMesaContext() override;

  bool MakeCurrent(std::string* reason) override;

 private:
  OsMesaContext() = default;

  void* m_context = nullptr;            // OSMesaContext
  std::vector<unsigned char> m_buffer;  // the default framebuffer OSMesa insists on
};

}  // namespace ps1x::gl
