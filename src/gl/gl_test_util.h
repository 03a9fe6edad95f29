// Shared by the gl module's tests: one OSMesa context, program cache and pass runner per test
// suite (created once: a context costs tens of milliseconds, a program more).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "gl/context.h"
#include "gl/glsl_library.h"
#include "gl/pass.h"
#include "gl/program_cache.h"
#include "gl/texture.h"

namespace ps1x::gl::testing {

struct GlHarness {
  std::unique_ptr<GlContext> context;
  std::unique_ptr<ProgramCache> cache;
  std::unique_ptr<PassRunner> runner;
  std::string reason;  // why context is null

  // PS1X_TEST_BACKEND=egl runs the same tests on EGL (tests/gl/CMakeLists.txt variants).
  static Backend DefaultBackend() {
    const char* env = std::getenv("PS1X_TEST_BACKEND");
    return env ? ParseBackend(env).value_or(Backend::kOsMesa) : Backend::kOsMesa;
  }

  explicit GlHarness(Backend backend = DefaultBackend(), ContextOptions options = {}) {
    context = CreateContext(backend, &reason, options);
    if (!context) return;
    cache = std::make_unique<ProgramCache>(*context);
    runner = std::make_unique<PassRunner>(*context, cache.get());
  }

  std::unique_ptr<FloatTexture> Texture(int w, int h) {
    std::string why;
    auto t = FloatTexture::Create(*context, w, h, &why);
    EXPECT_NE(t, nullptr) << why;
    return t;
  }

  std::unique_ptr<FloatTexture> Texture(int w, int h, const std::vector<glm::vec4>& texels) {
    auto t = Texture(w, h);
    if (t) {
      EXPECT_TRUE(t->Upload(texels));
    }
    return t;
  }

  // The prelude plus a glsl/ file; fails the test with the compiler log.
  const GlProgram* Program(const std::string& prelude, std::string_view glsl_file) {
    std::string log;
    const GlProgram* p =
        cache->Get(FullScreenVertexShader(), prelude + std::string(GlslFile(glsl_file)), &log);
    EXPECT_NE(p, nullptr) << log;
    return p;
  }
};

}  // namespace ps1x::gl::testing
