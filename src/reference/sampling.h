// Texture sampling as the reference defines it (docs/arithmetic.md "Inputs"). The GL engines
// reproduce exactly this in GLSL, so every step is integer or a single float operation:
//
// Coordinates are 32-bit floats (real values). Texel rows run from the top row (v = 0) down.
//
// NEAREST, per axis of size N: i = floor(u * N) (float product, then floor), then the wrap
// rule on the integer index.
// BILINEAR (trilinear for volumes), per axis: x = u * N - 0.5 (float), i = floor(x),
// f8 = floor((x - i) * 256) in [0, 255] (the 8-bit position fraction of the filter), weights
// (256 - f8) for texel i and f8 for texel i + 1. The texels (8-bit, signed ones as -128..127)
// are combined as sum(w_i k_i) with integer weights summing to 256^axes, then rounded to
// the nearest 8-bit value, ties up: floor((sum + 256^axes / 2) / 256^axes). Only then is the
// 8-bit result converted to the grid (fixed_point.h TexelValue).
// WRAP: index mod N (non-negative). CLAMP: index clamped to [0, N - 1] (GL CLAMP_TO_EDGE).
//
// 2D textures use (u, v); volumes (u, v, w) with w selecting the slice (depth axis); cube maps
// take a direction (x, y, z): face selection by the major axis as in the GL spec (GL 2.1
// table 3.19; faces +X, -X, +Y, -Y, +Z, -Z stored in that order):
//     +X: sc = -z, tc = -y, ma = x      -X: sc = +z, tc = -y, ma = x
//     +Y: sc = +x, tc = +z, ma = y      -Y: sc = +x, tc = -z, ma = y
//     +Z: sc = +x, tc = -y, ma = z      -Z: sc = -x, tc = -y, ma = z
//     s = (sc / |ma| + 1) / 2,  t = (tc / |ma| + 1) / 2   (float, in this order)
// ties between axes go to x, then y (|x| >= |y| && |x| >= |z| picks x; else |y| >= |z| picks y);
// the zero vector samples face +X at s = t = 0.5. Within a face the sampler clamps to the edge
// whatever its wrap mode (no seamless filtering across faces).
//
// Formats (common/inputs.h): rgba8 gives four unsigned channels; V8U8 gives signed r, g and
// unsigned b = a = 255 (1.0); Q8W8V8U8 four signed channels. An unbound stage (or a texture with
// no texels) samples as opaque black (0, 0, 0, 1) (docs/hardware.md 2.4).
#pragma once

#include <array>
#include <glm/vec3.hpp>

#include "common/inputs.h"
#include "profile/profile.h"
#include "reference/fixed_point.h"

namespace ps1x::ref {

// An 8-bit texel after filtering: channel values 0..255, or -128..127 where is_signed.
struct Texel8 {
  std::array<int, 4> k{0, 0, 0, 255};
  std::array<bool, 4> is_signed{};
};

// Where a sample landed, for traces: the face (cube, else 0), the base texel index per axis
// and the 8-bit fractions (0 for nearest).
struct SampleInfo {
  int face = 0;
  std::array<int, 3> index{};
  std::array<int, 3> fraction{};
};

// Whether a stage has a texture to sample: bound, and its texels cover its size (faces and depth
// included). Otherwise it samples opaque black (docs/hardware.md 2.4).
bool Sampleable(const StageBinding& stage);
Texel8 Sample(const StageBinding& stage, const glm::vec3& coord, SampleInfo* info = nullptr);

// The filtered texel as register values (counts, or reals under `float`).
Vec4d TexelToRegister(const Texel8& texel, const Profile& profile);

// Cube-map face selection and face coordinates (see above). Returns the face index 0..5.
int CubeFace(const glm::vec3& dir, float* s, float* t);

}  // namespace ps1x::ref
