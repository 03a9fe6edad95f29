// The stored references of a golden case (layout in golden/case.h) and `ps1x golden update`:
// re-render, compare with what is stored, and rewrite only what changed - each file written to a
// temporary and renamed (docs/design.md decision 7) - with provenance next to it.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "golden/case.h"
#include "golden/render.h"

namespace ps1x::golden {

constexpr const char* kFinalExr = "final.exr";
constexpr const char* kFinalPng = "final.png";
constexpr const char* kProvenanceFile = "provenance.json";
constexpr const char* kStageIndexFile = "index.json";

// One row of ref/stages/index.json.
struct StageEntry {
  std::string file;
  int object = -1;
  std::string object_name;
  int stage = 0;
  std::string reg;
  uint8_t mask = 15;
  std::vector<std::string> text;
};

// Reads an 8-bit file as bytes / 255 computed in float, the way CaseRender::unorm8 holds them
// (OIIO's own conversion multiplies by 1/255, which is 1 ulp off for some bytes).
std::optional<FloatImage> ReadUnorm8Image(const std::string& path, std::string* reason);

// A stored register dump read back by channel name ("r0.g", "r0_count.g"): values are counts when
// the file holds them (grid profiles), else reals.
std::optional<RegisterPlane> ReadRegisterExr(const std::string& path, const std::string& reg,
                                             uint8_t mask, std::string* reason);

std::optional<std::vector<StageEntry>> ReadStageIndex(const std::string& ref_dir,
                                                      std::string* reason);
nlohmann::json StageIndexJson(const std::vector<StageImage>& stages);

// Where and how a reference was made: ps1x version, profile, engine, backend, Mesa, the git
// commit of the case's repository and the SHA-1 of every input file.
struct Provenance {
  std::string ps1x_version;
  std::string command;     // the update command line as typed (argv, shell-quoted)
  std::string git_commit;  // `git rev-parse HEAD` in the case folder; empty: none (recorded null)
  std::string backend;     // the session's backend; recorded as null for the reference engine
  std::string renderer;    // Session::RendererDescription(): "Mesa 22.3.6 llvmpipe ..."
  std::string date;        // UTC, ISO 8601; empty: now
};
nlohmann::json ProvenanceJson(const GoldenCase& c, const CaseRender& r, Engine kind,
                              const Provenance& p, const nlohmann::json& inputs);
std::string UtcNow();

// SHA-1 (FIPS 180-4, OpenImageIO's implementation) of a file's bytes, 40 lowercase hex digits.
std::optional<std::string> FileSha1(const std::string& path, std::string* reason);
// provenance.json's "inputs": [{"role", "path" (relative to the case folder), "sha1"}], in the
// render's order. nullopt and a reason when an input cannot be read.
std::optional<nlohmann::json> InputHashes(const GoldenCase& c, const CaseRender& r,
                                          std::string* reason);
// `git rev-parse HEAD` run in `dir` (no shell; stderr discarded): the commit, or "" when git is
// missing or `dir` is not in a repository.
std::string GitCommit(const std::string& dir);
// Argv as a shell would need it typed again: each word single-quoted when it holds anything but
// [A-Za-z0-9_@%+=:,./-].
std::string ShellJoin(const std::vector<std::string>& argv);

// <ref_dir>/provenance.json. nullopt with *reason empty when there is none, with a reason when
// it cannot be read or is not a JSON object.
std::optional<nlohmann::json> ReadProvenance(const std::string& ref_dir, std::string* reason);
// The inputs whose hashes differ from what `recorded` (a provenance.json) holds, one line each
// ("shader ../../shaders/x.psh changed"); empty when none did. A provenance without "inputs"
// (made before hashes were recorded) gives one line saying so.
std::vector<std::string> StaleInputs(const nlohmann::json& recorded, const nlohmann::json& now);

struct UpdateResult {
  bool changed = false;
  std::vector<std::string> changes;  // one line per file that is new, changed or removed
  std::string ref_dir;
};

// Writes the render as the case's references (variant "" = ref/), rewriting only changed files
// and removing stage dumps the render no longer has. nullopt and a reason when a file cannot be
// read or written.
// Provenance is rewritten with the images, when it is missing, and when its input hashes are
// stale.
std::optional<UpdateResult> UpdateReferences(const GoldenCase& c, const std::string& variant,
                                             const CaseRender& r, Engine kind, const Provenance& p,
                                             std::string* reason);

}  // namespace ps1x::golden
