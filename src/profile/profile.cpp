#include "profile/profile.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "common/atomic_file.h"
#include "common/json_scan.h"

namespace ps1x {

bool Profile::Runs(int version) const {
  return std::find(versions.begin(), versions.end(), version) != versions.end();
}

namespace {

// The built-in profiles, one row each. Facts and their sources are in docs/hardware.md
// sections 7.1 and 8; what is not confirmed is said so in `assumptions`.
std::vector<Profile> MakeBuiltins() {
  std::vector<Profile> p;
  {
    Profile nv;
    nv.name = "nv2x";
    nv.summary = "GeForce3/4 Ti register combiners: 9-bit signed, step 1/255, range [-256/255, 1]";
    nv.assumptions =
        "Known: combiner maths is 9-bit signed fixed point, 1.0 = 255, lowest -256 "
        "(NV_register_combiners, docs/hardware.md 8); outputs clamp to [-1,1] at every stage; "
        "unsigned input mappings floor negatives at 0 before _bias, _bx2 and 1-x (NVRC Table 4, "
        "6.3). Assumed (UNCONFIRMED): round to nearest with ties up (NV20 rounding mode unknown); "
        "products are exact before one rounding; _sat clamps to [0,1] after the shift.";
    nv.versions = {11, 12, 13};
    nv.grid_denominator = 255;
    nv.range_min = -256;
    nv.range_max = 255;
    nv.rounding = Rounding::kNearest;
    nv.unsigned_mapping_clamps = true;
    p.push_back(nv);
  }
  {
    Profile r;
    r.name = "r200";
    r.summary = "Radeon 8500 ATI fragment shader: range [-8, 8], step 1/4096 (assumed)";
    r.assumptions =
        "Known: internal range [-8,8] (ATI_fragment_shader), MaxPixelShaderValue >= 8 for "
        "ps.1.4 (DDK); source modifiers apply exactly. Assumed (UNCONFIRMED): 12 fractional bits "
        "(step 1/4096; a 16-bit s3.12 format is claimed but not verified), round to nearest with "
        "ties up.";
    r.versions = {11, 12, 13, 14};
    r.grid_denominator = 4096;
    r.range_min = -8 * 4096;
    r.range_max = 8 * 4096;
    r.rounding = Rounding::kNearest;
    r.unsigned_mapping_clamps = false;
    p.push_back(r);
  }
  {
    Profile d;
    d.name = "d3d8-min";
    d.summary = "The DirectX 8 minimum: 8 fractional bits (step 1/256), range [-1, 1]";
    d.assumptions =
        "Known: DX8 guarantees at least 8 bits of intermediate precision and a range of at "
        "least [-1,1] (D80, DDK). Assumed: exactly 8 binary fractional bits, round to nearest "
        "with ties up, exact source modifiers. On this grid 0.5 is representable, so cnd's "
        "'> 0.5' and NV's '>= 0.5' differ at exactly 0.5 (docs/hardware.md 7).";
    d.versions = {11, 12, 13, 14};
    d.grid_denominator = 256;
    d.range_min = -256;
    d.range_max = 256;
    d.rounding = Rounding::kNearest;
    p.push_back(d);
  }
  {
    Profile f;
    f.name = "float";
    f.summary =
        "No quantization or range clamp (what Wine and DXVK run); constants, colours, _sat kept";
    f.assumptions =
        "Registers are 32-bit floats with no grid and no range clamp, as modern translators run "
        "ps.1.x. Still clamps constants to [-1,1] (real hardware and Wine do, docs/hardware.md "
        "2.1), saturates v# to [0,1], honours _sat, and reads 8-bit textures.";
    f.versions = {11, 12, 13, 14};
    f.grid_denominator = 0;
    f.range_min = 0;
    f.range_max = 0;
    p.push_back(f);
  }
  return p;
}

using nlohmann::json;

void Err(Diagnostics* d, const std::string& file, const std::string& code, const std::string& msg) {
  d->push_back({Severity::kError, code, file, {}, msg});
}

}  // namespace

const std::vector<Profile>& BuiltinProfiles() {
  static const std::vector<Profile> kBuiltins = MakeBuiltins();
  return kBuiltins;
}

const Profile* FindBuiltinProfile(const std::string& name) {
  for (const auto& p : BuiltinProfiles())
    if (p.name == name) return &p;
  return nullptr;
}

const Profile& DefaultProfileFor(int version) {
  return *FindBuiltinProfile(version >= 14 ? "r200" : "nv2x");
}

std::optional<Profile> LoadProfileFile(const std::string& path, Diagnostics* diags) {
  std::string text, why;
  if (!ReadFileLimited(path, 1 << 20, &text, &why)) {
    Err(diags, path, "R001", why);
    return std::nullopt;
  }
  if (std::string bad = PrescanJson(text); !bad.empty()) {
    Err(diags, path, "R002", bad);
    return std::nullopt;
  }
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    Err(diags, path, "R002",
        fmt::format("expected a JSON object, found invalid JSON: {}", e.what()));
    return std::nullopt;
  }
  if (!j.is_object()) {
    Err(diags, path, "R002", fmt::format("expected a JSON object, found {}", j.type_name()));
    return std::nullopt;
  }
  static const std::set<std::string> kKeys = {
      "name",       "summary",          "assumptions",
      "versions",   "grid_denominator", "range_min",
      "range_max",  "rounding",         "texture_bits",
      "color_bits", "clamp_constants",  "unsigned_mapping_clamps"};
  size_t before = diags->size();
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!kKeys.count(it.key()))
      Err(diags, path, "R003",
          fmt::format("unknown key '{}'; expected one of: name, summary, "
                      "assumptions, versions, grid_denominator, range_min, "
                      "range_max, rounding, texture_bits, color_bits, "
                      "clamp_constants, unsigned_mapping_clamps",
                      Excerpt(it.key(), 60)));
  Profile p;
  auto get_string = [&](const char* key, std::string* out, bool required) {
    if (!j.contains(key)) {
      if (required) Err(diags, path, "R004", fmt::format("missing required key '{}'", key));
      return;
    }
    if (!j[key].is_string())
      Err(diags, path, "R005",
          fmt::format("'{}': expected a string, found {}", key, j[key].type_name()));
    else
      *out = j[key].get<std::string>();
  };
  auto get_int = [&](const char* key, int* out, bool required, long lo, long hi) {
    if (!j.contains(key)) {
      if (required) Err(diags, path, "R004", fmt::format("missing required key '{}'", key));
      return;
    }
    if (!j[key].is_number_integer()) {
      Err(diags, path, "R005",
          fmt::format("'{}': expected an integer, found {}", key, Excerpt(j[key].dump())));
      return;
    }
    long v = j[key].get<long>();
    if (v < lo || v > hi) {
      Err(diags, path, "R006", fmt::format("'{}': expected {}..{}, found {}", key, lo, hi, v));
      return;
    }
    *out = static_cast<int>(v);
  };
  auto get_bool = [&](const char* key, bool* out) {
    if (!j.contains(key)) return;
    if (!j[key].is_boolean())
      Err(diags, path, "R005",
          fmt::format("'{}': expected true or false, found {}", key, Excerpt(j[key].dump())));
    else
      *out = j[key].get<bool>();
  };
  get_string("name", &p.name, true);
  get_string("summary", &p.summary, false);
  get_string("assumptions", &p.assumptions, false);
  // Counts must stay exact in a float (2^24) after a product of two largest magnitudes is
  // rounded; the limits below keep |range| * grid small enough (docs/design.md decision 2).
  get_int("grid_denominator", &p.grid_denominator, true, 0, 1 << 16);
  bool is_float = p.grid_denominator == 0;
  get_int("range_min", &p.range_min, !is_float, -(1L << 20), 0);
  get_int("range_max", &p.range_max, !is_float, 1, 1L << 20);
  get_int("texture_bits", &p.texture_bits, false, 8, 8);
  get_int("color_bits", &p.color_bits, false, 1, 16);
  get_bool("clamp_constants", &p.clamp_constants);
  get_bool("unsigned_mapping_clamps", &p.unsigned_mapping_clamps);
  if (j.contains("rounding")) {
    std::string r = j["rounding"].is_string() ? j["rounding"].get<std::string>() : "";
    if (r == "nearest")
      p.rounding = Rounding::kNearest;
    else if (r == "truncate")
      p.rounding = Rounding::kTruncate;
    else
      Err(diags, path, "R006",
          fmt::format("'rounding': expected \"nearest\" or \"truncate\", found {}",
                      j["rounding"].dump()));
  }
  if (!j.contains("versions")) {
    Err(diags, path, "R004", "missing required key 'versions'");
  } else if (!j["versions"].is_array() || j["versions"].empty()) {
    Err(diags, path, "R005",
        fmt::format("'versions': expected a non-empty array such as [\"1.1\", \"1.4\"], found {}",
                    j["versions"].dump()));
  } else {
    for (size_t i = 0; i < j["versions"].size(); ++i) {
      const auto& v = j["versions"][i];
      static const std::pair<const char*, int> kVersions[] = {
          {"1.1", 11}, {"1.2", 12}, {"1.3", 13}, {"1.4", 14}};
      int num = 0;
      if (v.is_string())
        for (const auto& [s, n] : kVersions)
          if (v.get<std::string>() == s) num = n;
      if (num == 0)
        Err(diags, path, "R006",
            fmt::format("'versions[{}]': expected \"1.1\", \"1.2\", \"1.3\" or \"1.4\", found {}",
                        i, v.dump()));
      else
        p.versions.push_back(num);
    }
  }
  if (!is_float && p.range_min > -p.grid_denominator)
    Err(diags, path, "R007",
        fmt::format("'range_min': expected at most -grid_denominator ({}) so that -1.0 is "
                    "representable, found {}",
                    -p.grid_denominator, p.range_min));
  if (!is_float && p.range_max < p.grid_denominator)
    Err(diags, path, "R007",
        fmt::format("'range_max': expected at least grid_denominator ({}) so that 1.0 is "
                    "representable, found {}",
                    p.grid_denominator, p.range_max));
  if (diags->size() != before) return std::nullopt;
  return p;
}

