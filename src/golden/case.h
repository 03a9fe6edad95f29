// A golden case: a folder fixtures/golden/<case>/ holding case.json (what to render,
// with which engine, and the tolerances with their reason) and the references in ref/.
//
// case.json, every key checked (a typo must not loosen or silently skip a test):
//   {"run": {"shader": "../../shaders/pow_m8.psh",       // relative to the case folder
//            "args": ["--size", "256x1", "--texture", "0=ramp"]},   // `ps1x run` flags
//    "engine": "multipass",        // default multipass; unavailable -> the case FAILS (no
//    fallback) "stages": true,               // store and compare per-stage register dumps (default
//    true) "thresholds": {"fail": 0.004, "reason": "..."},   // default exact; a reason is required
//    "description": "..."}
// or {"scene": "../../scenes/spotlight.json", "size": [128, 128], ...} for a scene render.
//
// References (written only by `ps1x golden update`):
//   ref/final.exr        r0's real values (count / D, float32) - the authoritative comparison
//   ref/final.png        the 8-bit target (RegisterToUnorm8), compared too
//   ref/stages/*.exr     per-stage register dumps + ref/stages/index.json (when "stages")
//   ref/provenance.json  ps1x version, profile, engine, backend, renderer, date, command
//   ref/variants/<name>/ the same layout, for a backend whose measured output differs
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/inputs.h"
#include "engine/engine.h"
#include "image/compare.h"

namespace ps1x::golden {

constexpr const char* kCaseFile = "case.json";
constexpr const char* kRefDir = "ref";
constexpr const char* kVariantsDir = "variants";
constexpr const char* kStagesDir = "stages";

enum class CaseKind { kRun, kScene };

struct GoldenCase {
  std::string name;  // folder name
  std::string dir;   // the case folder
  CaseKind kind = CaseKind::kRun;
  std::string description;
  // kRun: the shader (resolved against dir) and `ps1x run` arguments (paths in them are
  // relative to dir, resolved by the RunArgsParser).
  std::string shader;
  std::vector<std::string> args;
  // kScene: the scene file (resolved) and an optional size override.
  std::string scene;
  std::optional<std::array<int, 2>> size;
  Engine engine = Engine::kMultipass;
  bool stages = true;
  CompareThresholds thresholds;  // exact unless case.json says otherwise
  std::string tolerance_reason;  // required when thresholds are not exact
  bool exact() const;
};

// A file a render reads (its content hash goes into provenance.json): role "shader", "scene",
// "texture" or "profile", and the path as resolved.
struct InputFile {
  std::string role;
  std::string path;
};

// What `ps1x run` flags turn into (run/run_options.h RunOptions, minus the outputs): the golden
// module cannot link the CLI, so the CLI (and the tests) hand in the very parser `ps1x run`
// uses, through RunArgsParser (golden/run_args.h).
struct RunSetup {
  std::string shader;
  std::string profile;  // empty: the default profile of the shader's version
  int width = 0, height = 0;
  ShaderInputs inputs;  // pixels left empty; fill_pixels fills the planes the shader reads
  std::function<void(unsigned color_mask, unsigned texcoord_mask, PixelInputs*)> fill_pixels;
  std::vector<InputFile> files;  // texture files and a profile .json the flags name
};

// (shader path, args, case folder for relative paths, out) -> "" or a one-line reason.
using RunArgsParser =
    std::function<std::string(const std::string& shader, const std::vector<std::string>& args,
                              const std::string& base_dir, RunSetup* out)>;

// Reads <root>/<name>/case.json. nullopt and a reason naming the file and key on any problem:
// missing folder, missing or corrupt case.json, unknown key, bad value, a tolerance without a
// reason, both or neither of "run" and "scene".
std::optional<GoldenCase> LoadCase(const std::string& root, const std::string& name,
                                   std::string* reason);

// Every folder of `root` holding a case.json, sorted by name. nullopt if root is not a folder.
std::optional<std::vector<std::string>> ListCases(const std::string& root, std::string* reason);

// The reference folder of a variant: <case>/ref, or <case>/ref/variants/<variant>.
std::string ReferenceDir(const GoldenCase& c, const std::string& variant);
// Variant names stored for the case, sorted ("" not included).
std::vector<std::string> ListVariants(const GoldenCase& c);

}  // namespace ps1x::golden
