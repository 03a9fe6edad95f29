// glsl/sampling.glsl against the CPU reference's sampling (src/reference/sampling.h, the peer
// statement the GLSL copies): 2D textures, nearest and bilinear, wrap and clamp, unsigned and
// signed formats, coordinates on texel edges and centres and far outside [0, 1]. Every filtered
// 8-bit texel and its register counts must be identical.
#include <gtest/gtest.h>

#include <random>

#include "gl/gl_test_util.h"
#include "gl/texel_image.h"
#include "profile/profile.h"
#if PS1X_GL_HAS_REFERENCE
#include "reference/sampling.h"
#endif

namespace ps1x::gl {
namespace {

using testing::GlHarness;

#if PS1X_GL_HAS_REFERENCE
TEST(Sampling, TwoD_NearestBilinearWrapClamp_AllFormats_MatchReference) {
  GlHarness h;
  ASSERT_NE(h.context, nullptr) << h.reason;
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<float> far(-2.5f, 3.5f);
  const int cw = 61, ch = 67;  // coordinates: one per pixel of the pass
  int64_t compared = 0, blended = 0;
  for (const char* profile_name : {"nv2x", "r200", "float"}) {
    const Profile& profile = *FindBuiltinProfile(profile_name);
    const GlProgram* program = h.Program(FragmentPrelude(profile), "test_sampling.frag");
    ASSERT_NE(program, nullptr);
    for (TexelFormat format : {TexelFormat::kRgba8, TexelFormat::kV8U8, TexelFormat::kQ8W8V8U8}) {
      StageBinding stage;
      stage.bound = true;
      stage.texture.format = format;
      stage.texture.width = 7;
      stage.texture.height = 5;
      for (int i = 0; i < 4 * 7 * 5; ++i)
        stage.texture.texels.push_back(static_cast<uint8_t>(byte(rng)));
      int tw = 0, th = 0;
      auto image = h.Texture(7, 5, TexelImage(stage.texture, &tw, &th));
      // Texel edges and centres (k / 2N for k around the texture, repeated outside), then random.
      std::vector<glm::vec4> coords;
      for (int y = 0; y < ch; ++y) {
        for (int x = 0; x < cw; ++x) {
          glm::vec4 c(0);
          if ((x + y) % 2 == 0) {
            c.x = static_cast<float>(x - 15) / 14.0f;
            c.y = static_cast<float>(y - 16) / 10.0f;
          } else {
            c.x = far(rng);
            c.y = far(rng);
          }
          coords.push_back(c);
        }
      }
      auto coord = h.Texture(cw, ch, coords);
      const std::array<bool, 4> is_signed = SignedChannels(format);
      for (Filter filter : {Filter::kNearest, Filter::kLinear}) {
        for (Wrap wrap : {Wrap::kWrap, Wrap::kClamp}) {
          SCOPED_TRACE(std::string(profile_name) + " format " + std::to_string(int(format)) +
                       " filter " + std::to_string(int(filter)) + " wrap " +
                       std::to_string(int(wrap)));
          stage.sampler = {filter, wrap};
          auto texel = h.Texture(cw, ch), reg = h.Texture(cw, ch);
          Pass pass;
          pass.program = program;
          pass.inputs = {{"ps_image", image.get(), false}, {"ps_coord", coord.get()}};
          pass.uniforms = {{"ps_image_state",
                            {7.0f, 5.0f, wrap == Wrap::kWrap ? 1.0f : 0.0f,
                             filter == Filter::kLinear ? 1.0f : 0.0f}},
                           {"ps_signed",
                            {float(is_signed[0]), float(is_signed[1]), float(is_signed[2]),
                             float(is_signed[3])}}};
          pass.outputs = {texel.get(), reg.get()};
          std::string why;
          ASSERT_TRUE(h.runner->Run(pass, &why)) << why;
          const auto got8 = texel->Read(), got = reg->Read();
          int failures = 0;
          for (size_t i = 0; i < coords.size(); ++i) {
            ref::SampleInfo info;
            const ref::Texel8 t = ref::Sample(stage, {coords[i].x, coords[i].y, 0.0f}, &info);
            const ref::Vec4d counts = ref::TexelToRegister(t, profile);
            blended += info.fraction[0] != 0 || info.fraction[1] != 0;
            for (int c = 0; c < 4; ++c) {
              ++compared;
              if ((got8[i][c] != static_cast<float>(t.k[c]) ||
                   got[i][c] != static_cast<float>(counts[c])) &&
                  ++failures <= 5)
                ADD_FAILURE() << "coord (" << coords[i].x << ", " << coords[i].y << ") channel "
                              << c << ": reference texel " << t.k[c] << " -> " << counts[c]
                              << ", GL " << got8[i][c] << " -> " << got[i][c];
            }
          }
          EXPECT_EQ(failures, 0);
        }
      }
    }
  }
  EXPECT_GT(compared, 100000);
  EXPECT_GT(blended, 10000);
}
#endif

TEST(Sampling, TexelImage_EmptyTexture_IsOpaqueBlack) {
  Texture empty;
  int w = 0, h = 0;
  const auto image = TexelImage(empty, &w, &h);
  EXPECT_EQ(w, 1);
  EXPECT_EQ(h, 1);
  ASSERT_EQ(image.size(), 1u);
  EXPECT_EQ(image[0], glm::vec4(0, 0, 0, 255));
}

TEST(Sampling, TexelImage_V8U8_SignedRgOpaqueBa) {
  Texture t;
  t.format = TexelFormat::kV8U8;
  t.width = t.height = 1;
  t.texels = {0x80, 0x7f, 0x12, 0x34};
  int w = 0, h = 0;
  EXPECT_EQ(TexelImage(t, &w, &h)[0], glm::vec4(-128, 127, 255, 255));
}

}  // namespace
}  // namespace ps1x::gl