std::optional<Profile> ResolveProfile(const std::string& name_or_path, Diagnostics* diags) {
  if (const Profile* p = FindBuiltinProfile(name_or_path)) return *p;
  bool looks_like_file =
      name_or_path.find('/') != std::string::npos ||
      (name_or_path.size() > 5 && name_or_path.compare(name_or_path.size() - 5, 5, ".json") == 0);
  if (looks_like_file) return LoadProfileFile(name_or_path, diags);
  std::string names;
  for (const auto& p : BuiltinProfiles()) names += (names.empty() ? "" : ", ") + p.name;
  Err(diags, "", "R000",
      fmt::format("unknown profile '{}'; expected one of {} or a .json file", name_or_path, names));
  return std::nullopt;
}

nlohmann::json ProfileToJson(const Profile& p) {
  json j;
  j["name"] = p.name;
  j["summary"] = p.summary;
  j["assumptions"] = p.assumptions;
  json versions = json::array();
  for (int v : p.versions) versions.push_back(fmt::format("{}.{}", v / 10, v % 10));
  j["versions"] = versions;
  j["grid_denominator"] = p.grid_denominator;
  if (!p.IsFloat()) {
    j["range_min"] = p.range_min;
    j["range_max"] = p.range_max;
    j["step"] = 1.0 / p.grid_denominator;
    j["range"] = {static_cast<double>(p.range_min) / p.grid_denominator,
                  static_cast<double>(p.range_max) / p.grid_denominator};
  }
  j["rounding"] = p.rounding == Rounding::kNearest ? "nearest" : "truncate";
  j["texture_bits"] = p.texture_bits;
  j["color_bits"] = p.color_bits;
  j["clamp_constants"] = p.clamp_constants;
  j["unsigned_mapping_clamps"] = p.unsigned_mapping_clamps;
  return j;
}

}  // namespace ps1x
