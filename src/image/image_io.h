// Every image read and write goes through OpenImageIO (DEVELOPERS brief). Writes are atomic.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/inputs.h"

namespace ps1x {

// Limits on every image read (README "Limits"): checked from the file's header before any pixel
// is allocated, so a small file claiming 30000x30000 is refused at once.
constexpr long long kMaxImageSide = 16384;            // pixels per side
constexpr long long kMaxImagePixels = 8192LL * 8192;  // width * height (* depth)
constexpr size_t kMaxImageFileBytes = size_t{1} << 30;

// "" if an image of these dimensions is within the limits, else what is wrong ("30000x30000 is
// larger than the limit of 16384 pixels per side").
std::string CheckImageSize(long long width, long long height, long long depth = 1);

// A float image, channels interleaved, row-major from the top row.
struct FloatImage {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;
};

// Reads any OIIO-readable file. Returns nullopt and a one-line reason on failure.
std::optional<FloatImage> ReadImage(const std::string& path, std::string* reason);

// Reads a file as an 8-bit texture the hardware would sample: RGBA8 unless `format`
// asks for a signed format. 8- and 16-bit integer files are converted (16-bit rounded to 8);
// a float file is an error unless the format is a float format (none built in yet).
// Channel mapping: rgba8 reads 1 channel as grey (a = 255), 2 as grey + alpha, 3 as RGB (a = 255);
// signed formats take the file's channels in order (v8u8 needs 2: du, dv) and store the file's
// unsigned byte b as the signed count b - 128 (unorm [0,1] -> [-1, 127/128]); missing signed
// channels store 0, missing alpha 0x7F. Reasons name the file and say what is wrong: missing,
// unsupported format, corrupt, float pixels, too few channels.
std::optional<Texture> ReadTexture(const std::string& path, TexelFormat format,
                                   std::string* reason);

enum class PixelType { kUint8, kHalf, kFloat };

// Writes atomically; the format follows the extension (.png .tif .exr ...). For kUint8, values are
// clamped to [0,1] and rounded to nearest 8-bit (NaN -> 0). A pixel type the format cannot hold
// (float in .png, 8-bit in .exr) is an error, not a silent conversion. Values are stored as given
// (never premultiplied by alpha). Returns an empty string or a one-line reason.
std::string WriteImage(const std::string& path, const FloatImage& img, PixelType type);

// As WriteImage, into `file` directly (a temporary file of an OutputBatch, common/atomic_file.h);
// the format follows `path`'s extension as `file` ends the same way, and messages name `path`.
std::string WriteImageInto(const std::string& file, const std::string& path, const FloatImage& img,
                           PixelType type);

// As WriteImage, naming the channels in the file (EXR keeps them: "r0.r", "t1.g"); empty names
// keep OIIO's defaults (R, G, B, A, ...). The count must match img.channels.
std::string WriteImageWithNames(const std::string& path, const FloatImage& img, PixelType type,
                                const std::vector<std::string>& channel_names);

}  // namespace ps1x
