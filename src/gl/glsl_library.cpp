#include "gl/glsl_library.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>

#include "ps1x_glsl/embedded.h"

namespace ps1x::gl {

namespace {

// Helper files in docs/arithmetic.md order (CONTRIBUTING.md style rule 4: same order as the C++).
constexpr std::string_view kQuantizedHelpers[] = {
    "fetch.glsl",        // register fetch at texel centres
    "int.glsl",          // exact integer tools
    "wide.glsl",         // wide numerators (step 4's exact products)
    "modifiers.glsl",    // steps 2-3
    "ops.glsl",          // step 4
    "round.glsl",        // steps 5-6
    "result.glsl",       // steps 7-8
    "write_mask.glsl",   // step 9
    "sampling.glsl",     // texture inputs (docs/arithmetic.md "Inputs")
    "texture_ops.glsl",  // texture-addressing values: reals, stores (docs/hardware.md 7.1)
};
constexpr std::string_view kFloatHelpers[] = {
    "fetch.glsl",        // register fetch at texel centres
    "int.glsl",          // exact integer tools (sampling)
    "float.glsl",        // steps 3-7 on reals
    "write_mask.glsl",   // step 9
    "sampling.glsl",     // texture inputs (docs/arithmetic.md "Inputs")
    "texture_ops.glsl",  // texture-addressing values: reals, stores (docs/hardware.md 7.1)
};

void Append(std::string* out, std::string_view file) {
  *out += fmt::format("// ---- glsl/{} ----\n", file);
  *out += GlslFile(file);
  *out += '\n';
}

}  // namespace

std::string_view GlslFile(std::string_view name) {
  for (const auto& f : embedded::kFiles)
    if (f.name == name) return f.text;
  return {};
}

std::string ProfileDefines(const Profile& profile) {
  if (profile.IsFloat()) return "#define PS_FLOAT 1\n";
  return fmt::format(
      "#define PS_D {}\n#define PS_RANGE_MIN {}\n#define PS_RANGE_MAX {}\n"
      "#define PS_NEAREST {}\n#define PS_NV_CLAMPS {}\n",
      profile.grid_denominator, profile.range_min, profile.range_max,
      profile.rounding == Rounding::kNearest ? 1 : 0, profile.unsigned_mapping_clamps ? 1 : 0);
}

std::string FragmentPrelude(const Profile& profile) {
  std::string out = fmt::format("#version 120\n// ps1x profile {}\n", profile.name);
  // `precise` (GL_ARB_gpu_shader5, accepted by Mesa and GPU drivers in a 1.20 shader) keeps the
  // compiler from contracting a * b + c into a fused multiply-add or rewriting a lerp, so that
  // the float steps (the `float` profile, texture addressing) are the reference's
  // (docs/design.md pitfall 3). Without the extension PS_PRECISE is empty.
  out +=
      "#extension GL_ARB_gpu_shader5 : enable\n#ifdef GL_ARB_gpu_shader5\n"
      "#define PS_PRECISE precise\n#else\n#define PS_PRECISE\n#endif\n";
  out += ProfileDefines(profile);
  if (profile.IsFloat()) {
    for (std::string_view f : kFloatHelpers) Append(&out, f);
  } else {
    for (std::string_view f : kQuantizedHelpers) Append(&out, f);
  }
  return out;
}

std::string FullScreenVertexShader() {
  return std::string(GlslFile("fullscreen.vert"));
}

bool GlArithmeticExact(const Profile& p, std::string* why) {
  if (p.IsFloat()) return true;
  const int64_t d = p.grid_denominator;
  const int64_t w = 2 * d;
  if (d < 1 || d > 8192) {
    *why = fmt::format(
        "profile {}: the GL helpers need 1 <= D <= 8192 (4 W^2 < 2^31), found D = {}", p.name, d);
    return false;
  }
  // Largest count magnitude a source can hold: the range, constants and inputs (|c| <= 1).
  const int64_t k = std::max<int64_t>({std::llabs(p.range_min), std::llabs(p.range_max), d});
  // Largest modified half-step: every source modifier at once (docs/arithmetic.md step 3).
  const int64_t h = 8 * k + 4 * d;
  const int64_t q = h / w + 1;                         // quotient limb of a factor
  const int64_t b = 8 * q * w + 4 * w;                 // dp4: four (qx ry + rx qy), plus c's carry
  const int64_t a = 16 * (4 * q * q + b / w + 1) + 8;  // after the shift's scaling
  const int64_t c = 4 * w * w;                         // dp4: four rx ry
  const int64_t x = 64 * (h * h / w) + 16;             // round.glsl's a W + b: 2 up 4 h^2 / W
  const int64_t limit = int64_t{1} << 31;
  if (c >= limit || b >= limit || a >= limit || x >= limit || 2 * h >= limit) {
    *why = fmt::format(
        "profile {}: values up to {} half-steps overflow the GL helpers' 32-bit limbs", p.name, h);
    return false;
  }
  return true;
}

}  // namespace ps1x::gl
