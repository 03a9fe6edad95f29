// The stored references of a golden case (layout in golden/case.h) and `ps1x golden update`:
// re-render, compare with what is stored, and rewrite only what changed - each file written to a
// temporary and renamed (design.md decision 7) - with provenance next to it.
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

// Where and how a reference was made (issue 8: ps1x version, profile, engine, backend, Mesa).
struct Provenance {
  std::string ps1x_version;
  std::string command;   // the update command line
  std::string backend;   // the session's backend; recorded as null for the reference engine
  std::string renderer;  // Session::RendererDescription(): "Mesa 22.3.6 llvmpipe ..."
  std::string date;      // UTC, ISO 8601; empty: now
};
nlohmann::json ProvenanceJson(const GoldenCase& c, const CaseRender& r, Engine kind,
                              const Provenance& p);
std::string UtcNow();

struct UpdateResult {
  bool changed = false;
  std::vector<std::string> changes;  // one line per file that is new, changed or removed
  std::string ref_dir;
};

// Writes the render as the case's references (variant "" = ref/), rewriting only changed files
// and removing stage dumps the render no longer has. nullopt and a reason when a file cannot be
// read or written.
std::optional<UpdateResult> UpdateReferences(const GoldenCase& c, const std::string& variant,
                                             const CaseRender& r, Engine kind, const Provenance& p,
                                             std::string* reason);

}  // namespace ps1x::golden
