#include "asm/lexer.h"

#include <gtest/gtest.h>

namespace ps1x::lex {
namespace {

std::vector<Token> LexOk(std::string_view text) {
  Diagnostics d;
  std::vector<Token> t = Lex(text, "t.psh", &d);
  EXPECT_TRUE(d.empty());
  return t;
}

TEST(Lexer, KindsTextAndLocations_OfOneInstruction) {
  // Columns counted by hand on "+mad_x4 r0.a, -t0, 1-c1" (1-based bytes).
  const auto t = LexOk("+mad_x4 r0.a, -t0, 1-c1");
  struct Want {
    TokenKind kind;
    std::string_view text;
    int col;
  };
  const Want want[] = {
      {TokenKind::kPlus, "+", 1},   {TokenKind::kIdent, "mad_x4", 2},
      {TokenKind::kIdent, "r0", 9}, {TokenKind::kDot, ".", 11},
      {TokenKind::kIdent, "a", 12}, {TokenKind::kComma, ",", 13},
      {TokenKind::kMinus, "-", 15}, {TokenKind::kIdent, "t0", 16},
      {TokenKind::kComma, ",", 18}, {TokenKind::kNumber, "1", 20},
      {TokenKind::kMinus, "-", 21}, {TokenKind::kIdent, "c1", 22},
      {TokenKind::kEnd, "", 24},
  };
  ASSERT_EQ(t.size(), std::size(want));
  for (size_t i = 0; i < t.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(t[i].kind, want[i].kind);
    EXPECT_EQ(t[i].text, want[i].text);
    EXPECT_EQ(t[i].loc.line, 1);
    EXPECT_EQ(t[i].loc.col, want[i].col);
  }
}

TEST(Lexer, Numbers_TakeFractionAndExponentButNotTheInvertMinus) {
  const auto t = LexOk("1.25e-3 1- 0.5 7e 1.4");
  ASSERT_GE(t.size(), 7u);
  EXPECT_EQ(t[0].text, "1.25e-3");
  EXPECT_EQ(t[1].text, "1");
  EXPECT_EQ(t[2].kind, TokenKind::kMinus);
  EXPECT_EQ(t[3].text, "0.5");
  EXPECT_EQ(t[4].text, "7");  // "e" without digits is not an exponent
  EXPECT_EQ(t[5].kind, TokenKind::kIdent);
  EXPECT_EQ(t[6].text, "1.4");
}

TEST(Lexer, Comments_AllThreeKindsAreDropped) {
  const auto t = LexOk("mov ; a\n// b\nadd /* c */ x\n");
  std::vector<std::string_view> texts;
  for (const auto& x : t)
    if (x.kind == TokenKind::kIdent) texts.push_back(x.text);
  EXPECT_EQ(texts, (std::vector<std::string_view>{"mov", "add", "x"}));
  EXPECT_EQ(t.back().kind, TokenKind::kEnd);
}

TEST(Lexer, MultiLineBlockComment_KeepsLineNumbersAndSeparatesLines) {
  const auto t = LexOk("a /* x\ny\nz */ b\nc");
  // a(1:1) NL b(3:6) NL c(4:1) END
  ASSERT_EQ(t.size(), 6u);
  EXPECT_EQ(t[0].text, "a");
  EXPECT_EQ(t[1].kind, TokenKind::kNewline);
  EXPECT_EQ(t[2].text, "b");
  EXPECT_EQ(t[2].loc, (SourceLoc{3, 6}));
  EXPECT_EQ(t[3].kind, TokenKind::kNewline);
  EXPECT_EQ(t[4].loc, (SourceLoc{4, 1}));
}

TEST(Lexer, Crlf_CarriageReturnIsSpace) {
  const auto t = LexOk("mov\r\nadd\r\n");
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t[2].text, "add");
  EXPECT_EQ(t[2].loc, (SourceLoc{2, 1}));
}

TEST(Lexer, UnterminatedBlockComment_IsP013AtItsStart) {
  Diagnostics d;
  Lex("mov\n  /* open", "t.psh", &d);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].code, "P013");
  EXPECT_EQ(d[0].loc, (SourceLoc{2, 3}));
}

TEST(Lexer, InvalidBytes_OneTokenPerRun) {
  const auto t = LexOk("a @#$ b \xC3\xA9");
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t[1].kind, TokenKind::kInvalid);
  EXPECT_EQ(t[1].text, "@#$");
  EXPECT_EQ(t[3].kind, TokenKind::kInvalid);
  EXPECT_EQ(t[3].text, "\xC3\xA9");
}

}  // namespace
}  // namespace ps1x::lex
