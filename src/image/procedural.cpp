#include "image/procedural.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "common/parse_number.h"

namespace ps1x {
namespace {

bool IsSigned(TexelFormat format) {
  switch (format) {
    case TexelFormat::kRgba8: return false;
    case TexelFormat::kV8U8: return true;
    case TexelFormat::kQ8W8V8U8: return true;
  }
  return false;
}

// The bytes that stand for "black/low", "white/high" and the ramp offset in a format.
struct FormatBytes {
  int low;     // checker even squares
  int high;    // checker odd squares, ramp and checker alpha
  int offset;  // ramp: byte = position + offset
};

FormatBytes BytesFor(TexelFormat format) {
  return IsSigned(format) ? FormatBytes{-128, 127, -128} : FormatBytes{0, 255, 0};
}

// Signed values are stored as their two's-complement byte (common/inputs.h Texture::texels).
uint8_t ToByte(int v) {
  return static_cast<uint8_t>(v & 0xff);
}

Texture MakeTexture(int width, int height, TexelFormat format, std::string label) {
  Texture t;
  t.type = TextureType::k2D;
  t.format = format;
  t.width = width;
  t.height = height;
  t.depth = 1;
  t.texels.assign(static_cast<size_t>(width) * static_cast<size_t>(height) * 4, 0);
  t.label = std::move(label);
  return t;
}

constexpr std::string_view kSolidPrefix = "solid:";
constexpr std::string_view kCheckerPrefix = "checker:";
constexpr std::string_view kRampName = "ramp";

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

}  // namespace

uint8_t QuantizeTexel(float v, TexelFormat format) {
  if (IsSigned(format)) {
    double c = std::clamp(static_cast<double>(v), -1.0, 127.0 / 128.0);
    return ToByte(static_cast<int>(std::floor(c * 128.0 + 0.5)));
  }
  double c = std::clamp(static_cast<double>(v), 0.0, 1.0);
  return ToByte(static_cast<int>(std::floor(c * 255.0 + 0.5)));
}

Texture MakeSolidTexture(const glm::vec4& rgba, TexelFormat format) {
  Texture t = MakeTexture(1, 1, format, "solid");
  for (int c = 0; c < 4; ++c) t.texels[static_cast<size_t>(c)] = QuantizeTexel(rgba[c], format);
  return t;
}

Texture MakeRampTexture(TexelFormat format) {
  Texture t = MakeTexture(kProceduralSize, kProceduralSize, format, std::string(kRampName));
  FormatBytes b = BytesFor(format);
  for (int y = 0; y < kProceduralSize; ++y) {
    for (int x = 0; x < kProceduralSize; ++x) {
      const int texel[4] = {x + b.offset, y + b.offset, 0, b.high};
      size_t base = (static_cast<size_t>(y) * kProceduralSize + static_cast<size_t>(x)) * 4;
      for (int c = 0; c < 4; ++c) t.texels[base + static_cast<size_t>(c)] = ToByte(texel[c]);
    }
  }
  return t;
}

Texture MakeCheckerTexture(int size, TexelFormat format) {
  size = std::max(size, 1);
  Texture t = MakeTexture(kProceduralSize, kProceduralSize, format,
                          std::string(kCheckerPrefix) + std::to_string(size));
  FormatBytes b = BytesFor(format);
  for (int y = 0; y < kProceduralSize; ++y) {
    for (int x = 0; x < kProceduralSize; ++x) {
      int value = ((x / size + y / size) % 2 == 0) ? b.low : b.high;
      const int texel[4] = {value, value, value, b.high};
      size_t base = (static_cast<size_t>(y) * kProceduralSize + static_cast<size_t>(x)) * 4;
      for (int c = 0; c < 4; ++c) t.texels[base + static_cast<size_t>(c)] = ToByte(texel[c]);
    }
  }
  return t;
}

bool IsProceduralSpec(std::string_view spec) {
  return spec == kRampName || StartsWith(spec, kSolidPrefix) || StartsWith(spec, kCheckerPrefix);
}

std::optional<Texture> MakeProceduralTexture(std::string_view spec, TexelFormat format,
                                             std::string* reason) {
  auto fail = [&](std::string_view expected) -> std::optional<Texture> {
    *reason =
        std::string("expected ") + std::string(expected) + ", found '" + std::string(spec) + "'";
    return std::nullopt;
  };
  if (spec == kRampName) return MakeRampTexture(format);
  if (StartsWith(spec, kCheckerPrefix)) {
    int size = 0;
    if (!ParseInt(spec.substr(kCheckerPrefix.size()), 1, kProceduralSize, &size))
      return fail("checker:SIZE with SIZE in 1..256");
    return MakeCheckerTexture(size, format);
  }
  if (StartsWith(spec, kSolidPrefix)) {
    std::string_view rest = spec.substr(kSolidPrefix.size());
    glm::vec4 rgba{0, 0, 0, 0};
    int n = 0;
    while (true) {
      size_t comma = rest.find(',');
      if (n == 4 || !ParseNumber(rest.substr(0, comma), &rgba[n]))
        return fail("solid:r,g,b,a with 4 numbers");
      ++n;
      if (comma == std::string_view::npos) break;
      rest = rest.substr(comma + 1);
    }
    if (n != 4) return fail("solid:r,g,b,a with 4 numbers");
    Texture t = MakeSolidTexture(rgba, format);
    t.label = std::string(spec);
    return t;
  }
  return fail("ramp, solid:r,g,b,a or checker:SIZE");
}

}  // namespace ps1x
