// Edge inputs never crash the parser and always give a diagnostic or a program (empty,
// binary, huge, not UTF-8). A fixed-seed mutation loop stands in for the fuzzer here; the real
// libFuzzer target lives with the validator.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "asm/parser.h"
#include "asm/printer.h"

namespace ps1x {
namespace {

// Every result must be either a program without errors or errors without a program, and every
// diagnostic must carry a code and a message.
void ExpectWellFormed(const ParseResult& r) {
  EXPECT_EQ(r.program.has_value(), !HasErrors(r.diagnostics));
  for (const auto& d : r.diagnostics) {
    EXPECT_FALSE(d.code.empty());
    EXPECT_FALSE(d.message.empty());
  }
}

TEST(ParserRobustness, EmptyAndWhitespace) {
  for (const char* text : {"", "\n", "\r\n\r\n", "   \t  ", ";", "//", "/**/"}) {
    SCOPED_TRACE(text);
    const ParseResult r = Parse(text, "t.psh");
    ExpectWellFormed(r);
    ASSERT_EQ(r.diagnostics.size(), 1u);
    EXPECT_EQ(r.diagnostics[0].code, "P001");
  }
}

TEST(ParserRobustness, TwoMiBInput_IsP000WithoutParsing) {
  const std::string big(2u << 20, 'a');
  const ParseResult r = Parse(big, "big.psh");
  ExpectWellFormed(r);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].code, "P000");
}

TEST(ParserRobustness, HugeLineJustUnderTheCap_OneDiagnosticQuotedShort) {
  std::string text = "ps.1.1\nmov r0, ";
  text += std::string(kMaxShaderBytes - text.size() - 1, 'x');
  text += "\n";
  const ParseResult r = Parse(text, "t.psh");
  ExpectWellFormed(r);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].code, "P003");
  EXPECT_LT(r.diagnostics[0].message.size(), 200u);  // the found text is cut
}

TEST(ParserRobustness, BinaryGarbage_WithoutNul_StopsAfterAFewDozenErrors) {
  std::mt19937 rng(7);
  std::string text = "ps.1.1\n";
  for (int i = 0; i < 200000; ++i) text += static_cast<char>(1 + rng() % 127);
  const ParseResult r = Parse(text, "t.psh");
  ExpectWellFormed(r);
  EXPECT_FALSE(r.program.has_value());
  EXPECT_LE(r.diagnostics.size(), 60u);
  EXPECT_EQ(r.diagnostics.back().code, "P014");
  EXPECT_EQ(r.diagnostics.back().severity, Severity::kNote);
}

TEST(ParserRobustness, WeirdUnicode_InCommentsIsFineOutsideIsAnError) {
  ExpectWellFormed(Parse("ps.1.1 ; \xF0\x9F\x98\x80 \xE2\x80\xAE\nmov r0, v0\n", "t.psh"));
  EXPECT_TRUE(Parse("ps.1.1 ; \xF0\x9F\x98\x80\nmov r0, v0\n", "t.psh").program.has_value());
  const ParseResult r = Parse("ps.1.1\nmov r0, v0\xC3\xA9\n", "t.psh");
  ExpectWellFormed(r);
  ASSERT_FALSE(r.diagnostics.empty());
  EXPECT_EQ(r.diagnostics[0].code, "P010");
}

TEST(ParserRobustness, TruncationsOfAValidShader_NeverCrash) {
  const std::string good =
      "ps.1.4\ndef c0, 0.5, -0.25, 1e-2, 1\ntexcrd r0.rgb, t0.xyz\ntexld r1, t1_dw.xyw\n"
      "mad_x4_sat r0.rgb, -r1_bx2, 1-c0.a, r0 /* c */\n+mov r0.a, r1.b\nphase\ntexld r2, r0_dz\n";
  for (size_t n = 0; n <= good.size(); ++n) ExpectWellFormed(Parse(good.substr(0, n), "t.psh"));
}

TEST(ParserRobustness, RandomMutations_NeverCrashAndParsedOnesRoundTrip) {
  const std::string good =
      "ps.1.1\ndef c0, 0.1, 0.2, 0.3, 0.074325\ntex t0\ntex t1\n"
      "dp3_sat r0.rgb, t0_bx2, v0_bx2\n+mad_x4_sat r1.a, -t0.a, 1-r1.a, c0.a\n"
      "mul_x4 r1.a, r1.a, r1.a\nmad r0.rgb, r0, t1, c0 ; end\n";
  const char kAlphabet[] = "rtcv0123456789._-+,; \n/*abgxyzwdsmqe\xC3\xA9\t\r";
  std::mt19937 rng(2024);
  int parsed = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    std::string text = good;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t pos = rng() % (text.size() + 1);
      const char c = kAlphabet[rng() % (sizeof(kAlphabet) - 1)];
      switch (rng() % 3) {
        case 0: text.insert(pos, 1, c); break;
        case 1:
          if (pos < text.size()) text.erase(pos, 1);
          break;
        default:
          if (pos < text.size()) text[pos] = c;
          break;
      }
    }
    const ParseResult r = Parse(text, "m.psh");
    ExpectWellFormed(r);
    if (!r.program) continue;
    ++parsed;
    const ParseResult again = Parse(Print(*r.program), "p.psh");
    ASSERT_TRUE(again.program) << text;
    EXPECT_TRUE(SameIr(*r.program, *again.program)) << text;
  }
  EXPECT_GT(parsed, 100);  // the loop exercises the printer too, not only error paths
}

}  // namespace
}  // namespace ps1x
