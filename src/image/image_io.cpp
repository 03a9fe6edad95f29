#include "image/image_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "common/atomic_file.h"
#include "image/oiio_util.h"

namespace ps1x {

namespace {

namespace fs = std::filesystem;

// libpng prints "libpng error: ..." on stderr before OIIO reports the same text as an error: while
// a decoder or encoder runs, stderr goes nowhere, so the reason ps1x prints is the one line.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = dup(2);
    int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) dup2(null, 2);
    if (null >= 0) close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      dup2(saved_, 2);
      close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

// OIIO error strings may span lines; a reason is one line.
std::string OneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && (s.back() == ' ' || s.back() == '.')) s.pop_back();
  return s;
}

// Whether OIIO has a reader for the file's extension. OIIO's "extension_list" attribute reads
// "format:ext,ext;format:ext;..." (OIIO 2.4 imageio.h).
bool KnownReaderExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (ext.size() < 2) return false;
  ext = ext.substr(1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::string list = OIIO::get_string_attribute("extension_list");
  size_t pos = 0;
  while (pos < list.size()) {
    size_t end = list.find(';', pos);
    if (end == std::string::npos) end = list.size();
    std::string entry = list.substr(pos, end - pos);
    size_t colon = entry.find(':');
    std::string exts = colon == std::string::npos ? entry : entry.substr(colon + 1);
    size_t p = 0;
    while (p <= exts.size()) {
      size_t q = exts.find(',', p);
      if (q == std::string::npos) q = exts.size();
      if (exts.compare(p, q - p, ext) == 0) return true;
      p = q + 1;
    }
    pos = end + 1;
  }
  return false;
}

// Opens `path` for reading, sorting failures into the reasons a user can act on: the file is
// missing, its format is unknown to OIIO, or it claims a known format but cannot be decoded.
std::unique_ptr<OIIO::ImageInput> OpenForRead(const std::string& path, std::string* reason) {
  // Only regular files of a bounded size reach a decoder (a device or a pipe would never end).
  if (std::string why = CheckRegularInput(path, kMaxImageFileBytes); !why.empty()) {
    *reason = why;
    return nullptr;
  }
  // PNG, TIFF and TGA readers premultiply colour by alpha by default; the hardware sampled the
  // stored bytes, and a dump or golden must read back what was written, so ask for them as stored.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::ImageInput> in;
  {
    QuietStderr quiet;
    in = OIIO::ImageInput::open(path, &config);
  }
  if (in) {
    // The header's dimensions, checked before a single pixel is allocated or decoded.
    const OIIO::ImageSpec& spec = in->spec();
    if (std::string why = CheckImageSize(spec.width, spec.height, std::max(spec.depth, 1));
        !why.empty()) {
      *reason = fmt::format("cannot read '{}': {}", path, why);
      return nullptr;
    }
    return in;
  }
  std::string oiio_error = OneLine(OIIO::geterror());
  if (!KnownReaderExtension(path)) {
    *reason = fmt::format("cannot read '{}': unsupported image format (extension '{}')", path,
                          fs::path(path).extension().string());
  } else {
    *reason = fmt::format("cannot read '{}': corrupt or unreadable file ({})", path,
                          oiio_error.empty() ? "decoder failed" : oiio_error);
  }
  return nullptr;
}

bool IsFloatType(OIIO::TypeDesc t) {
  return t.basetype == OIIO::TypeDesc::FLOAT || t.basetype == OIIO::TypeDesc::HALF ||
         t.basetype == OIIO::TypeDesc::DOUBLE;
}

// 16-bit to 8-bit, rounded to nearest: k8 = round(k16 * 255 / 65535) (the run contract: "16-bit
// rounded to 8").
uint8_t Round16To8(uint16_t v) {
  return static_cast<uint8_t>((static_cast<uint32_t>(v) * 255u + 32767u) / 65535u);
}

// Where each RGBA texel channel comes from for a file with `nchannels` channels: an index into
// the file's channels, or -1 for a constant. Unsigned RGBA follows the usual image convention
// (1 channel = grey, 2 = grey + alpha, 3 = RGB); signed formats take channels in order, because a
// two-channel bump map is (du, dv), not grey + alpha.
struct ChannelSource {
  int from[4];
};

ChannelSource UnsignedSources(int nchannels) {
  static constexpr ChannelSource kByCount[] = {
      {{0, 0, 0, -1}},  // 1: grey, opaque
      {{0, 0, 0, 1}},   // 2: grey + alpha
      {{0, 1, 2, -1}},  // 3: RGB, opaque
      {{0, 1, 2, 3}},   // 4+: RGBA (extra channels ignored)
  };
  return kByCount[std::min(nchannels, 4) - 1];
}

