#include "image/image_io.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "image/test_util.h"

namespace ps1x {
namespace {

namespace fs = std::filesystem;

// Writes raw integer pixels with OIIO directly, so the reader is checked against a writer that is
// not ps1x's own.
void WriteRaw(const std::string& path, int w, int h, int nch, OIIO::TypeDesc type,
              const void* data) {
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(w, h, nch, type);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // store the bytes as given
  ASSERT_TRUE(out->open(path, spec));
  ASSERT_TRUE(out->write_image(type, data));
  ASSERT_TRUE(out->close());
}

TEST(ReadImage, MissingFile_SaysNoSuchFile) {
  TempDir dir;
  std::string reason;
  EXPECT_FALSE(ReadImage(dir.Path("nope.png"), &reason));
  EXPECT_NE(reason.find("no such file"), std::string::npos) << reason;
  EXPECT_NE(reason.find("nope.png"), std::string::npos) << reason;
  EXPECT_EQ(reason.find('\n'), std::string::npos);
}

TEST(ReadImage, CorruptPng_SaysCorrupt) {
  TempDir dir;
  std::string p = dir.Path("bad.png");
  std::ofstream(p) << "this is not a png";
  std::string reason;
  EXPECT_FALSE(ReadImage(p, &reason));
  EXPECT_NE(reason.find("corrupt"), std::string::npos) << reason;
  EXPECT_EQ(reason.find('\n'), std::string::npos);
}

TEST(ReadImage, UnknownExtension_SaysUnsupported) {
  TempDir dir;
  std::string p = dir.Path("x.notanimage");
  std::ofstream(p) << "hello";
  std::string reason;
  EXPECT_FALSE(ReadImage(p, &reason));
  EXPECT_NE(reason.find("unsupported image format"), std::string::npos) << reason;
}

TEST(ReadImage, EightBitPng_ReadsKOver255) {
  TempDir dir;
  std::string p = dir.Path("a.png");
  const uint8_t px[] = {0, 1, 128, 255, 254, 3};  // 3x1 grey + alpha: no premultiplication
  WriteRaw(p, 3, 1, 2, OIIO::TypeDesc::UINT8, px);
  std::string reason;
  auto img = ReadImage(p, &reason);
  ASSERT_TRUE(img) << reason;
  EXPECT_EQ(img->width, 3);
  EXPECT_EQ(img->height, 1);
  EXPECT_EQ(img->channels, 2);
  for (int i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(img->pixels[i], px[i] / 255.0f) << i;
}

TEST(WriteImage, ExrFloat_RoundTripsExactly) {
  TempDir dir;
  FloatImage img{2, 2, 3, {}};
  // Values no 8- or 16-bit format holds, plus a negative and an out-of-range one.
  img.pixels = {0.1f, -0.75f, 3.5f, 1.0f / 3, 1e-7f, -8.0f, 0, 1, 2, 255.0f / 256, -1, 0.5f};
  std::string p = dir.Path("f.exr");
  ASSERT_EQ(WriteImage(p, img, PixelType::kFloat), "");
  std::string reason;
  auto back = ReadImage(p, &reason);
  ASSERT_TRUE(back) << reason;
  EXPECT_EQ(back->pixels, img.pixels);
}

TEST(WriteImage, Uint8_ClampsAndRoundsToNearest) {
  TempDir dir;
  FloatImage img{6, 1, 1, {}};
  // 0.5/255 is a tie and rounds away from zero (lround); 1.49/255 rounds down.
  img.pixels = {-0.5f, 0.5f / 255, 1.49f / 255, 128.0f / 255, 2.0f, NAN};
  std::string p = dir.Path("u.png");
  ASSERT_EQ(WriteImage(p, img, PixelType::kUint8), "");
  auto in = OIIO::ImageInput::open(p);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::UINT8);
  uint8_t got[6];
  ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT8, got));
  const uint8_t want[6] = {0, 1, 1, 128, 255, 0};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(got[i], want[i]) << i;
}

