#include "gl/context.h"

#include <gtest/gtest.h>

#include "gl/pass.h"
#include "gl/texture.h"

namespace ps1x::gl {
namespace {

TEST(Context, ParseBackend_KnownNames_RoundTrip) {
  for (Backend b : {Backend::kOsMesa, Backend::kEgl}) EXPECT_EQ(ParseBackend(BackendName(b)), b);
  EXPECT_FALSE(ParseBackend("glx").has_value());
}

TEST(Context, OsMesa_Creates_WithGlsl120AndFloatTargets) {
  std::string reason;
  auto ctx = CreateContext(Backend::kOsMesa, &reason);
  ASSERT_NE(ctx, nullptr) << reason;
  EXPECT_EQ(ctx->info().platform, "osmesa");
  EXPECT_TRUE(ctx->HasExtension("GL_ARB_texture_float"));
  EXPECT_TRUE(ctx->HasExtension("GL_ARB_framebuffer_object"));
  EXPECT_FALSE(ctx->HasExtension("GL_ARB_texture"));  // a prefix is not a name
  // Extension entry points come from libOSMesa itself (docs/design.md pitfall 1).
  EXPECT_NE(ctx->gl().GenFramebuffers, nullptr);
  EXPECT_NE(ctx->gl().ClampColorARB, nullptr);
  RecordProperty("renderer", ctx->info().renderer);
  RecordProperty("version", ctx->info().version);
}

TEST(Context, EglSurfaceless_Creates_OrSkipsWithReason) {
  std::string reason;
  auto ctx = CreateContext(Backend::kEgl, &reason, {EglPlatform::kSurfaceless});
  if (!ctx) GTEST_SKIP() << "EGL surfaceless unavailable: " << reason;
  EXPECT_EQ(ctx->info().platform, "egl-surfaceless");
  EXPECT_TRUE(ctx->HasExtension("GL_ARB_texture_float"));
}

TEST(Context, EglDevice_Creates_OrSkipsWithReason) {
  // Without a GPU, Mesa's software device (EGL_MESA_device_software) is taken when the device
  // platform is asked for explicitly.
  std::string reason;
  auto ctx = CreateContext(Backend::kEgl, &reason, {EglPlatform::kDevice});
  if (!ctx) GTEST_SKIP() << "EGL device platform unavailable: " << reason;
  EXPECT_EQ(ctx->info().platform, "egl-device");
  RecordProperty("renderer", ctx->info().renderer);
}

// Clears a fresh texture in `ctx` and reads the value back.
glm::vec4 ClearAndRead(GlContext& ctx, const glm::vec4& value) {
  std::string why;
  EXPECT_TRUE(ctx.MakeCurrent(&why)) << why;
  auto t = FloatTexture::Create(ctx, 3, 2, &why);
  EXPECT_NE(t, nullptr) << why;
  if (!t) return {};
  PassRunner runner(ctx);
  EXPECT_TRUE(runner.Clear(t.get(), value, &why)) << why;
  return t->Read()[5];
}

// OSMesa and EGL both install Mesa's GL dispatch; each context's function table must still
// reach its own context after the other was made current.
TEST(Context, OsMesaAndEgl_InOneProcess_EachRendersAfterSwitching) {
  std::string reason;
  auto osmesa = CreateContext(Backend::kOsMesa, &reason);
  ASSERT_NE(osmesa, nullptr) << reason;
  auto egl = CreateContext(Backend::kEgl, &reason, {EglPlatform::kSurfaceless});
  if (!egl) GTEST_SKIP() << "EGL surfaceless unavailable: " << reason;
  EXPECT_EQ(ClearAndRead(*osmesa, {1.5f, -2, 3, 4}), glm::vec4(1.5f, -2, 3, 4));
  EXPECT_EQ(ClearAndRead(*egl, {-7, 8, 9.25f, 0}), glm::vec4(-7, 8, 9.25f, 0));
  EXPECT_EQ(ClearAndRead(*osmesa, {0.5f, 0, -1, 2}), glm::vec4(0.5f, 0, -1, 2));
}

}  // namespace
}  // namespace ps1x::gl
