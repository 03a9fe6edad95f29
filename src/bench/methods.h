// The methods the benchmark compares (README "Speed against error"), each realised for one profile:
// a generated ps.1.x shader with the textures it samples, or a float GLSL pass (the native `pow`
// floor, and Schlick's rational form, which needs a divide ps.1.x does not have).
//
// Every sweep is x = k/255 for the 256 8-bit levels k, read from stage 0 (a 256x1 grey ramp:
// every channel of texel k is k, so x is in every channel of t0/r0). Per-pixel exponents add
// one sweep row per sampled n; the row's n code sits in stage 1's alpha (a 1 x rows texture).
#pragma once

#include <string>
#include <vector>

#include "common/inputs.h"
#include "profile/profile.h"

namespace ps1x::bench {

enum class Family {
  kExact,       // float GLSL pass, pow(x, n): what Wine/DXVK run (the error floor)
  kApprox,      // the article's max(A x + B, 0)^m (docs/technique.md 2-4)
  kLut1d,       // 8-bit table of x^n, dependent read (ps.1.4 texld r1, r0; ps.1.1 texreg2ar)
  kLut2d,       // 8-bit table of x^n over (x, n) for a per-pixel n (ps.1.4)
  kSuccessive,  // squarings plus products (bench/successive.h)
  kSchlick,     // Schlick's x / (n - n x + x)
};
const char* FamilyName(Family f);  // "exact", "approx", "lut1d", "lut2d", "successive", "schlick"

struct TableBinding {
  int stage = 0;
  Texture texture;
};

struct Method {
  std::string id;     // unique: "approx-m8-uniform-qa@nv2x"
  std::string label;  // short, for the chart: "m8 qa"
  Family family = Family::kExact;
  std::string profile;  // "nv2x", "r200", "float"; "native" for float GLSL passes
  bool per_pixel = false;
  int m = 0;                // kApprox
  std::string constants;    // kApprox: "float-fit" or "quant-aware"
  std::string realisation;  // how it runs: "ps.1.4 dependent read", "float GLSL pass", ...
  std::string source;       // citation for methods from the literature
  bool fits = true;         // false: it cannot be built for this profile (see reason)
  std::string reason;
  // ps.1.x realisation (empty for a float GLSL pass).
  std::string shader;
  int version = 0;
  int arithmetic_slots = 0;  // from the validator's staging report
  int texture_stages = 0;
  // float GLSL realisation: an expression in float x and n.
  std::string glsl_expression;
  // The sweep: one row per exponent (a uniform n has one row).
  std::vector<double> ns;
  std::vector<int> n_codes;  // per-pixel: stage 1 alpha byte of each row
  std::vector<TableBinding> tables;
  bool IsGlsl() const { return !glsl_expression.empty(); }
};

struct CatalogOptions {
  double n = 20;  // the uniform exponent
  std::vector<int> ms = {1, 2, 4, 8, 16};
  std::vector<std::string> profiles = {"nv2x", "r200", "float"};
  int per_pixel_rows = 16;  // exponents sampled per per-pixel range (at most)
  int lut2d_step = 1;       // the 2D table's sweep samples n = 1, 1 + step, ... 255
  // Per-pixel designs of `ps1x pow table --per-pixel` (power/design.h), approx family, each
  // over n in [8, 116] on every profile (a float profile has no grid to search: not fitting).
  std::vector<std::string> designs = {"article", "article-opt", "pre2", "pre2-r200", "split"};
  std::vector<Family> families = {Family::kExact, Family::kApprox,     Family::kLut1d,
                                  Family::kLut2d, Family::kSuccessive, Family::kSchlick};
};

// Builds and validates every method for every profile; a method that cannot be built for a
// profile is returned with fits = false and the reason (n above MaxN, more than 8 slots, a
// version the profile does not run).
std::vector<Method> BuildCatalog(const CatalogOptions& options);

// The sweep inputs of a method at `width` x `height`: stage 0 the 256-level ramp, stage 1 the
// per-pixel n codes (rows stretched over the frame), the method's tables, nearest/clamp
// sampling, t# = (u, v). The sweep itself is 256 x ns.size().
ShaderInputs MakeInputs(const Method& method, int width, int height);

// The sweep frame: 256 x ns.size(); pixel (k, row) is x = k/255 with exponent ns[row].
constexpr int kSweepLevels = 256;

// The rendered sphere of the error "over a rendered sphere" (README "Speed against error"): a unit
// sphere filling a side x side frame (radius side/2), seen from V = (0, 0, 1) and lit by the
// directional light L = normalize(-0.4, 0.5, 1) (up and to the left, so the highlight sits off
// centre and the terminator crosses the disc). A covered pixel's x is max(N.H, 0), H =
// normalize(L + V), as the 8-bit level an interpolated colour or a normal map would give
// (round(255 x), ties up); its exponent row runs top to bottom through the method's rows (one
// row for a uniform n), as an exponent map would.
struct SpherePixel {
  bool covered = false;
  int level = 0;  // 0..255
  int row = 0;    // index into Method::ns
};
constexpr int kSphereSide = 128;
std::vector<SpherePixel> SpherePixels(int side, int rows);

// The method's inputs for the sphere frame: the sweep's textures, with every texture coordinate
// set per pixel to the sweep pixel (level, row) that it shows, so each covered pixel runs the
// method on exactly its own x and n; uncovered pixels are outside the coverage mask.
ShaderInputs MakeSphereInputs(const Method& method, const std::vector<SpherePixel>& pixels,
                              int side);

// Schlick's rational approximation of x^n (Graphics Gems IV, 1994), in double.
double Schlick(double x, double n);

}  // namespace ps1x::bench
