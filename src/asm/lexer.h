// Text -> tokens for the ps.1.x assembler. Line-oriented: an instruction ends at a newline, so
// newlines are tokens. Comments (`;` and `//` to end of line, `/* ... */`) are dropped; a block
// comment that spans lines yields one newline token so the lines around it stay separate.
// Columns are 1-based byte offsets within the line (what FormatDiagnostic's caret counts).
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

#include "common/diagnostic.h"

namespace ps1x::lex {

enum class TokenKind {
  kIdent,    // [A-Za-z_][A-Za-z0-9_]*: mnemonics with modifiers, registers with modifiers, masks
  kNumber,   // [0-9]+(.[0-9]*)?([eE][+-]?[0-9]+)?: def values, the "1" of "1-", version "1.4"
  kComma,    // ,
  kPlus,     // +  (co-issue prefix, or a sign in def)
  kMinus,    // -  (negate, the "-" of "1-", or a sign in def)
  kDot,      // .  (mask / selector, or part of "ps.1.1")
  kNewline,  // end of a line
  kEnd,      // end of input (always the last token)
  kInvalid,  // a run of bytes that start no token (punctuation, non-ASCII): a syntax error
};

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::string_view text;  // view into the lexed text
  size_t offset = 0;      // byte offset of text in the lexed text
  SourceLoc loc;
  size_t End() const { return offset + text.size(); }
};

// Never fails: an unterminated block comment adds diagnostic P013 and runs to the end of input.
std::vector<Token> Lex(std::string_view text, const std::string& file, Diagnostics* diagnostics);

std::string_view KindName(TokenKind k);

}  // namespace ps1x::lex