TEST(WriteImage, Half_StoresHalfType) {
  TempDir dir;
  FloatImage img{1, 1, 1, {0.25f}};
  std::string p = dir.Path("h.exr");
  ASSERT_EQ(WriteImage(p, img, PixelType::kHalf), "");
  auto in = OIIO::ImageInput::open(p);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::HALF);
}

TEST(WriteImage, UnknownExtension_FailsAndLeavesNoFile) {
  TempDir dir;
  FloatImage img{1, 1, 1, {0.25f}};
  std::string p = dir.Path("x.notanimage");
  std::string why = WriteImage(p, img, PixelType::kFloat);
  EXPECT_NE(why.find("unsupported image format"), std::string::npos) << why;
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(WriteImage, FloatIntoPng_FailsAndLeavesNoFile) {
  TempDir dir;
  FloatImage img{1, 1, 1, {0.25f}};
  std::string why = WriteImage(dir.Path("f.png"), img, PixelType::kFloat);
  EXPECT_NE(why.find("cannot hold float"), std::string::npos) << why;
  EXPECT_TRUE(fs::is_empty(dir.path()));
  EXPECT_EQ(WriteImage(dir.Path("f.tif"), img, PixelType::kFloat), "");  // TIFF holds float
}

TEST(WriteImage, BadSize_FailsAndLeavesNoFile) {
  TempDir dir;
  FloatImage img{2, 2, 1, {0.25f}};  // 1 value for 4 pixels
  std::string why = WriteImage(dir.Path("x.png"), img, PixelType::kUint8);
  EXPECT_NE(why.find("values given"), std::string::npos) << why;
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(WriteImage, UnwritableDirectory_FailsAndLeavesNoFile) {
  TempDir dir;
  FloatImage img{1, 1, 1, {0.25f}};
  std::string why = WriteImage(dir.Path("no/such/dir/x.png"), img, PixelType::kUint8);
  EXPECT_FALSE(why.empty());
  EXPECT_EQ(why.find('\n'), std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(WriteImage, ReplacesExistingFileAtomically) {
  TempDir dir;
  std::string p = dir.Path("r.exr");
  ASSERT_EQ(WriteImage(p, FloatImage{1, 1, 1, {1.0f}}, PixelType::kFloat), "");
  ASSERT_EQ(WriteImage(p, FloatImage{1, 1, 1, {2.0f}}, PixelType::kFloat), "");
  auto back = ReadImage(p, nullptr);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->pixels[0], 2.0f);
  int files = 0;
  for (auto& e : fs::directory_iterator(dir.path())) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1);  // no temp file left beside it
}

TEST(WriteImageWithNames, ExrKeepsChannelNames) {
  TempDir dir;
  std::string p = dir.Path("n.exr");
  FloatImage img{1, 1, 2, {1, 2}};
  ASSERT_EQ(WriteImageWithNames(p, img, PixelType::kFloat, {"r0.r", "r0.g"}), "");
  auto in = OIIO::ImageInput::open(p);
  ASSERT_TRUE(in);
  ASSERT_EQ(in->spec().nchannels, 2);
  EXPECT_EQ(in->spec().channelnames[0], "r0.r");
  EXPECT_EQ(in->spec().channelnames[1], "r0.g");
}

TEST(ReadTexture, Rgba8FromRgbPng_OpaqueAlpha) {
  TempDir dir;
  std::string p = dir.Path("rgb.png");
  const uint8_t px[] = {10, 20, 30, 200, 100, 0};  // 2x1 RGB
  WriteRaw(p, 2, 1, 3, OIIO::TypeDesc::UINT8, px);
  std::string reason;
  auto t = ReadTexture(p, TexelFormat::kRgba8, &reason);
  ASSERT_TRUE(t) << reason;
  EXPECT_EQ(t->width, 2);
  EXPECT_EQ(t->height, 1);
  EXPECT_EQ(t->format, TexelFormat::kRgba8);
  EXPECT_EQ(t->label, "rgb.png");
  const std::vector<uint8_t> want = {10, 20, 30, 255, 200, 100, 0, 255};
  EXPECT_EQ(t->texels, want);
}

TEST(ReadTexture, Rgba8FromGreyPng_ReplicatesGrey) {
  TempDir dir;
  std::string p = dir.Path("g.png");
  const uint8_t px[] = {7, 250};
  WriteRaw(p, 1, 2, 1, OIIO::TypeDesc::UINT8, px);
  auto t = ReadTexture(p, TexelFormat::kRgba8, nullptr);
  ASSERT_TRUE(t);
  const std::vector<uint8_t> want = {7, 7, 7, 255, 250, 250, 250, 255};
  EXPECT_EQ(t->texels, want);
}

TEST(ReadTexture, SixteenBit_RoundsToNearest8) {
  TempDir dir;
  std::string p = dir.Path("w.png");
  // k8 = round(k16 * 255 / 65535): 257 -> 1 exactly; 128 -> 0.498 -> 0; 129 -> 0.502 -> 1;
  // 65535 -> 255; 32896 (= 128 * 257) -> 128.
  const uint16_t px[] = {257, 128, 129, 65535, 32896};
  WriteRaw(p, 5, 1, 1, OIIO::TypeDesc::UINT16, px);
  auto t = ReadTexture(p, TexelFormat::kRgba8, nullptr);
  ASSERT_TRUE(t);
  const uint8_t want[] = {1, 0, 1, 255, 128};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(t->texels[i * 4], want[i]) << i;
}

TEST(ReadTexture, V8U8_MapsUnsignedByteToSignedCount) {
  TempDir dir;
  std::string p = dir.Path("bump.png");
  // unorm bytes 0, 128, 255 mean signed counts -128, 0, 127 (two's complement 0x80, 0x00, 0x7F).
  const uint8_t px[] = {0, 128, 255, 64};  // 2x1, 2 channels (du, dv)
  WriteRaw(p, 2, 1, 2, OIIO::TypeDesc::UINT8, px);
  std::string reason;
  auto t = ReadTexture(p, TexelFormat::kV8U8, &reason);
  ASSERT_TRUE(t) << reason;
  EXPECT_EQ(t->format, TexelFormat::kV8U8);
  EXPECT_EQ(static_cast<int8_t>(t->texels[0]), -128);
  EXPECT_EQ(static_cast<int8_t>(t->texels[1]), 0);
  EXPECT_EQ(static_cast<int8_t>(t->texels[4]), 127);
  EXPECT_EQ(static_cast<int8_t>(t->texels[5]), 64 - 128);
}

TEST(ReadTexture, V8U8FromOneChannel_FailsNamingChannels) {
  TempDir dir;
  std::string p = dir.Path("one.png");
  const uint8_t px[] = {1};
  WriteRaw(p, 1, 1, 1, OIIO::TypeDesc::UINT8, px);
  std::string reason;
  EXPECT_FALSE(ReadTexture(p, TexelFormat::kV8U8, &reason));
  EXPECT_NE(reason.find("channel"), std::string::npos) << reason;
}

TEST(ReadTexture, FloatFile_IsAnError) {
  TempDir dir;
  std::string p = dir.Path("f.exr");
  ASSERT_EQ(WriteImage(p, FloatImage{1, 1, 4, {0, 0, 0, 1}}, PixelType::kHalf), "");
  std::string reason;
  EXPECT_FALSE(ReadTexture(p, TexelFormat::kRgba8, &reason));
  EXPECT_NE(reason.find("half"), std::string::npos) << reason;
  EXPECT_NE(reason.find("8-bit"), std::string::npos) << reason;
  EXPECT_EQ(reason.find('\n'), std::string::npos);
}

TEST(ReadTexture, MissingFile_SaysNoSuchFile) {
  TempDir dir;
  std::string reason;
  EXPECT_FALSE(ReadTexture(dir.Path("none.png"), TexelFormat::kRgba8, &reason));
  EXPECT_NE(reason.find("no such file"), std::string::npos) << reason;
}

}  // namespace
}  // namespace ps1x
