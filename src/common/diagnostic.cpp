#include "common/diagnostic.h"

#include <fmt/format.h>

#include <algorithm>

namespace ps1x {

std::string_view SeverityName(Severity s) {
  switch (s) {
    case Severity::kError: return "error";
    case Severity::kWarning: return "warning";
    case Severity::kNote: return "note";
  }
  return "error";
}

bool HasErrors(const Diagnostics& d) {
  return std::any_of(d.begin(), d.end(),
                     [](const Diagnostic& x) { return x.severity == Severity::kError; });
}

int CountSeverity(const Diagnostics& d, Severity s) {
  return static_cast<int>(
      std::count_if(d.begin(), d.end(), [s](const Diagnostic& x) { return x.severity == s; }));
}

std::string FormatDiagnostic(const Diagnostic& d) {
  std::string where = d.file.empty() ? std::string("<input>") : d.file;
  if (d.loc.line > 0) where += fmt::format(":{}:{}", d.loc.line, std::max(d.loc.col, 1));
  return fmt::format("{}: {}[{}]: {}", where, SeverityName(d.severity), d.code, d.message);
}

std::string FormatDiagnostic(const Diagnostic& d, std::string_view source_text) {
  std::string out = FormatDiagnostic(d);
  if (d.loc.line <= 0) return out;
  // Find the line (1-based) in the source text.
  size_t start = 0;
  for (int l = 1; l < d.loc.line && start != std::string_view::npos; ++l) {
    start = source_text.find('\n', start);
    if (start != std::string_view::npos) ++start;
  }
  if (start == std::string_view::npos || start > source_text.size()) return out;
  size_t end = source_text.find('\n', start);
  std::string_view line =
      source_text.substr(start, end == std::string_view::npos ? end : end - start);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  std::string caret;
  int col = std::max(d.loc.col, 1);
  for (int i = 1; i < col && static_cast<size_t>(i - 1) < line.size(); ++i)
    caret += line[static_cast<size_t>(i - 1)] == '\t' ? '\t' : ' ';
  out += fmt::format("\n  {}\n  {}^", line, caret);
  return out;
}

}  // namespace ps1x
