// Every image read and write goes through OpenImageIO (DEVELOPERS brief). Writes are atomic.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/inputs.h"

namespace ps1x {

// A float image, channels interleaved, row-major from the top row.
struct FloatImage {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;
};

// Reads any OIIO-readable file. Returns nullopt and a one-line reason on failure.
std::optional<FloatImage> ReadImage(const std::string& path, std::string* reason);

// Reads a file as an 8-bit texture the hardware would sample (issue 3): RGBA8 unless `format`
// asks for a signed format. 8- and 16-bit integer files are converted (16-bit rounded to 8);
// a float file is an error unless the format is a float format (none built in yet).
std::optional<Texture> ReadTexture(const std::string& path, TexelFormat format, std::string* reason);

enum class PixelType { kUint8, kHalf, kFloat };

// Writes atomically; the format follows the extension (.png .tif .exr ...). For kUint8, values are
// clamped to [0,1] and rounded to nearest 8-bit. Returns an empty string or a one-line reason.
std::string WriteImage(const std::string& path, const FloatImage& img, PixelType type);

}  // namespace ps1x
