// Diagnostics are values (docs/design.md decision 6, CONTRIBUTING.md style rule 5): library code
// returns them, only the CLI prints them and chooses an exit code.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ps1x {

// 1-based line and column; 0 means "no location" (for example a whole-file problem).
struct SourceLoc {
  int line = 0;
  int col = 0;
  friend bool operator==(const SourceLoc& a, const SourceLoc& b) {
    return a.line == b.line && a.col == b.col;
  }
};

enum class Severity { kError, kWarning, kNote };

struct Diagnostic {
  Severity severity = Severity::kError;
  std::string code;  // "P001", "V004", ...: stable, documented in README
  std::string file;  // file name as given by the user
  SourceLoc loc;
  std::string message;  // says what was expected and what was found
};

using Diagnostics = std::vector<Diagnostic>;

std::string_view SeverityName(Severity s);
bool HasErrors(const Diagnostics& d);
int CountSeverity(const Diagnostics& d, Severity s);

// "file:line:col: error[CODE]: message"
std::string FormatDiagnostic(const Diagnostic& d);
// As above, followed by the offending source line and a caret under the column when the
// source text is given.
std::string FormatDiagnostic(const Diagnostic& d, std::string_view source_text);

}  // namespace ps1x
