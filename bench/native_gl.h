// What the native-float passes of the benchmarks draw with: one OSMesa context, its program
// cache and a pass runner (the runner and cache go before the context), and the sampler state a
// translator gives a material map (bilinear, wrapped by the texture unit).
#pragma once

#include <memory>
#include <string>

#include "gl/context.h"
#include "gl/pass.h"
#include "gl/program_cache.h"
#include "gl/texture.h"

namespace ps1x::bench {

struct NativeGl {
  std::unique_ptr<gl::GlContext> context;
  std::unique_ptr<gl::ProgramCache> cache;
  std::unique_ptr<gl::PassRunner> runner;
  std::string reason;  // why there is no context
  NativeGl() {
    context = gl::CreateContext(Backend::kOsMesa, &reason);
    if (!context) return;
    cache = std::make_unique<gl::ProgramCache>(*context);
    runner = std::make_unique<gl::PassRunner>(*context, cache.get());
  }
  ~NativeGl() {
    runner.reset();
    cache.reset();
  }
  NativeGl(const NativeGl&) = delete;
  NativeGl& operator=(const NativeGl&) = delete;
};

// GL_LINEAR and GL_REPEAT on a map.
inline void LinearRepeat(const gl::GlContext& ctx, const gl::FloatTexture& map) {
  const GladGLContext& gl = ctx.gl();
  gl.BindTexture(GL_TEXTURE_2D, map.id());
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  gl.BindTexture(GL_TEXTURE_2D, 0);
}

}  // namespace ps1x::bench