ChannelSource SignedSources(int nchannels) {
  ChannelSource s{{-1, -1, -1, -1}};
  for (int c = 0; c < std::min(nchannels, 4); ++c) s.from[c] = c;
  return s;
}

// Bytes for channels a file does not have. Unsigned: opaque alpha (255), colour never missing
// (grey replicates). Signed: the stored byte for 0 (0x00) in colour and for the largest value
// 127/128 (0x7F) in alpha, the nearest a signed 8-bit channel gets to "1". For V8U8 the sampler
// returns b = a = 1 whatever is stored (common/inputs.h), so these bytes only matter for Q8W8V8U8.
constexpr uint8_t kUnsignedMissing[4] = {0, 0, 0, 255};
constexpr uint8_t kSignedMissing[4] = {0x00, 0x00, 0x00, 0x7F};

// File bytes are unsigned (PNG, TIFF hold unorm data). A signed texel format stores the byte b as
// the signed count b - 128, i.e. the unorm [0,1] range maps onto [-1, 127/128] (the D3DX
// convention for loading a normal/bump map from an ordinary image). Two's complement of b - 128
// is b ^ 0x80.
uint8_t UnsignedToSignedByte(uint8_t b) {
  return static_cast<uint8_t>(b ^ 0x80u);
}

struct FormatRow {
  TexelFormat format;
  const char* name;
  bool is_signed;
  int min_channels;  // channels the file must have
};

// One row per TexelFormat (common/inputs.h).
constexpr FormatRow kFormatRows[] = {
    {TexelFormat::kRgba8, "rgba8", false, 1},
    {TexelFormat::kV8U8, "v8u8", true, 2},          // du, dv
    {TexelFormat::kQ8W8V8U8, "q8w8v8u8", true, 1},  // missing channels as kSignedMissing
};

const FormatRow& RowFor(TexelFormat f) {
  for (const FormatRow& r : kFormatRows) {
    if (r.format == f) return r;
  }
  return kFormatRows[0];
}

}  // namespace

std::string CheckImageSize(long long width, long long height, long long depth) {
  if (width > kMaxImageSide || height > kMaxImageSide || depth > kMaxImageSide)
    return fmt::format("{}x{}{} is larger than the limit of {} pixels per side", width, height,
                       depth > 1 ? fmt::format("x{}", depth) : "", kMaxImageSide);
  if (width * height * depth > kMaxImagePixels)
    return fmt::format("{}x{}{} is {} pixels, more than the limit of {}", width, height,
                       depth > 1 ? fmt::format("x{}", depth) : "", width * height * depth,
                       kMaxImagePixels);
  return {};
}

std::optional<FloatImage> ReadImage(const std::string& path, std::string* reason) {
  std::string local_reason;
  if (!reason) reason = &local_reason;
  auto in = OpenForRead(path, reason);
  if (!in) return std::nullopt;
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
    *reason = fmt::format("cannot read '{}': empty image ({}x{}, {} channels)", path, spec.width,
                          spec.height, spec.nchannels);
    return std::nullopt;
  }
  if (spec.depth > 1) {
    *reason = fmt::format("cannot read '{}': volume images (depth {}) are not supported", path,
                          spec.depth);
    return std::nullopt;
  }
  FloatImage img;
  img.width = spec.width;
  img.height = spec.height;
  img.channels = spec.nchannels;
  img.pixels.resize(static_cast<size_t>(img.width) * img.height * img.channels);
  bool ok;
  {
    QuietStderr quiet;
    ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data());
  }
  if (!ok) {
    std::string e = OneLine(in->geterror());
    *reason = fmt::format("cannot read '{}': corrupt file ({})", path,
                          e.empty() ? "pixel data could not be decoded" : e);
    return std::nullopt;
  }
  in->close();
  return img;
}

