// `ps1x golden check` for one case: render, compare strictly with the stored
// references (image/compare.h: size, channel, format and NaN/Inf mismatches fail), try the stored
// variants when the default does not pass, and on a failure write the actual image, the
// difference images and name the first stage whose registers differ, with pixel and values.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "golden/case.h"
#include "golden/render.h"
#include "image/compare.h"
#include "image/golden_report.h"

namespace ps1x::golden {

// The first stage (in execution order) whose stored registers differ from this run's.
struct StageDivergence {
  int stage = 0;
  int object = -1;  // scene object, -1 for a run case
  std::string object_name;
  std::string file;                         // ref/stages file name
  std::string reg;                          // "r0"
  std::vector<std::string> text;            // the stage's asm lines in this run
  std::vector<std::string> reference_text;  // as stored, when they differ (the shader changed)
  // Set when both hold the register: the first differing pixel (row-major) and its values
  // (counts on a grid, reals under `float`; `denominator` 0 then).
  bool has_pixel = false;
  int x = -1, y = -1;
  uint8_t mask = 15;
  int denominator = 0;
  std::array<float, 4> expected{}, actual{};
  int64_t pixels_differing = 0;
  std::string note;  // structural: "the reference holds r1 here, this run wrote none"
};
std::string DescribeDivergence(const StageDivergence& d);

struct CheckOptions {
  // Folder for this case's artifacts (actual, diff, heatmap, expected preview). Written on a
  // failure or warning, and always when `always_write_artifacts` (the HTML report shows every
  // case).
  std::string artifacts_dir;
  bool always_write_artifacts = false;
  // Every stored stage must match: a stage register that differs while the final images match
  // fails instead of warning (`ps1x golden check --strict`, what CI runs).
  bool strict = false;
};

struct CaseOutcome {
  std::string name;
  Verdict verdict = Verdict::kFail;
  // An input error (missing folder, corrupt case.json, missing reference, bad shader): `ps1x
  // golden` exits 2. An engine that cannot run is a failure (exit 1), never a fallback.
  bool input_error = false;
  std::string error;  // the one-line reason for input_error or an engine refusal
  std::string engine;
  std::string variant;                  // the reference that was compared ("" = ref/)
  std::vector<std::string> variants;    // stored variants, tried when the default did not pass
  CompareResult exact;                  // final.exr
  std::optional<CompareResult> unorm8;  // final.png
  CompareThresholds thresholds;
  std::string tolerance_reason;
  std::optional<StageDivergence> divergence;
  // The inputs (shader, scene, textures, profile) whose SHA-1 differs from what the reference's
  // provenance.json records, one line each: the reference is stale. Checked before comparing.
  std::vector<std::string> stale_inputs;
  std::vector<std::string> reasons;  // why not pass, one line each
  // Artifacts (absolute or as given); empty when not written.
  std::string artifacts_dir, expected_png, actual_exr, actual_png, diff_png, heatmap_png;
  double milliseconds = 0;  // engine time
};

// Runs one case. Never throws; every problem is in the outcome.
CaseOutcome CheckCase(const GoldenCase& c, Engine engine_kind, engine::Session& session,
                      const RunArgsParser& parse_args, const CheckOptions& options);

// Compares a render with the references in `ref_dir` (final.exr, final.png, and the stage dumps
// when stored). Exposed for tests; CheckCase calls it per variant.
struct ReferenceComparison {
  bool missing = false;  // no final.exr there
  std::string error;     // unreadable reference
  CompareResult exact;
  std::optional<CompareResult> unorm8;
  Verdict verdict = Verdict::kFail;
};
ReferenceComparison CompareWithReference(const CaseRender& r, const std::string& ref_dir,
                                         const CompareThresholds& thresholds);

// The first divergent stage against ref_dir's stage dumps; nullopt when none are stored or all
// agree. `error` set when the index or a dump cannot be read.
std::optional<StageDivergence> FirstDivergentStage(const CaseRender& r, const std::string& ref_dir,
                                                   std::string* error);

nlohmann::json OutcomeJson(const CaseOutcome& o);
ReportCase ToReportCase(const CaseOutcome& o);

}  // namespace ps1x::golden
