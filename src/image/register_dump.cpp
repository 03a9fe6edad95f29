#include "image/register_dump.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "image/oiio_util.h"

namespace ps1x {

namespace {

constexpr char kChannelSuffix[4] = {'r', 'g', 'b', 'a'};
constexpr int kAlpha = 3;

bool Written(const RegisterPlane& p, int c) {
  return (p.mask >> c) & 1u;
}

std::string CheckPlane(const RegisterPlane& p) {
  if (p.width <= 0 || p.height <= 0) {
    return fmt::format("register {}: empty plane ({}x{})", p.name, p.width, p.height);
  }
  if (p.values.size() != static_cast<size_t>(p.width) * p.height * 4) {
    return fmt::format("register {}: {} values for {}x{} pixels x 4 channels", p.name,
                       p.values.size(), p.width, p.height);
  }
  if ((p.mask & 15u) == 0) return fmt::format("register {}: no channel written", p.name);
  return {};
}

}  // namespace

RegisterPlane MakeRegisterPlane(const std::string& name, int width, int height, uint8_t mask,
                                int denominator, const std::vector<glm::vec4>& values) {
  RegisterPlane p;
  p.name = name;
  p.width = width;
  p.height = height;
  p.mask = mask;
  p.denominator = denominator;
  p.values.reserve(values.size() * 4);
  for (const glm::vec4& v : values) {
    for (int c = 0; c < 4; ++c) p.values.push_back(v[c]);
  }
  return p;
}

float RealValue(const RegisterPlane& plane, size_t i, int c) {
  float v = plane.values[i * 4 + c];
  // Counts and denominators are exact in float (< 2^24, docs/design.md decision 2), so one float
  // division is the correctly rounded real value; a double division then a cast could round twice.
  return plane.denominator > 0 ? v / static_cast<float>(plane.denominator) : v;
}

uint8_t PreviewByte(const PreviewMapping& m, float v) {
  if (std::isnan(v)) return 0;
  double t =
      (std::clamp(static_cast<double>(v), static_cast<double>(m.lo), static_cast<double>(m.hi)) -
       m.lo) /
      (static_cast<double>(m.hi) - m.lo);
  return static_cast<uint8_t>(std::lround(255.0 * t));
}

PreviewMapping ChoosePreviewMapping(const RegisterPlane& plane) {
  const size_t n = static_cast<size_t>(plane.width) * plane.height;
  for (size_t i = 0; i < n && i * 4 + 3 < plane.values.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      if (Written(plane, c) && plane.values[i * 4 + c] < 0) return PreviewMapping{-1, 1};
    }
  }
  return PreviewMapping{0, 1};
}

nlohmann::json PreviewMappingJson(const PreviewMapping& m) {
  return {
      {"lo", m.lo},
      {"hi", m.hi},
      {"formula",
       "byte = round(255 * (clamp(v, lo, hi) - lo) / (hi - lo)), ties away from 0, "
       "NaN -> 0; v = count / denominator"},
      {"layout",
       "written r,g,b as RGB (unwritten colour channels 0); written alpha as a grey "
       "panel right of it (image width 2W), or alone (W) when no colour is written"},
  };
}

FloatImage PreviewImage(const RegisterPlane& plane, const PreviewMapping& m) {
  FloatImage img;
  if (!CheckPlane(plane).empty()) return img;
  const bool has_colour = (plane.mask & 7u) != 0;
  const bool has_alpha = Written(plane, kAlpha);
  const int panels = (has_colour ? 1 : 0) + (has_alpha ? 1 : 0);
  img.width = plane.width * panels;
  img.height = plane.height;
  img.channels = 3;
  img.pixels.assign(static_cast<size_t>(img.width) * img.height * 3, 0.0f);
  const int alpha_x0 = has_colour ? plane.width : 0;
  for (int y = 0; y < plane.height; ++y) {
    for (int x = 0; x < plane.width; ++x) {
      const size_t i = static_cast<size_t>(y) * plane.width + x;
      if (has_colour) {
        float* out = &img.pixels[(static_cast<size_t>(y) * img.width + x) * 3];
        for (int c = 0; c < 3; ++c) {
          if (Written(plane, c)) out[c] = PreviewByte(m, RealValue(plane, i, c)) / 255.0f;
        }
      }
      if (has_alpha) {
        float* out = &img.pixels[(static_cast<size_t>(y) * img.width + alpha_x0 + x) * 3];
        const float grey = PreviewByte(m, RealValue(plane, i, kAlpha)) / 255.0f;
        std::fill(out, out + 3, grey);
      }
    }
  }
  return img;
}

std::string WritePreviewPng(const std::string& path, const RegisterPlane& plane,
                            const PreviewMapping& m) {
  if (std::string why = CheckPlane(plane); !why.empty()) {
    return fmt::format("cannot write '{}': {}", path, why);
  }
  return WriteImage(path, PreviewImage(plane, m), PixelType::kUint8);
}

std::string WriteRegisterExr(const std::string& path, const RegisterPlane& plane,
                             bool include_counts) {
  if (std::string why = CheckPlane(plane); !why.empty()) {
    return fmt::format("cannot write '{}': {}", path, why);
  }
  std::vector<int> channels;
  for (int c = 0; c < 4; ++c) {
    if (Written(plane, c)) channels.push_back(c);
  }
  const bool counts = include_counts && plane.denominator > 0;
  const std::string base = plane.name.empty() ? std::string("reg") : plane.name;
  std::vector<std::string> names;
  for (int c : channels) names.push_back(fmt::format("{}.{}", base, kChannelSuffix[c]));
  if (counts) {
    for (int c : channels) names.push_back(fmt::format("{}_count.{}", base, kChannelSuffix[c]));
  }
  FloatImage img;
  img.width = plane.width;
  img.height = plane.height;
  img.channels = static_cast<int>(names.size());
  const size_t n = static_cast<size_t>(plane.width) * plane.height;
  img.pixels.reserve(n * names.size());
  for (size_t i = 0; i < n; ++i) {
    for (int c : channels) img.pixels.push_back(RealValue(plane, i, c));
    if (counts) {
      for (int c : channels) img.pixels.push_back(plane.values[i * 4 + c]);
    }
  }
  const int denominator = plane.denominator;
  return image_detail::WriteImageWithSpec(
      path, img, PixelType::kFloat, names,
      [denominator](OIIO::ImageSpec& spec) { spec.attribute("ps1x:denominator", denominator); });
}

}  // namespace ps1x