std::optional<Texture> ReadTexture(const std::string& path, TexelFormat format,
                                   std::string* reason) {
  std::string local_reason;
  if (!reason) reason = &local_reason;
  const FormatRow& row = RowFor(format);
  auto in = OpenForRead(path, reason);
  if (!in) return std::nullopt;
  const OIIO::ImageSpec& spec = in->spec();
  if (IsFloatType(spec.format)) {
    *reason = fmt::format(
        "cannot use '{}' as a {} texture: it holds {} pixels, and textures are 8-bit "
        "(convert it to an 8- or 16-bit integer image)",
        path, row.name, spec.format.c_str());
    return std::nullopt;
  }
  bool is16 = spec.format.basetype == OIIO::TypeDesc::UINT16;
  if (spec.format.basetype != OIIO::TypeDesc::UINT8 && !is16) {
    *reason = fmt::format(
        "cannot use '{}' as a {} texture: pixel type {} is not 8- or 16-bit "
        "unsigned",
        path, row.name, spec.format.c_str());
    return std::nullopt;
  }
  if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1) {
    *reason = fmt::format("cannot use '{}' as a texture: {}x{}x{} is not a 2D image", path,
                          spec.width, spec.height, spec.depth);
    return std::nullopt;
  }
  if (spec.nchannels < row.min_channels) {
    *reason = fmt::format("cannot use '{}' as a {} texture: it has {} channel(s), {} needed", path,
                          row.name, spec.nchannels, row.min_channels);
    return std::nullopt;
  }
  const size_t count = static_cast<size_t>(spec.width) * spec.height;
  const int nch = spec.nchannels;
  std::vector<uint8_t> file8(count * nch);
  bool ok;
  QuietStderr quiet;
  if (is16) {
    std::vector<uint16_t> file16(count * nch);
    ok = in->read_image(0, 0, 0, nch, OIIO::TypeDesc::UINT16, file16.data());
    std::transform(file16.begin(), file16.end(), file8.begin(), Round16To8);
  } else {
    ok = in->read_image(0, 0, 0, nch, OIIO::TypeDesc::UINT8, file8.data());
  }
  if (!ok) {
    std::string e = OneLine(in->geterror());
    *reason = fmt::format("cannot read '{}': corrupt file ({})", path,
                          e.empty() ? "pixel data could not be decoded" : e);
    return std::nullopt;
  }
  in->close();

  Texture tex;
  tex.type = TextureType::k2D;
  tex.format = format;
  tex.width = spec.width;
  tex.height = spec.height;
  tex.depth = 1;
  tex.label = fs::path(path).filename().string();
  tex.texels.resize(count * 4);
  const ChannelSource src = row.is_signed ? SignedSources(nch) : UnsignedSources(nch);
  const uint8_t* missing = row.is_signed ? kSignedMissing : kUnsignedMissing;
  for (size_t i = 0; i < count; ++i) {
    for (int c = 0; c < 4; ++c) {
      uint8_t v;
      if (src.from[c] < 0) {
        v = missing[c];
      } else {
        uint8_t b = file8[i * nch + src.from[c]];
        v = row.is_signed ? UnsignedToSignedByte(b) : b;
      }
      tex.texels[i * 4 + c] = v;
    }
  }
  return tex;
}

namespace {

struct PixelTypeRow {
  PixelType type;
  OIIO::TypeDesc::BASETYPE oiio;
};
constexpr PixelTypeRow kPixelTypes[] = {
    {PixelType::kUint8, OIIO::TypeDesc::UINT8},
    {PixelType::kHalf, OIIO::TypeDesc::HALF},
    {PixelType::kFloat, OIIO::TypeDesc::FLOAT},
};

OIIO::TypeDesc ToOiio(PixelType t) {
  for (const PixelTypeRow& r : kPixelTypes) {
    if (r.type == t) return r.oiio;
  }
  return OIIO::TypeDesc::FLOAT;
}

}  // namespace

