// What a scene or `ps1x run` supplies to a shader (docs/design.md "Data flow"): per-pixel
// interpolated colours v# and texture coordinates t#, a coverage mask, bound textures with sampler
// state, constants and bump-environment matrices. Every engine (reference, multipass, fused)
// consumes exactly this, so they agree bit for bit on scenes as on full-screen quads.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec4.hpp>
#include <string>
#include <vector>

namespace ps1x {

constexpr int kMaxTextureStages = 6;  // ps.1.4 has 6; ps.1.1-1.3 use 4
constexpr int kMaxConstants = 8;
constexpr int kMaxColors = 2;

enum class TextureType { k2D, kCube, kVolume };

// Texel formats as the hardware sampled them (rgba8 default, signed V8U8, Q8W8V8U8).
enum class TexelFormat {
  kRgba8,     // unsigned 8-bit: k/255 in [0,1]
  kV8U8,      // signed 8-bit two channels (du, dv): k/128 in [-1, 127/128]; b = a = 1
  kQ8W8V8U8,  // signed 8-bit four channels: k/128
};

enum class Filter { kNearest, kLinear };
enum class Wrap { kWrap, kClamp };

struct Texture {
  TextureType type = TextureType::k2D;
  TexelFormat format = TexelFormat::kRgba8;
  int width = 0, height = 0, depth = 1;  // cube: 6 faces of width x height, stored face-major
  // Raw 8-bit channel values, 4 per texel (r,g,b,a), row-major from the top row; signed formats
  // store the two's-complement byte. Size = 4 * width * height * depth (* 6 for cube).
  std::vector<uint8_t> texels;
  std::string label;  // where it came from ("ramp", "solid:1,0,0,1", a file name)
};

struct Sampler {
  Filter filter = Filter::kNearest;
  Wrap wrap = Wrap::kWrap;
};

// Bump-environment matrix and luminance of a stage (D3DTSS_BUMPENVMAT00..11, LSCALE, LOFFSET).
struct BumpEnv {
  float m00 = 0, m01 = 0, m10 = 0, m11 = 0;
  float lscale = 1, loffset = 0;
};

struct StageBinding {
  bool bound = false;  // an unbound stage samples opaque black (0,0,0,1) (docs/hardware.md 2.4)
  Texture texture;
  Sampler sampler;
  BumpEnv bumpenv;
  // D3DTSS_TEXTURETRANSFORMFLAGS = D3DTTFF_PROJECTED | D3DTTFF_COUNTn: 0 = not projected, n in
  // 2..4 = `tex` divides the first n-1 coordinates by the n-th (ps.1.1-1.3; ps.1.4 ignores it).
  int projected = 0;
};

// Per-pixel inputs, row-major from the top-left pixel (x right, y down).
struct PixelInputs {
  int width = 0, height = 0;
  std::array<std::vector<glm::vec4>, kMaxColors> color;            // v0, v1 before saturation
  std::array<std::vector<glm::vec4>, kMaxTextureStages> texcoord;  // TC(0..5), float
  std::vector<uint8_t> coverage;     // 1 = run the shader here; empty = every pixel covered
  glm::vec4 background{0, 0, 0, 0};  // r0 value of uncovered pixels
};

struct ShaderInputs {
  PixelInputs pixels;
  std::array<glm::vec4, kMaxConstants> constants{};  // API-set values (before any clamp)
  std::array<bool, kMaxConstants> constant_set{};    // true: overrides the shader's def
  std::array<StageBinding, kMaxTextureStages> stages;
};

// An input given as ORIGIN + u*DU + v*DV with u = (x+0.5)/W, v = (y+0.5)/H (README "ps1x run").
struct AffineInput {
  glm::vec4 origin{0, 0, 0, 0};
  glm::vec4 du{0, 0, 0, 0};
  glm::vec4 dv{0, 0, 0, 0};
};

// Fills a W*H plane from an affine description.
std::vector<glm::vec4> EvaluateAffine(const AffineInput& a, int width, int height);

}  // namespace ps1x
