#include "image/register_dump.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "image/image_io.h"
#include "image/test_util.h"

namespace ps1x {
namespace {

// A 2x1 plane on the nv2x grid (denominator 255) with the given counts per pixel (r,g,b,a).
RegisterPlane Plane(std::vector<float> counts, uint8_t mask = 15, int denominator = 255) {
  RegisterPlane p;
  p.name = "r0";
  p.width = static_cast<int>(counts.size() / 4);
  p.height = 1;
  p.mask = mask;
  p.denominator = denominator;
  p.values = std::move(counts);
  return p;
}

TEST(PreviewByte, UnitMappingIsTheEightBitIdentity) {
  const PreviewMapping unit{0, 1};
  for (int k : {0, 1, 127, 128, 254, 255}) {
    EXPECT_EQ(PreviewByte(unit, static_cast<float>(k) / 255.0f), k) << k;
  }
  EXPECT_EQ(PreviewByte(unit, -0.5f), 0);
  EXPECT_EQ(PreviewByte(unit, 2.0f), 255);
  EXPECT_EQ(PreviewByte(unit, NAN), 0);
}

TEST(PreviewByte, SignedMappingPutsZeroAt128) {
  const PreviewMapping s{-1, 1};
  // byte = round(255 * (v + 1) / 2): -1 -> 0, 0 -> 127.5 -> 128, 1 -> 255, -0.5 -> 63.75 -> 64.
  EXPECT_EQ(PreviewByte(s, -1.0f), 0);
  EXPECT_EQ(PreviewByte(s, 0.0f), 128);
  EXPECT_EQ(PreviewByte(s, 1.0f), 255);
  EXPECT_EQ(PreviewByte(s, -0.5f), 64);
  EXPECT_EQ(PreviewByte(s, -256.0f / 255), 0);  // nv2x's most negative value clips
}

TEST(ChoosePreviewMapping, SignedOnlyWhenAWrittenChannelIsNegative) {
  EXPECT_EQ(ChoosePreviewMapping(Plane({0, 10, 255, 255, 1, 2, 3, 4})), (PreviewMapping{0, 1}));
  EXPECT_EQ(ChoosePreviewMapping(Plane({0, -10, 255, 255, 1, 2, 3, 4})), (PreviewMapping{-1, 1}));
  // A negative in an unwritten channel (mask .rgb, alpha negative) does not count.
  EXPECT_EQ(ChoosePreviewMapping(Plane({0, 10, 255, -5, 1, 2, 3, -4}, 7)), (PreviewMapping{0, 1}));
}

TEST(PreviewMappingJson, RecordsTheMapping) {
  nlohmann::json j = PreviewMappingJson({-1, 1});
  EXPECT_EQ(j["lo"], -1.0);
  EXPECT_EQ(j["hi"], 1.0);
  EXPECT_TRUE(j["formula"].is_string());
}

TEST(PreviewImage, RgbWithAlphaPanelToTheRight) {
  // Counts on the 1/255 grid: pixel 0 = (255, 0, 51, 102) -> bytes (255, 0, 51) and alpha 102.
  RegisterPlane p = Plane({255, 0, 51, 102, 0, 255, 0, 255});
  FloatImage img = PreviewImage(p, {0, 1});
  ASSERT_EQ(img.width, 4);  // 2W: colour panel then alpha panel
  ASSERT_EQ(img.height, 1);
  ASSERT_EQ(img.channels, 3);
  const std::vector<float> want = {1,
                                   0,
                                   51 / 255.0f,
                                   0,
                                   1,
                                   0,  // colour
                                   102 / 255.0f,
                                   102 / 255.0f,
                                   102 / 255.0f,
                                   1,
                                   1,
                                   1};  // alpha
  ASSERT_EQ(img.pixels.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_FLOAT_EQ(img.pixels[i], want[i]) << i;
}

TEST(PreviewImage, AlphaOnlyIsGreyAtFullSize) {
  FloatImage img = PreviewImage(Plane({9, 9, 9, 255, 9, 9, 9, 0}, 8), {0, 1});
  ASSERT_EQ(img.width, 2);
  EXPECT_FLOAT_EQ(img.pixels[0], 1.0f);
  EXPECT_FLOAT_EQ(img.pixels[3], 0.0f);
}

TEST(PreviewImage, UnwrittenColourChannelsAreZero) {
  // mask .r only: g and b stay 0 even though the values hold something.
  FloatImage img = PreviewImage(Plane({255, 255, 255, 255}, 1), {0, 1});
  ASSERT_EQ(img.width, 1);
  EXPECT_FLOAT_EQ(img.pixels[0], 1.0f);
  EXPECT_FLOAT_EQ(img.pixels[1], 0.0f);
  EXPECT_FLOAT_EQ(img.pixels[2], 0.0f);
}

TEST(WriteRegisterExr, HoldsExactRealValuesAndCounts) {
  TempDir dir;
  // -256/255 (nv2x minimum), 1/3 of the grid, 1, and a count whose real value is not exact in
  // binary: real = count / 255 as one float division.
  RegisterPlane p = Plane({-256, 85, 255, 7, 1, 2, 3, 4}, 15, 255);
  const std::string path = dir.Path("r0.exr");
  ASSERT_EQ(WriteRegisterExr(path, p, /*include_counts=*/true), "");
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  ASSERT_EQ(spec.nchannels, 8);
  EXPECT_EQ(spec.format, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(spec.get_int_attribute("ps1x:denominator"), 255);
  std::vector<float> px(2 * 8);
  ASSERT_TRUE(in->read_image(0, 0, 0, 8, OIIO::TypeDesc::FLOAT, px.data()));
  // EXR may store channels in another order; find them by name.
  auto value = [&](int pixel, const std::string& name) {
    for (int c = 0; c < spec.nchannels; ++c) {
      if (spec.channelnames[c] == name) return px[pixel * 8 + c];
    }
    ADD_FAILURE() << "no channel " << name;
    return 0.0f;
  };
  EXPECT_EQ(value(0, "r0.r"), -256.0f / 255.0f);
  EXPECT_EQ(value(0, "r0.g"), 85.0f / 255.0f);
  EXPECT_EQ(value(0, "r0.b"), 1.0f);
  EXPECT_EQ(value(0, "r0.a"), 7.0f / 255.0f);
  EXPECT_EQ(value(1, "r0.a"), 4.0f / 255.0f);
  EXPECT_EQ(value(0, "r0_count.r"), -256.0f);
  EXPECT_EQ(value(1, "r0_count.g"), 2.0f);
}

TEST(WriteRegisterExr, MaskedChannelsOnlyAndFloatProfileRaw) {
  TempDir dir;
  RegisterPlane p = Plane({0.125f, 9, 9, -3.5f}, 9, 0);  // .ra under `float`: values are reals
  const std::string path = dir.Path("t.exr");
  ASSERT_EQ(WriteRegisterExr(path, p, /*include_counts=*/true), "");  // no counts under float
  auto img = ReadImage(path, nullptr);
  ASSERT_TRUE(img);
  ASSERT_EQ(img->channels, 2);
  std::vector<float> sorted = img->pixels;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<float>{-3.5f, 0.125f}));
}

TEST(WritePreviewPng, WritesEightBitFile) {
  TempDir dir;
  const std::string path = dir.Path("r0.png");
  ASSERT_EQ(WritePreviewPng(path, Plane({-255, 0, 255, 255}), {-1, 1}), "");
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::UINT8);
  EXPECT_EQ(in->spec().width, 2);  // colour + alpha panel
  uint8_t px[6];
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px));
  EXPECT_EQ(px[0], 0);    // -1
  EXPECT_EQ(px[1], 128);  // 0
  EXPECT_EQ(px[2], 255);  // 1
}

TEST(WritePreviewPng, BadPlane_FailsWithoutFile) {
  TempDir dir;
  RegisterPlane p = Plane({1, 2, 3});  // not 4 values per pixel
  p.width = 1;
  EXPECT_NE(WritePreviewPng(dir.Path("x.png"), p, {0, 1}), "");
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(MakeRegisterPlane, FlattensVec4) {
  RegisterPlane p = MakeRegisterPlane("t1", 1, 2, 3, 4096, {{1, 2, 3, 4}, {5, 6, 7, 8}});
  EXPECT_EQ(p.name, "t1");
  EXPECT_EQ(p.denominator, 4096);
  EXPECT_EQ(p.values, (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(RealValue(p, 1, 2), 7.0f / 4096.0f);
}

}  // namespace
}  // namespace ps1x
