// Text -> Program. Accepts D3D8 ps.1.1-1.4 assembly as people wrote it: `ps.1.1` or
// `ps_1_1`, any case, `;` and `//` comments, co-issue `+`, rgba or xyzw masks and selectors.
// Syntax only: version-specific legality is the validator's job.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "asm/program.h"
#include "common/diagnostic.h"

namespace ps1x {

// Largest shader text accepted; larger input gets diagnostic P000 instead of being parsed.
constexpr size_t kMaxShaderBytes = 1 << 20;

struct ParseResult {
  std::optional<Program> program;  // set unless a syntax error made the text unusable
  Diagnostics diagnostics;         // codes P0xx
  std::optional<Version> version;  // the version line, when one was read (even if a later line
                                   // failed to parse)
};

ParseResult Parse(std::string_view text, const std::string& file);

}  // namespace ps1x
