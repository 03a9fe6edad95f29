// A hardware profile is data (docs/design.md decision 1): how one chip quantized and clamped.
// Built-in profiles are a table (profile.cpp); users may load more from JSON.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/diagnostic.h"

namespace ps1x {

enum class Rounding {
  kNearest,   // round to nearest grid step, ties toward +infinity (add half an LSB, then floor:
              // what a two's-complement datapath does when it rounds before shifting)
  kTruncate,  // floor toward -infinity (drop the low bits of a two's-complement value)
};

struct Profile {
  std::string name;           // "nv2x"
  std::string summary;        // one line
  std::string assumptions;    // what is known, what is assumed, with sources (docs/hardware.md)
  std::vector<int> versions;  // ps versions it runs: 11, 12, 13, 14

  // Grid: a register component is an integer count k of steps of 1/grid_denominator.
  // grid_denominator == 0 means `float`: no quantization and no range clamp.
  int grid_denominator = 255;
  int range_min = -256;  // inclusive, in grid counts (nv2x: -256/255)
  int range_max = 255;   // inclusive, in grid counts (nv2x: 1)
  Rounding rounding = Rounding::kNearest;

  // Inputs: textures are 8-bit per channel; colours v# are saturated to [0,1] and carry
  // colour_bits of precision; both are converted to the grid with `rounding`.
  int texture_bits = 8;
  int color_bits = 8;
  bool clamp_constants =
      true;  // constants clamped to [-1,1] (docs/hardware.md 2.1), then quantized

  // NV register combiners' unsigned input mappings floor negative inputs at 0 before
  // _bias, _bx2 and 1-x (docs/hardware.md 6.3, NVRC Table 4).
  bool unsigned_mapping_clamps = false;

  bool IsFloat() const { return grid_denominator == 0; }
  bool Runs(int version) const;
};

// The built-in table: nv2x, r200, d3d8-min, float.
const std::vector<Profile>& BuiltinProfiles();
const Profile* FindBuiltinProfile(const std::string& name);

// Loads a profile from a JSON file (schema in README). On failure returns nullopt and
// diagnostics with codes R0xx naming the key path and the reason.
std::optional<Profile> LoadProfileFile(const std::string& path, Diagnostics* diags);

// A built-in name or a path to a .json file.
std::optional<Profile> ResolveProfile(const std::string& name_or_path, Diagnostics* diags);

// The profile used when none is given: nv2x for ps.1.1-1.3, r200 for ps.1.4.
const Profile& DefaultProfileFor(int version);

// The profile as JSON, in the loader's schema plus derived "step" and "range" (reals).
nlohmann::json ProfileToJson(const Profile& p);

}  // namespace ps1x
