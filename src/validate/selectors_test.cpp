// Source selectors per version, parsed and validated. The table is written from Microsoft's
// "source register swizzling" page (a short selector is its last letter repeated; ps_1_1-1_3 take
// .w and, when writing .w alone, .z; ps_1_4 takes .x .y .z .w) and the ps.1.4 texld/texcrd
// .xyz/.xyw sources (docs/hardware.md 5.2, 6.4), not from the validator's own tables.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

#include "asm/parser.h"
#include "validate/validate.h"

namespace ps1x {
namespace {

// The codes of the errors raised on "ps.1.<minor>\n<body>", or "P" when it does not parse.
std::string Errors(int minor, const std::string& body) {
  const std::string text = "ps.1." + std::to_string(minor) + "\n" + body + "\n";
  ParseResult parsed = Parse(text, "t.psh");
  if (!parsed.program) return "P";
  std::string codes;
  for (const Diagnostic& d : Validate(*parsed.program, nullptr).diagnostics)
    if (d.severity == Severity::kError) codes += (codes.empty() ? "" : " ") + d.code;
  return codes;
}

TEST(Selectors, EverySpellingPerVersion) {
  struct Case {
    int minor_from, minor_to;
    const char* body;
    const char* errors;  // "" when valid
  };
  const Case cases[] = {
      // ps.1.1-1.3: alpha replicate anywhere, blue replicate only when writing .a alone.
      {1, 3, "mov r0, c2.a", ""},
      {1, 3, "mov r0, c2.wwww", ""},
      {1, 3, "mov r0, c2.aaaa", ""},
      {1, 3, "mov r0.rgb, c2.ww", ""},
      {1, 3, "mov r0.a, c2.zzzz", ""},
      {1, 3, "mov r0.a, c2.bbbb", ""},
      {1, 3, "mov r0.a, c2.bb", ""},
      {1, 3, "mov r0, c2.xyzw", ""},
      {1, 3, "mov r0, c2.zzzz", "V028"},
      {1, 3, "mov r0.rgb, c2.bbbb", "V028"},
      {1, 3, "mov r0, c2.xxxx", "V027"},
      {1, 3, "mov r0, c2.gggg", "V027"},
      {1, 3, "mov r0, c2.yy", "V027"},
      {1, 3, "mov r0, c2.xyzz", "V027"},
      {1, 3, "mov r0, c2.wzyx", "P"},
      // ps.1.4: any replicate on an arithmetic source; .xyz/.xyw only on texld/texcrd.
      {4, 4, "mov r0, c2.xxxx", ""},
      {4, 4, "mov r0, c2.gggg", ""},
      {4, 4, "mov r0, c2.zzzz", ""},
      {4, 4, "mov r0, c2.wwww", ""},
      {4, 4, "mov r0.rgb, c2.bbb", ""},
      {4, 4, "texld r0, t0.xyzz", ""},
      {4, 4, "texcrd r0.rgb, t0.rgbb", ""},
      {4, 4, "mov r0, c2.xyzz", "V027"},
      {4, 4, "texld r0, t0.wwww", "V027"},
      {4, 4, "mov r0, c2.xy", "P"},
      {4, 4, "mov r0, c2.yzxw", "P"},
  };
  for (const auto& c : cases)
    for (int minor = c.minor_from; minor <= c.minor_to; ++minor) {
      SCOPED_TRACE(fmt::format("ps.1.{}: {}", minor, c.body));
      EXPECT_EQ(Errors(minor, c.body), c.errors);
    }
}

}  // namespace
}  // namespace ps1x
