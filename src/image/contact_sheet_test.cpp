#include "image/contact_sheet.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "image/image_io.h"
#include "image/test_util.h"

namespace ps1x {
namespace {

FloatImage Solid(int w, int h, float r, float g, float b) {
  FloatImage img{w, h, 3, {}};
  for (int i = 0; i < w * h; ++i) img.pixels.insert(img.pixels.end(), {r, g, b});
  return img;
}

const float* At(const FloatImage& img, int x, int y) {
  return &img.pixels[(static_cast<size_t>(y) * img.width + x) * img.channels];
}

// Pixels in a rectangle brighter than the background (0.15): label ink.
int InkIn(const FloatImage& img, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) n += At(img, x, y)[0] > 0.5f ? 1 : 0;
  }
  return n;
}

TEST(MakeContactSheet, BuiltinFont_LayoutAndLabels) {
  SheetOptions o;
  o.system_font = false;  // deterministic: built-in glyphs at scale 13 / 6 = 2
  o.min_tile = 32;
  o.padding = 4;
  o.columns = 2;
  std::vector<SheetTile> tiles = {
      {"R0", Solid(16, 8, 1, 0, 0)}, {"T1", Solid(16, 8, 0, 1, 0)}, {"", Solid(16, 8, 0, 0, 1)}};
  ContactSheet s = MakeContactSheet(tiles, o);
  EXPECT_TRUE(s.labels_drawn);
  // 16x8 images enlarged by 32 / 16 = 2 to 32x16; label band = 1 line x (5 + 2) x 2 = 14 px.
  // Width = 4 + 2 * (32 + 4) = 76; height = 4 + 2 rows * (14 + 16 + 4) = 72.
  ASSERT_EQ(s.image.width, 76);
  ASSERT_EQ(s.image.height, 72);
  // Tile 0 image at (4, 4 + 14); tile 1 at (40, 18); tile 2 at (4, 4 + 34 + 14 = 52).
  EXPECT_EQ(At(s.image, 4, 18)[0], 1.0f);
  EXPECT_EQ(At(s.image, 35, 33)[0], 1.0f);  // last pixel of the enlarged tile 0
  EXPECT_EQ(At(s.image, 40, 18)[1], 1.0f);
  EXPECT_EQ(At(s.image, 4, 52)[2], 1.0f);
  EXPECT_FLOAT_EQ(At(s.image, 36, 18)[0], 0.15f);  // padding between tiles
  // Labels: "R0" has ink in tile 0's band, the empty label none in tile 2's band.
  EXPECT_GT(InkIn(s.image, 4, 4, 36, 18), 10);
  EXPECT_GT(InkIn(s.image, 40, 4, 72, 18), 10);
  EXPECT_EQ(InkIn(s.image, 4, 38, 36, 52), 0);
}

TEST(MakeContactSheet, SystemFontOrFallback_DrawsLabelWithoutFailing) {
  SheetOptions o;  // the first system font found, else the built-in glyphs
  std::vector<SheetTile> tiles = {{"stage 0: mul r0, v0, c0", Solid(64, 64, 0, 0, 0)}};
  ContactSheet s = MakeContactSheet(tiles, o);
  ASSERT_GT(s.image.width, 0);
  EXPECT_TRUE(s.labels_drawn);
  EXPECT_GT(InkIn(s.image, 0, 0, s.image.width, o.padding + o.font_size), 5);
}

TEST(MakeContactSheet, LongLabelIsCutToTheTileWidth) {
  SheetOptions o;
  o.system_font = false;
  o.min_tile = 8;
  o.padding = 0;
  const std::string longl(100, 'W');  // 100 glyphs x 8 px >> 8 px tile
  ContactSheet s = MakeContactSheet({{longl, Solid(8, 8, 0, 0, 0)}}, o);
  EXPECT_EQ(s.image.width, 8);  // the label never widens the sheet
}

TEST(MakeContactSheet, EmptyAndMalformedTiles_DoNotCrash) {
  SheetOptions o;
  o.system_font = false;
  EXPECT_GT(MakeContactSheet({}, o).image.width, 0);
  FloatImage bad{10, 10, 3, {1, 2, 3}};  // too few pixels: left blank
  ContactSheet s = MakeContactSheet({{"bad", bad}, {"ok", Solid(4, 4, 1, 1, 1)}}, o);
  EXPECT_GT(s.image.width, 0);
}

TEST(WriteContactSheet, WritesPng) {
  TempDir dir;
  SheetOptions o;
  o.system_font = false;
  const std::string path = dir.Path("sheet.png");
  ASSERT_EQ(WriteContactSheet(path, {{"A", Solid(4, 4, 1, 0, 0)}}, o), "");
  auto img = ReadImage(path, nullptr);
  ASSERT_TRUE(img);
  EXPECT_EQ(img->channels, 3);
}

}  // namespace
}  // namespace ps1x
