// Generates the article's shaders for a given exponent, m and hardware profile: commented
// ps.1.x text with the constants in `def` and the power chain on the alpha (scalar) pipe,
// co-issued with vector work where the layout has some (docs/technique.md sections 3-5).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/diagnostic.h"
#include "power/chain.h"
#include "profile/profile.h"

namespace ps1x::power {

enum class ShaderUse {
  kPlain,  // x = t0.r (stage 0), x^n in every channel of r0; per-pixel A' from stage 1 alpha
  kPhong,  // the article's Listing 14 layout (docs/technique.md 5); per-pixel A' from stage 0 alpha
  kStep,   // smooth conditional: y = sat(x + 1 - threshold)^n, r0.rgb = lerp(low, high, y)
  kSpot,   // spotlight cone falloff: (L . axis)^n times the diffuse term N.L
};
// "plain", "phong", "step", "spot".
std::optional<ShaderUse> ParseShaderUse(const std::string& name);
const char* ShaderUseName(ShaderUse use);
const char* ShaderUseSummary(ShaderUse use);

struct ShaderOptions {
  ShaderUse use = ShaderUse::kPlain;
  std::optional<double> n;  // nullopt: per-pixel exponent (A' from a texture alpha)
  int m = 8;
  ModifierChain chain;  // empty: _x4 on every instruction
  Profile profile;
  int version = 0;        // 11..14; 0: ps.1.4 when the profile runs it, else ps.1.1
  bool optimize = false;  // quantization-aware constants (quantize.h) instead of float fit
  // Per-pixel --optimize: the shared c is optimized over the integers in [n_min, n_max]
  // (0: m and MaxN).
  double n_min = 0, n_max = 0;
  double n_step = 1;  // spacing of the sampled n (the ends are always included)
  // kStep: threshold in (0, 1] and the two colours; kSpot: direction from the surface to the
  // light along the spot axis (normalized here); kPhong: ambient product, LDiff, LSpec.
  double threshold = 0.5;
  std::array<double, 3> high{1, 1, 1}, low{0, 0, 0};
  std::array<double, 3> spot_axis{0, 0, 1};
  std::array<double, 3> ambient{0.1, 0.1, 0.1}, diffuse{1, 1, 1}, specular{1, 1, 1};
  std::array<double, 3> light{1, 1, 1};  // kSpot light colour
  // Per-pixel only: a named design (design.h, "best" included) instead of the article's chain;
  // empty: the article's chain. Designs generate ps.1.1 for --use plain and phong.
  std::string design;
};

struct GeneratedShader {
  std::string text;
  int version = 11;
  int arithmetic_slots = 0;
  int texture_stages = 0;
  double max_n = 0;
  double c = 0;                     // per-pixel: the c#.a constant written (K^(-1/m) or optimized)
  double a_prime = 0, b_prime = 0;  // uniform: the def constants written
  double fit_error = 0;             // exact arithmetic
  double quantized_error = 0;       // the chain on 8-bit x as the profile computes it (uniform:
                                    // for this n; per-pixel: worst over [n_min, n_max])
  double float_fit_quantized_error = 0;
  std::string design;   // the design's name when one was asked for
  int64_t c_count = 0;  // designs: the shared c in grid counts
};

// The exponents a per-pixel material is searched over: lo, every step from ceil(lo) up to hi,
// and hi.
std::vector<double> PerPixelExponents(double lo, double hi, double step);

// T040 n outside [m, MaxN], T041 out of slots or stages, T042 version/profile/chain mismatch,
// plus Fit's and MaxN's codes. Never throws.
std::optional<GeneratedShader> GeneratePowerShader(const ShaderOptions& options,
                                                   Diagnostics* diags);
// The per-pixel shader of options.design (design_shader.cpp): T043 unknown design or a use
// other than plain and phong, T041 out of slots, plus SearchDesign's codes.
std::optional<GeneratedShader> GenerateDesignShader(const ShaderOptions& options,
                                                    Diagnostics* diags);

}  // namespace ps1x::power