namespace image_detail {

std::string WriteImageWithSpec(const std::string& path, const FloatImage& img, PixelType type,
                               const std::vector<std::string>& channel_names,
                               const std::function<void(OIIO::ImageSpec&)>& adjust) {
  if (img.width <= 0 || img.height <= 0 || img.channels <= 0) {
    return fmt::format("cannot write '{}': empty image ({}x{}, {} channels)", path, img.width,
                       img.height, img.channels);
  }
  const size_t n = static_cast<size_t>(img.width) * img.height * img.channels;
  if (img.pixels.size() != n) {
    return fmt::format("cannot write '{}': {} values given for {}x{}x{}", path, img.pixels.size(),
                       img.width, img.height, img.channels);
  }
  if (!channel_names.empty() && static_cast<int>(channel_names.size()) != img.channels) {
    return fmt::format("cannot write '{}': {} channel names for {} channels", path,
                       channel_names.size(), img.channels);
  }
  {
    auto probe = OIIO::ImageOutput::create(path);
    if (!probe) {
      OIIO::geterror();
      return fmt::format("cannot write '{}': unsupported image format (extension '{}')", path,
                         fs::path(path).extension().string());
    }
  }
  return WriteAtomicWith(path, [&](const std::string& tmp) {
    return EncodeImage(tmp, path, img, type, channel_names, adjust);
  });
}

std::string EncodeImage(const std::string& tmp, const std::string& path, const FloatImage& img,
                        PixelType type, const std::vector<std::string>& channel_names,
                        const std::function<void(OIIO::ImageSpec&)>& adjust) {
  const size_t n = static_cast<size_t>(img.width) * img.height * img.channels;
  QuietStderr quiet;
  auto out = OIIO::ImageOutput::create(tmp);
  if (!out) {
    OIIO::geterror();
    return fmt::format("cannot write '{}': no writer for its extension", path);
  }
  OIIO::ImageSpec spec(img.width, img.height, img.channels, ToOiio(type));
  if (!channel_names.empty()) spec.channelnames = channel_names;
  // The values are stored as given: PNG's writer would otherwise treat them as premultiplied
  // and divide colour by alpha.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (adjust) adjust(spec);
  // 8-bit files hold what an 8-bit render target would: clamp to [0,1], round to nearest
  // (NaN stores 0). Converting here, not in OIIO, keeps the rule in one visible place.
  std::vector<uint8_t> bytes;
  const void* data = img.pixels.data();
  OIIO::TypeDesc data_type = OIIO::TypeDesc::FLOAT;
  if (type == PixelType::kUint8) {
    bytes.resize(n);
    std::transform(img.pixels.begin(), img.pixels.end(), bytes.begin(), [](float v) {
      float c = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
      return static_cast<uint8_t>(std::lround(c * 255.0f));
    });
    data = bytes.data();
    data_type = OIIO::TypeDesc::UINT8;
  }
  // Writers that can encode into memory do (PNG: libpng does not report a failed fwrite, so a
  // full disk would leave a truncated file); the bytes then go to disk with every write checked.
  std::vector<unsigned char> bytes_out;
  std::unique_ptr<OIIO::Filesystem::IOVecOutput> proxy;
  std::vector<unsigned char>* encoded = nullptr;
  if (out->supports("ioproxy")) {
    proxy = std::make_unique<OIIO::Filesystem::IOVecOutput>(bytes_out);
    out->set_ioproxy(proxy.get());
    encoded = &bytes_out;
  }
  if (!out->open(tmp, spec)) {
    return fmt::format("cannot write '{}': {}", path, OneLine(out->geterror()));
  }
  // Writers fall back to a type they support (PNG: float -> uint8) without a word; a register
  // dump or golden must hold what was asked for, so refuse instead.
  if (out->spec().format != spec.format) {
    std::string stored = out->spec().format.c_str();
    // Finish the temp file before it is removed: closing an empty PNG makes libpng print.
    out->write_image(data_type, data);
    out->close();
    return fmt::format(
        "cannot write '{}': {} files cannot hold {} pixels (they would be stored as {}); {}", path,
        out->format_name(), spec.format.c_str(), stored,
        type == PixelType::kUint8 ? "use .png or .tif for 8-bit pixels"
                                  : "use .exr or .tif for float pixels");
  }
  if (!out->write_image(data_type, data)) {
    std::string e = OneLine(out->geterror());
    out->close();
    return fmt::format("cannot write '{}': {}", path, e.empty() ? "write failed" : e);
  }
  if (!out->close()) {
    return fmt::format("cannot write '{}': {}", path, OneLine(out->geterror()));
  }
  if (encoded) {
    if (std::string why = WriteBytes(tmp, encoded->data(), encoded->size()); !why.empty())
      return fmt::format("cannot write '{}': {}", path, why);
  }
  return {};
}

}  // namespace image_detail

std::string WriteImageWithNames(const std::string& path, const FloatImage& img, PixelType type,
                                const std::vector<std::string>& channel_names) {
  return image_detail::WriteImageWithSpec(path, img, type, channel_names, nullptr);
}

std::string WriteImage(const std::string& path, const FloatImage& img, PixelType type) {
  return image_detail::WriteImageWithSpec(path, img, type, {}, nullptr);
}

std::string WriteImageInto(const std::string& file, const std::string& path, const FloatImage& img,
                           PixelType type) {
  if (img.width <= 0 || img.height <= 0 || img.channels <= 0 ||
      img.pixels.size() != static_cast<size_t>(img.width) * img.height * img.channels)
    return fmt::format("cannot write '{}': empty or inconsistent image", path);
  return image_detail::EncodeImage(file, path, img, type, {}, nullptr);
}

}  // namespace ps1x
