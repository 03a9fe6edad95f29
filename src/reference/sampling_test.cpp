// Sampling rules of sampling.h on tiny hand textures; expected texels derived in each row.
#include "reference/sampling.h"

#include <gtest/gtest.h>

#include "reference/test_programs.h"

namespace ps1x::ref {
namespace {

using ps1x::testing::Prof;
using ps1x::testing::Texture2D;

// 2x1 texture: texel 0 r = 0, texel 1 r = 255; g = 10, 20.
StageBinding TwoTexels(Filter f, Wrap w) {
  return Texture2D(2, 1, {0, 10, 0, 255, 255, 20, 0, 255}, f, w);
}

struct SampleRow {
  const char* why;
  Filter filter;
  Wrap wrap;
  float u;
  int r, g;
};

TEST(Sample, NearestBilinearWrapClamp) {
  const SampleRow rows[] = {
      // nearest: floor(u * 2)
      {"nearest u = 0.25 -> texel 0", Filter::kNearest, Wrap::kWrap, 0.25f, 0, 10},
      {"nearest u = 0.75 -> texel 1", Filter::kNearest, Wrap::kWrap, 0.75f, 255, 20},
      {"nearest u = 1.25 wraps to texel 0", Filter::kNearest, Wrap::kWrap, 1.25f, 0, 10},
      {"nearest u = 1.25 clamps to texel 1", Filter::kNearest, Wrap::kClamp, 1.25f, 255, 20},
      {"nearest u = -0.25 wraps: floor(-0.5) = -1 -> 1", Filter::kNearest, Wrap::kWrap, -0.25f, 255,
       20},
      // bilinear u = 0.5: x = 1 - 0.5 = 0.5, i = 0, f8 = 128; r = (128 * 0 + 128 * 255) / 256 =
      // 127.5 -> ties up -> 128; g = (128 * 10 + 128 * 20) / 256 = 15
      {"bilinear midpoint tie", Filter::kLinear, Wrap::kWrap, 0.5f, 128, 15},
      // u = 0.125: x = -0.25, i = -1, f8 = floor(0.75 * 256) = 192. Wrap: texel -1 = texel 1
      // with weight 64, texel 0 with 192: r = 64 * 255 / 256 = 63.75 -> 64; g = (64*20 +
      // 192*10) / 256 = 12.5 -> 13
      {"bilinear wrap", Filter::kLinear, Wrap::kWrap, 0.125f, 64, 13},
      // clamp: both taps are texel 0
      {"bilinear clamp", Filter::kLinear, Wrap::kClamp, 0.125f, 0, 10},
      // u = 0.3: x = 0.1, i = 0, f8 = floor(25.6) = 25: r = 25 * 255 / 256 = 24.9 -> 25;
      // g = (231 * 10 + 25 * 20) / 256 = 2810 / 256 = 10.98 -> 11
      {"bilinear 8-bit fraction", Filter::kLinear, Wrap::kWrap, 0.3f, 25, 11},
  };
  for (const auto& row : rows) {
    Texel8 t = Sample(TwoTexels(row.filter, row.wrap), glm::vec3(row.u, 0.5f, 0));
    EXPECT_EQ(t.k[0], row.r) << row.why;
    EXPECT_EQ(t.k[1], row.g) << row.why;
    EXPECT_EQ(t.k[3], 255) << row.why;
  }
}

TEST(Sample, BilinearBothAxes) {
  // 2x2: r = 0, 100 / 200, 40 (rows top to bottom). (u, v) = (0.5, 0.5): x = y = 0.5, f = 128
  // both: (0 + 100 + 200 + 40) * 128 * 128 / 65536 = 340 / 4 = 85
  StageBinding b =
      Texture2D(2, 2, {0, 0, 0, 0, 100, 0, 0, 0, 200, 0, 0, 0, 40, 0, 0, 0}, Filter::kLinear);
  EXPECT_EQ(Sample(b, glm::vec3(0.5f, 0.5f, 0)).k[0], 85);
  // (0.625, 0.375): x = 0.75, f = 192; y = 0.25, f = 64: weights (64*192, 192*192, 64*64,
  // 192*64) for texels (0,0), (1,0), (0,1), (1,1): (0 + 100*36864 + 200*4096 + 40*12288) / 65536
  // = (3686400 + 819200 + 491520) / 65536 = 76.25 -> 76
  EXPECT_EQ(Sample(b, glm::vec3(0.625f, 0.375f, 0)).k[0], 76);
}

TEST(Sample, SignedBilinearTiesUp) {
  // V8U8 2x1: du = -128, 127. Midpoint: (-128 * 128 + 127 * 128) / 256 = -0.5 -> ties up -> 0.
  // b and a of V8U8 read 255 (1.0).
  StageBinding b = Texture2D(2, 1, {0x80, 0, 0, 0, 0x7f, 0, 0, 0}, Filter::kLinear, Wrap::kClamp,
                             TexelFormat::kV8U8);
  Texel8 t = Sample(b, glm::vec3(0.5f, 0.5f, 0));
  EXPECT_EQ(t.k[0], 0);
  EXPECT_TRUE(t.is_signed[0]);
  EXPECT_EQ(t.k[2], 255);
  EXPECT_FALSE(t.is_signed[2]);
  // nearest -128 -> nv2x Round(-128 * 255 / 128) = -255
  StageBinding n = b;
  n.sampler.filter = Filter::kNearest;
  Vec4d v = TexelToRegister(Sample(n, glm::vec3(0.25f, 0.5f, 0)), Prof("nv2x"));
  EXPECT_EQ(v[0], -255);
  EXPECT_EQ(v[2], 255);
}

TEST(Sample, UnboundIsOpaqueBlack) {
  StageBinding none;
  Texel8 t = Sample(none, glm::vec3(0.5f));
  EXPECT_EQ(t.k, (std::array<int, 4>{0, 0, 0, 255}));
}

struct CubeRow {
  glm::vec3 dir;
  int face;
  float s, t;
  const char* why;
};

TEST(CubeFace, MajorAxisAsGlSpec) {
  const CubeRow rows[] = {
      {{1, 0.2f, -0.3f}, 0, 0.65f, 0.4f, "+X: sc = -z = 0.3, tc = -y = -0.2"},
      {{-1, 0.5f, 0.5f}, 1, 0.75f, 0.25f, "-X: sc = z = 0.5, tc = -y = -0.5"},
      {{0.2f, 1, 0.4f}, 2, 0.6f, 0.7f, "+Y: sc = x, tc = z"},
      {{-0.1f, -2, 0.5f}, 3, 0.475f, 0.375f, "-Y: sc = x = -0.1/2, tc = -z = -0.5/2"},
      {{0.5f, -0.5f, 1}, 4, 0.75f, 0.75f, "+Z: sc = x, tc = -y"},
      {{0.5f, -0.5f, -1}, 5, 0.25f, 0.75f, "-Z: sc = -x, tc = -y"},
      {{1, 1, 0}, 0, 0.5f, 0.0f, "tie |x| = |y| goes to x: sc = -0, tc = -1"},
      {{0, 0, 0}, 0, 0.5f, 0.5f, "zero vector: documented +X centre"},
  };
  for (const auto& r : rows) {
    float s = -1, t = -1;
    EXPECT_EQ(CubeFace(r.dir, &s, &t), r.face) << r.why;
    EXPECT_FLOAT_EQ(s, r.s) << r.why;
    EXPECT_FLOAT_EQ(t, r.t) << r.why;
  }
}

TEST(Sample, VolumeTrilinear) {
  // 1x1x2 volume: slice 0 r = 0, slice 1 r = 200. w = 0.5: z = 0.5, f = 128 -> 100;
  // x, y axes of size 1 read the one texel with any weights.
  StageBinding b;
  b.bound = true;
  b.texture.type = TextureType::kVolume;
  b.texture.width = b.texture.height = 1;
  b.texture.depth = 2;
  b.texture.texels = {0, 0, 0, 255, 200, 0, 0, 255};
  b.sampler.filter = Filter::kLinear;
  b.sampler.wrap = Wrap::kClamp;
  EXPECT_EQ(Sample(b, glm::vec3(0.5f, 0.5f, 0.5f)).k[0], 100);
  // w = 0.625: z = 0.75, i = 0, f8 = 192 -> 200 * 192 / 256 = 150
  EXPECT_EQ(Sample(b, glm::vec3(0.5f, 0.5f, 0.625f)).k[0], 150);
  b.sampler.filter = Filter::kNearest;
  EXPECT_EQ(Sample(b, glm::vec3(0.5f, 0.5f, 0.75f)).k[0], 200);  // floor(1.5) = 1
}

}  // namespace
}  // namespace ps1x::ref
