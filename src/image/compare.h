// The strict golden-image comparer. Built on OIIO's ImageBufAlgo::compare for the error
// statistics, but stricter than OIIO 2.4's idiff where idiff hides real breakage:
//   - a size, channel-count or (for files) pixel-format mismatch FAILS; idiff 2.4 compares over
//     the union of the two windows padded with black, and ignores extra channels, and passes;
//   - a NaN or Inf in one image where the other does not hold the same value FAILS; idiff 2.4
//     passes a NaN, and (measured with /usr/bin/idiff 2.4.7) an Inf, against a finite reference;
//   - pixels over `warn` beyond `warnpercent` give WARN; idiff 2.4 prints PASS when no pixel is
//     over `fail`, however many are over `warn`;
//   - pixels over `fail` that failpercent tolerates always give WARN; idiff 2.4 passes them when
//     warnpercent also allows them.
// compare_test.cpp runs /usr/bin/idiff on the same files and checks each of these cases.
// Thresholds are named and mean what idiff's options mean (OIIO idiff docs, "-fail", ...).
#pragma once

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "image/image_io.h"

namespace ps1x {

enum class Verdict { kPass, kWarn, kFail };

std::string_view VerdictName(Verdict v);  // "pass", "warn", "fail"

// Per-channel absolute differences |expected - actual|. A pixel is "over fail" when any channel
// differs by more than `fail`, "over warn" likewise for `warn`. Defaults are exact (the engines
// are deterministic, docs/design.md decision 2): any difference fails.
struct CompareThresholds {
  double fail = 0;         // idiff -fail (idiff's default 1e-6; ours 0: exact)
  double failpercent = 0;  // idiff -failpercent: % of pixels allowed over `fail`
  double hardfail = std::numeric_limits<double>::infinity();  // idiff -hardfail: no pixel beyond
  double warn = 0;         // idiff -warn (idiff's default 1e-6; ours 0)
  double warnpercent = 0;  // idiff -warnpercent: % of pixels allowed over `warn`
};

// Verdict rules, in order (the first that applies):
//   fail: size / channel count / format mismatch; any NaN/Inf mismatch; any channel difference
//         > hardfail; pixels over fail > failpercent% of all pixels;
//   warn: some pixels over fail, but within failpercent (a tolerated failure is never a silent
//         pass; idiff agrees); pixels over warn > warnpercent% of all pixels;
//   pass: otherwise.
// Matching NaN (both NaN) and equal infinities compare as equal (difference 0).
struct CompareResult {
  Verdict verdict = Verdict::kPass;
  std::vector<std::string> reasons;  // one line per rule that gave warn/fail
  bool structural_mismatch = false;  // size/channels/format differ: no statistics below

  int width = 0, height = 0, channels = 0;
  int64_t pixels = 0;
  // Statistics over every channel of every pixel, NaN/Inf mismatches left out (counted below).
  double max_error = 0;
  int max_x = -1, max_y = -1, max_channel = -1;  // where max_error is (-1: no difference)
  float expected_at_max = 0, actual_at_max = 0;
  double mean_error = 0;
  double rms_error = 0;
  double psnr = std::numeric_limits<double>::infinity();  // 20 log10(1 / rms), OIIO's definition
  int64_t pixels_over_fail = 0;                           // includes pixels with a NaN/Inf mismatch
  int64_t pixels_over_warn = 0;                           // includes pixels with a NaN/Inf mismatch
  int64_t nonfinite_mismatches = 0;  // channels where NaN/Inf differs between the images
  int nonfinite_x = -1, nonfinite_y = -1, nonfinite_channel = -1;  // the first such channel
  float expected_at_nonfinite = 0, actual_at_nonfinite = 0;
};

CompareResult CompareImages(const FloatImage& expected, const FloatImage& actual,
                            const CompareThresholds& thresholds);

// Reads both files (through OIIO) and compares them; also fails when the stored pixel types
// differ (an 8-bit PNG is not a half EXR even if the values agree). nullopt with a one-line
// reason when a file cannot be read (an input error, not a verdict).
std::optional<CompareResult> CompareFiles(const std::string& expected_path,
                                          const std::string& actual_path,
                                          const CompareThresholds& thresholds, std::string* reason);

// Images for a failure report, for two images of the same size and channel count.
//   abs_diff: |expected - actual| x gain as RGB: for 3+ channels the first three (a 4th, alpha,
//     shows in the heatmap only), for 1-2 channels grey of the larger difference; gain =
//     1 / max_error so the largest difference is white (gain 0 when identical). A NaN/Inf
//     mismatch is 1.0.
//   heatmap: per pixel, the largest difference over ALL channels, e, as a colour: e = 0 black;
//     e > 0 along dark blue -> blue -> cyan -> yellow -> red for e / max_error in (0, 1], so even
//     a 1-LSB difference among larger ones is visible; NaN/Inf mismatch magenta.
struct DiffImages {
  FloatImage abs_diff;
  FloatImage heatmap;
  double gain = 0;       // abs_diff = |difference| x gain (clamped to 1)
  double max_error = 0;  // the scale of both images
};

std::optional<DiffImages> MakeDiffImages(const FloatImage& expected, const FloatImage& actual,
                                         std::string* reason);

// Writes both as 8-bit files (PNG by extension), atomically. Returns "" or a reason.
std::string WriteDiffImages(const DiffImages& diff, const std::string& abs_diff_path,
                            const std::string& heatmap_path);

// {"verdict": "fail", "reasons": [...], "max_error": ..., ...}; infinities as strings ("inf").
nlohmann::json CompareResultJson(const CompareResult& r);
nlohmann::json ThresholdsJson(const CompareThresholds& t);

// Reads thresholds from a golden case's tolerance object: any of "fail", "failpercent",
// "hardfail", "warn", "warnpercent" (numbers, or "inf" for hardfail); unknown keys other than
// "reason" are errors so a typo cannot loosen a test silently. Missing keys keep the defaults.
bool ThresholdsFromJson(const nlohmann::json& j, CompareThresholds* out, std::string* reason);

}  // namespace ps1x
