// Register dumps (`--dump`): each register a stage wrote, as an EXR holding the exact
// values and an 8-bit PNG preview whose mapping is data the manifest records. Takes plain floats
// plus a grid denominator, so this module does not depend on src/reference: a RunResult's
// RegisterImage converts with MakeRegisterPlane(reg name, w, h, mask, run.grid_denominator,
// values).
#pragma once

#include <cstdint>
#include <glm/vec4.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "image/image_io.h"

namespace ps1x {

// One register over the frame: 4 channels (r, g, b, a) per pixel, interleaved, top row first.
struct RegisterPlane {
  std::string name;  // "r0", "t1": prefixes the EXR channel names ("r0.r")
  int width = 0, height = 0;
  uint8_t mask = 15;          // bit c set: channel c holds values (r = 1, g = 2, b = 4, a = 8)
  int denominator = 0;        // > 0: values are grid counts, real = count / denominator; 0: reals
  std::vector<float> values;  // 4 * width * height
};

RegisterPlane MakeRegisterPlane(const std::string& name, int width, int height, uint8_t mask,
                                int denominator, const std::vector<glm::vec4>& values);

// Real value of channel c of pixel i: count / denominator as one float32 division (correctly
// rounded, so every engine's dump of the same counts is the same float), or the raw float.
float RealValue(const RegisterPlane& plane, size_t i, int c);

// How a preview byte is made from a real value v: byte = round(255 * (clamp(v, lo, hi) - lo) /
// (hi - lo)), ties away from zero; NaN -> 0. [0,1] is the identity 8-bit mapping; [-1,1] puts 0
// at byte 128 (127.5 rounded up), -1 at 0 and +1 at 255, so negative values stay visible.
struct PreviewMapping {
  float lo = 0, hi = 1;
  friend bool operator==(const PreviewMapping& a, const PreviewMapping& b) {
    return a.lo == b.lo && a.hi == b.hi;
  }
};

uint8_t PreviewByte(const PreviewMapping& m, float v);

// [-1,1] when any written channel holds a negative value, else [0,1]. Values beyond the mapping
// (e.g. |v| > 1 under a [-8,8] profile) clip in the preview only; the EXR keeps them.
PreviewMapping ChoosePreviewMapping(const RegisterPlane& plane);

// {"lo": -1, "hi": 1, "formula": "...", "layout": "..."}: what a manifest records per preview.
nlohmann::json PreviewMappingJson(const PreviewMapping& m);

// The preview as an image of bytes / 255 (exact in float), ready for WriteImage(kUint8) or a
// contact sheet. Layout: written colour channels as RGB (unwritten colour channels are byte 0);
// a written alpha is shown as a grey panel to the right (width 2W), because PNG alpha would make
// pixels with a = 0 invisible; a register with only alpha written is a W x H grey image.
FloatImage PreviewImage(const RegisterPlane& plane, const PreviewMapping& m);

// Writes PreviewImage(plane, m) as an 8-bit file (PNG by extension), atomically.
std::string WritePreviewPng(const std::string& path, const RegisterPlane& plane,
                            const PreviewMapping& m);

// Writes the written channels as float32, named "<name>.r" ... (EXR layers), holding the real
// values; with include_counts and a grid profile, also "<name>_count.r" ... holding the counts.
// The file carries the attribute "ps1x:denominator" (int). Atomic; returns "" or a reason.
std::string WriteRegisterExr(const std::string& path, const RegisterPlane& plane,
                             bool include_counts);

}  // namespace ps1x
