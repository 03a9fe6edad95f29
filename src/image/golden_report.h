// The HTML page of a golden run (`--report DIR`): one row per case with expected |
// actual | difference | heatmap images and the comparer's numbers. Self-contained (inline CSS,
// no scripts), image links relative to the page, written atomically.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "image/compare.h"

namespace ps1x {

struct ReportCase {
  std::string name;
  // Browser-viewable images (PNG), as paths relative to the page or absolute (made relative to
  // the page's folder when written). Empty: no image in that column.
  std::string expected_image, actual_image, diff_image, heatmap_image;
  CompareResult result;
  CompareThresholds thresholds;
  std::string tolerance_reason;    // why the tolerances are what they are (from the case)
  std::string variant;             // the reference variant that matched ("" = the default)
  std::vector<std::string> notes;  // e.g. "first divergent stage: 3 (mad r0, ...) at (5, 7)"
};

struct ReportInfo {
  std::string title = "ps1x golden run";
  std::vector<std::pair<std::string, std::string>> properties;  // ps1x version, profile, ...
};

// The page as text. Links in `cases` are used as given (see WriteGoldenReport).
std::string RenderGoldenReportHtml(const ReportInfo& info, const std::vector<ReportCase>& cases);

// Writes the page to `path` atomically, absolute image paths rewritten relative to its folder.
// Returns "" or a one-line reason.
std::string WriteGoldenReport(const std::string& path, const ReportInfo& info,
                              std::vector<ReportCase> cases);

}  // namespace ps1x
