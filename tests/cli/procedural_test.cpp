// Procedural textures of the `ps1x run` contract. Expected texels are the contract's
// words evaluated by hand: ramp (x, y) = (x, y, 0, 255); checker:SIZE alternates 0 and 255.
#include "image/procedural.h"

#include <gtest/gtest.h>

#include <array>
#include <string>

namespace ps1x {
namespace {

std::array<int, 4> Texel(const Texture& t, int x, int y) {
  std::array<int, 4> out{};
  size_t base =
      (static_cast<size_t>(y) * static_cast<size_t>(t.width) + static_cast<size_t>(x)) * 4;
  for (size_t c = 0; c < 4; ++c) out[c] = t.texels[base + c];
  return out;
}

TEST(Procedural, Ramp_RedIsColumnGreenIsRow) {
  Texture t = MakeRampTexture();
  ASSERT_EQ(t.width, 256);
  ASSERT_EQ(t.height, 256);
  ASSERT_EQ(t.texels.size(), 256u * 256u * 4u);
  EXPECT_EQ(t.format, TexelFormat::kRgba8);
  const std::array<std::array<int, 2>, 5> points{
      {{0, 0}, {255, 0}, {0, 255}, {17, 200}, {255, 255}}};
  for (const auto& p : points)
    EXPECT_EQ(Texel(t, p[0], p[1]), (std::array<int, 4>{p[0], p[1], 0, 255}))
        << p[0] << "," << p[1];
}

TEST(Procedural, Ramp_SignedFormatSpansTheSignedRange) {
  Texture t = MakeRampTexture(TexelFormat::kV8U8);
  EXPECT_EQ(t.format, TexelFormat::kV8U8);
  // Column 0 is -128 (0x80), column 128 is 0, column 255 is 127; alpha 127.
  EXPECT_EQ(Texel(t, 0, 128), (std::array<int, 4>{0x80, 0x00, 0, 0x7f}));
  EXPECT_EQ(Texel(t, 255, 255), (std::array<int, 4>{0x7f, 0x7f, 0, 0x7f}));
}

TEST(Procedural, Checker_AlternatesInSizeTexelSquares) {
  Texture t = MakeCheckerTexture(8);
  ASSERT_EQ(t.width, 256);
  ASSERT_EQ(t.height, 256);
  // Square (0,0) spans texels 0..7: black; (1,0) starts at x = 8: white; (1,1) black again.
  EXPECT_EQ(Texel(t, 0, 0), (std::array<int, 4>{0, 0, 0, 255}));
  EXPECT_EQ(Texel(t, 7, 7), (std::array<int, 4>{0, 0, 0, 255}));
  EXPECT_EQ(Texel(t, 8, 0), (std::array<int, 4>{255, 255, 255, 255}));
  EXPECT_EQ(Texel(t, 0, 15), (std::array<int, 4>{255, 255, 255, 255}));
  EXPECT_EQ(Texel(t, 8, 8), (std::array<int, 4>{0, 0, 0, 255}));
  EXPECT_EQ(Texel(t, 255, 0), (std::array<int, 4>{255, 255, 255, 255}));  // square 31: odd
  // Count: exactly half the texels are white.
  int white = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) white += Texel(t, x, y)[0] == 255;
  EXPECT_EQ(white, 256 * 256 / 2);
}

TEST(Procedural, Checker_Size1AlternatesEveryTexel) {
  Texture t = MakeCheckerTexture(1);
  EXPECT_EQ(Texel(t, 0, 0)[0], 0);
  EXPECT_EQ(Texel(t, 1, 0)[0], 255);
  EXPECT_EQ(Texel(t, 1, 1)[0], 0);
}

TEST(Procedural, Solid_RoundsToNearest8BitTiesUp) {
  // 0.5 * 255 = 127.5 -> 128; 0.25 * 255 = 63.75 -> 64; values clamp to [0,1].
  Texture t = MakeSolidTexture(glm::vec4(0.5f, 0.25f, 2.0f, -1.0f));
  ASSERT_EQ(t.width, 1);
  ASSERT_EQ(t.height, 1);
  EXPECT_EQ(Texel(t, 0, 0), (std::array<int, 4>{128, 64, 255, 0}));
  // 1/255 steps round-trip: k/255 -> k.
  for (int k = 0; k < 256; ++k)
    EXPECT_EQ(QuantizeTexel(static_cast<float>(k) / 255.0f, TexelFormat::kRgba8), k);
}

TEST(Procedural, Solid_SignedRoundsOn128Grid) {
  // -1 -> -128 (0x80), 0.5 -> 64, 1 clamps to 127/128 -> 127, -0.25 -> -32 (0xe0).
  Texture t = MakeSolidTexture(glm::vec4(-1.0f, 0.5f, 1.0f, -0.25f), TexelFormat::kQ8W8V8U8);
  EXPECT_EQ(Texel(t, 0, 0), (std::array<int, 4>{0x80, 64, 127, 0xe0}));
}

TEST(Procedural, Specs_ParseAndReject) {
  std::string reason;
  EXPECT_TRUE(IsProceduralSpec("ramp"));
  EXPECT_TRUE(IsProceduralSpec("solid:1,1,1,1"));
  EXPECT_TRUE(IsProceduralSpec("checker:4"));
  EXPECT_FALSE(IsProceduralSpec("ramp.png"));
  EXPECT_FALSE(IsProceduralSpec("./ramp"));

  auto solid = MakeProceduralTexture("solid:0,1,0,1", TexelFormat::kRgba8, &reason);
  ASSERT_TRUE(solid.has_value()) << reason;
  EXPECT_EQ(Texel(*solid, 0, 0), (std::array<int, 4>{0, 255, 0, 255}));
  auto checker = MakeProceduralTexture("checker:16", TexelFormat::kRgba8, &reason);
  ASSERT_TRUE(checker.has_value()) << reason;
  EXPECT_EQ(Texel(*checker, 16, 0)[0], 255);
  EXPECT_EQ(Texel(*checker, 15, 0)[0], 0);

  const char* bad[] = {"checker:0",   "checker:257",     "checker:",      "checker:x",
                       "solid:1,1,1", "solid:1,1,1,1,1", "solid:a,b,c,d", "solid:"};
  for (const char* spec : bad) {
    reason.clear();
    EXPECT_FALSE(MakeProceduralTexture(spec, TexelFormat::kRgba8, &reason).has_value()) << spec;
    EXPECT_NE(reason.find(std::string("found '") + spec + "'"), std::string::npos) << reason;
  }
}

}  // namespace
}  // namespace ps1x
