#include "golden/case.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <system_error>

#include "common/atomic_file.h"
#include "common/json_scan.h"

namespace ps1x::golden {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr size_t kMaxCaseBytes = 1 << 20;

// Keys a case.json may hold, one row each; anything else is an error.
constexpr const char* kCaseKeys[] = {
    "run",          // {"shader", "args"}: a `ps1x run` invocation
    "scene",        // a scene file
    "size",         // scene only: [W, H] overriding the scene's size
    "engine",       // reference | multipass | fused (default multipass)
    "stages",       // store/compare per-stage register dumps (default true)
    "thresholds",   // idiff-named tolerances + "reason"
    "description",  // free text for the report
};
constexpr const char* kRunKeys[] = {"shader", "args"};

template <size_t N>
std::string UnknownKey(const json& j, const char* const (&allowed)[N]) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (std::find_if(std::begin(allowed), std::end(allowed),
                     [&](const char* k) { return it.key() == k; }) == std::end(allowed)) {
      std::string list;
      for (const char* k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
      return fmt::format("unknown key '{}'; expected one of: {}", it.key(), list);
    }
  }
  return {};
}

std::string Resolve(const std::string& dir, const std::string& path) {
  fs::path p(path);
  return (p.is_absolute() ? p : fs::path(dir) / p).lexically_normal().string();
}

std::string ParseCaseJson(const json& j, GoldenCase* c) {
  if (!j.is_object()) return "expected a JSON object";
  if (std::string why = UnknownKey(j, kCaseKeys); !why.empty()) return why;
  const bool run = j.contains("run"), scene = j.contains("scene");
  if (run == scene) return "expected exactly one of \"run\" and \"scene\"";
  if (run) {
    const json& r = j["run"];
    if (!r.is_object()) return "run: expected an object {\"shader\": ..., \"args\": [...]}";
    if (std::string why = UnknownKey(r, kRunKeys); !why.empty()) return "run: " + why;
    if (!r.contains("shader") || !r["shader"].is_string() || r["shader"].get<std::string>().empty())
      return "run.shader: expected a .psh path relative to the case folder";
    c->kind = CaseKind::kRun;
    c->shader = Resolve(c->dir, r["shader"].get<std::string>());
    if (r.contains("args")) {
      if (!r["args"].is_array()) return "run.args: expected an array of strings";
      for (const json& a : r["args"]) {
        if (!a.is_string()) return fmt::format("run.args: expected strings, found {}", a.dump());
        c->args.push_back(a.get<std::string>());
      }
    }
    if (j.contains("size")) return "size: only for scene cases (a run case says --size in args)";
  } else {
    if (!j["scene"].is_string() || j["scene"].get<std::string>().empty())
      return "scene: expected a scene .json path relative to the case folder";
    c->kind = CaseKind::kScene;
    c->scene = Resolve(c->dir, j["scene"].get<std::string>());
    if (j.contains("size")) {
      const json& s = j["size"];
      if (!s.is_array() || s.size() != 2 || !s[0].is_number_integer() ||
          !s[1].is_number_integer() || s[0].get<int>() < 1 || s[1].get<int>() < 1 ||
          s[0].get<int>() > 8192 || s[1].get<int>() > 8192)
        return fmt::format("size: expected [W, H] with W and H in 1..8192, found {}", s.dump());
      c->size = std::array<int, 2>{s[0].get<int>(), s[1].get<int>()};
    }
  }
  if (j.contains("engine")) {
    const json& e = j["engine"];
    std::optional<Engine> kind = e.is_string() ? ParseEngine(e.get<std::string>()) : std::nullopt;
    if (!kind)
      return fmt::format("engine: expected reference, multipass or fused, found {}", e.dump());
    c->engine = *kind;
  }
  if (j.contains("stages")) {
    if (!j["stages"].is_boolean()) return "stages: expected true or false";
    c->stages = j["stages"].get<bool>();
  }
  if (j.contains("description")) {
    if (!j["description"].is_string()) return "description: expected a string";
    c->description = j["description"].get<std::string>();
  }
  if (j.contains("thresholds")) {
    const json& t = j["thresholds"];
    std::string why;
    if (!ThresholdsFromJson(t, &c->thresholds, &why)) return "thresholds: " + why;
    if (t.contains("reason")) {
      if (!t["reason"].is_string()) return "thresholds.reason: expected a string";
      c->tolerance_reason = t["reason"].get<std::string>();
    }
    // A tolerance is a claim about the engines; it must say why (CONTRIBUTING.md style rule 7).
    if (!c->exact() && c->tolerance_reason.empty())
      return "thresholds: expected a \"reason\" for a tolerance that is not exact";
  }
  return {};
}

}  // namespace

bool GoldenCase::exact() const {
  const CompareThresholds d;
  return thresholds.fail == d.fail && thresholds.failpercent == d.failpercent &&
         thresholds.hardfail == d.hardfail && thresholds.warn == d.warn &&
         thresholds.warnpercent == d.warnpercent;
}

std::optional<GoldenCase> LoadCase(const std::string& root, const std::string& name,
                                   std::string* reason) {
  GoldenCase c;
  c.name = name;
  c.dir = (fs::path(root) / name).lexically_normal().string();
  std::error_code ec;
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..") {
    *reason = fmt::format("expected a case name (a folder of {}), found '{}'", root, name);
    return std::nullopt;
  }
  if (!fs::is_directory(c.dir, ec)) {
    *reason = fmt::format("no golden case '{}': {} is not a folder", name, c.dir);
    return std::nullopt;
  }
  const std::string file = (fs::path(c.dir) / kCaseFile).string();
  std::string text, why;
  if (!ReadFileLimited(file, kMaxCaseBytes, &text, &why)) {
    *reason = fmt::format("{}: {}", file, why);
    return std::nullopt;
  }
  if (std::string bad = PrescanJson(text); !bad.empty()) {
    *reason = fmt::format("{}: {}", file, bad);
    return std::nullopt;
  }
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    *reason = fmt::format("{}: expected valid JSON, found a parse error", file);
    return std::nullopt;
  }
  if (std::string bad = ParseCaseJson(j, &c); !bad.empty()) {
    *reason = fmt::format("{}: {}", file, bad);
    return std::nullopt;
  }
  return c;
}

std::optional<std::vector<std::string>> ListCases(const std::string& root, std::string* reason) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    *reason = fmt::format("--root: expected a folder of golden cases, found '{}'", root);
    return std::nullopt;
  }
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(root, ec)) {
    if (e.is_directory(ec) && fs::exists(e.path() / kCaseFile, ec))
      names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string ReferenceDir(const GoldenCase& c, const std::string& variant) {
  fs::path p = fs::path(c.dir) / kRefDir;
  if (!variant.empty()) p /= fs::path(kVariantsDir) / variant;
  return p.string();
}

std::vector<std::string> ListVariants(const GoldenCase& c) {
  std::vector<std::string> out;
  std::error_code ec;
  fs::path dir = fs::path(c.dir) / kRefDir / kVariantsDir;
  if (!fs::is_directory(dir, ec)) return out;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (e.is_directory(ec)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace ps1x::golden
