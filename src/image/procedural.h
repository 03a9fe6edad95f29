// Procedural textures of the `ps1x run` input contract: `solid:r,g,b,a`, `ramp`,
// `checker:SIZE`. They are what the hardware sampled: 8-bit texels (common/inputs.h Texture),
// so the reference and the GL engines read the same bytes.
//
// Unsigned format (rgba8), byte k means k/255:
//   solid:r,g,b,a  1x1, each value clamped to [0,1], byte = floor(v*255 + 0.5)
//   ramp           256x256, texel (x, y) = (x, y, 0, 255): red = column, green = row
//   checker:SIZE   256x256, SIZE-texel squares, rgb 0 where (x/SIZE + y/SIZE) is even (so the
//                  top-left square is black) and 255 where it is odd; alpha 255
// Signed formats (v8u8, q8w8v8u8), two's-complement byte s means s/128 (docs/hardware.md 2.4):
//   solid:r,g,b,a  each value clamped to [-1, 127/128], s = floor(v*128 + 0.5)
//   ramp           texel (x, y) = (x-128, y-128, 0, 127): the whole signed range left to right
//   checker:SIZE   -128 on the even squares, 127 on the odd ones; alpha 127
#pragma once

#include <glm/vec4.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "common/inputs.h"

namespace ps1x {

constexpr int kProceduralSize = 256;  // ramp and checker are 256x256

Texture MakeSolidTexture(const glm::vec4& rgba, TexelFormat format = TexelFormat::kRgba8);
Texture MakeRampTexture(TexelFormat format = TexelFormat::kRgba8);
// `size` >= 1 (sizes of 256 and more give one black square).
Texture MakeCheckerTexture(int size, TexelFormat format = TexelFormat::kRgba8);

// True when `spec` names a procedural texture ("ramp", "solid:...", "checker:..."); anything
// else is a file path (write "./ramp" for a file called ramp).
bool IsProceduralSpec(std::string_view spec);

// Builds the texture a procedural spec names. On a malformed spec returns nullopt and a reason
// saying what was expected and what was found, e.g. "expected checker:SIZE with SIZE in 1..256,
// found 'checker:0'".
std::optional<Texture> MakeProceduralTexture(std::string_view spec, TexelFormat format,
                                             std::string* reason);

// The byte that value `v` becomes in `format` (the rules above); exposed for tests and scenes.
uint8_t QuantizeTexel(float v, TexelFormat format);

}  // namespace ps1x
