#include "asm/lexer.h"

#include <string>

namespace ps1x::lex {

namespace {

bool IsIdentStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool IsDigit(char c) {
  return c >= '0' && c <= '9';
}
bool IsIdentChar(char c) {
  return IsIdentStart(c) || IsDigit(c);
}
bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// One pass over the text keeping the current line and the offset where it starts.
class Lexer {
 public:
  Lexer(std::string_view text, const std::string& file, Diagnostics* diagnostics)
      : m_text(text), m_file(file), m_diagnostics(diagnostics) {}

  std::vector<Token> Run() {
    while (m_pos < m_text.size()) Step();
    Push(TokenKind::kEnd, m_pos, m_pos);
    return std::move(m_tokens);
  }

 private:
  char At(size_t i) const { return i < m_text.size() ? m_text[i] : '\0'; }

  void Push(TokenKind kind, size_t begin, size_t end) {
    Token t;
    t.kind = kind;
    t.text = m_text.substr(begin, end - begin);
    t.offset = begin;
    t.loc = {m_line, static_cast<int>(begin - m_line_start) + 1};
    m_tokens.push_back(t);
  }

  void NewLine(size_t newline_pos) {
    Push(TokenKind::kNewline, newline_pos, newline_pos + 1);
    ++m_line;
    m_line_start = newline_pos + 1;
  }

  void SkipToLineEnd() {
    while (m_pos < m_text.size() && m_text[m_pos] != '\n') ++m_pos;
  }

  void BlockComment() {
    const size_t start = m_pos;
    const SourceLoc start_loc{m_line, static_cast<int>(start - m_line_start) + 1};
    m_pos += 2;
    bool spanned = false;
    size_t first_newline = 0;
    while (m_pos < m_text.size() && !(m_text[m_pos] == '*' && At(m_pos + 1) == '/')) {
      if (m_text[m_pos] == '\n') {
        if (!spanned) first_newline = m_pos;
        spanned = true;
        ++m_line;
        m_line_start = m_pos + 1;
      }
      ++m_pos;
    }
    if (m_pos >= m_text.size()) {
      m_diagnostics->push_back({Severity::kError, "P013", m_file, start_loc,
                                "expected '*/' to close the comment, found the end of the input"});
    } else {
      m_pos += 2;
    }
    if (spanned) {
      // The line break belongs to the comment's first line; later tokens keep their own lines.
      Token t;
      t.kind = TokenKind::kNewline;
      t.text = m_text.substr(first_newline, 1);
      t.offset = first_newline;
      t.loc = start_loc;
      m_tokens.push_back(t);
    }
  }

  void Number() {
    const size_t start = m_pos;
    while (IsDigit(At(m_pos))) ++m_pos;
    if (At(m_pos) == '.') {
      ++m_pos;
      while (IsDigit(At(m_pos))) ++m_pos;
    }
    if (At(m_pos) == 'e' || At(m_pos) == 'E') {
      size_t p = m_pos + 1;
      if (At(p) == '+' || At(p) == '-') ++p;
      if (IsDigit(At(p))) {
        while (IsDigit(At(p))) ++p;
        m_pos = p;
      }
    }
    Push(TokenKind::kNumber, start, m_pos);
  }

  void Step() {
    const char c = m_text[m_pos];
    if (c == '\n') {
      NewLine(m_pos);
      ++m_pos;
      return;
    }
    if (IsSpace(c)) {
      ++m_pos;
      return;
    }
    if (c == ';' || (c == '/' && At(m_pos + 1) == '/')) {
      SkipToLineEnd();
      return;
    }
    if (c == '/' && At(m_pos + 1) == '*') {
      BlockComment();
      return;
    }
    if (IsIdentStart(c)) {
      const size_t start = m_pos;
      while (IsIdentChar(At(m_pos))) ++m_pos;
      Push(TokenKind::kIdent, start, m_pos);
      return;
    }
    if (IsDigit(c)) {
      Number();
      return;
    }
    struct Punct {
      char c;
      TokenKind kind;
    };
    static constexpr Punct kPunct[] = {
        {',', TokenKind::kComma},
        {'+', TokenKind::kPlus},
        {'-', TokenKind::kMinus},
        {'.', TokenKind::kDot},
    };
    for (const auto& p : kPunct) {
      if (p.c == c) {
        Push(p.kind, m_pos, m_pos + 1);
        ++m_pos;
        return;
      }
    }
    // A run of bytes that start no token becomes one invalid token (bounded token count on
    // binary input).
    const size_t start = m_pos;
    while (m_pos < m_text.size()) {
      const char d = m_text[m_pos];
      if (d == '\n' || IsSpace(d) || IsIdentChar(d) || d == ',' || d == '+' || d == '-' ||
          d == '.' || d == ';' || d == '/')
        break;
      ++m_pos;
    }
    if (m_pos == start) ++m_pos;  // a lone '/' that starts no comment
    Push(TokenKind::kInvalid, start, m_pos);
  }

  std::string_view m_text;
  const std::string& m_file;
  Diagnostics* m_diagnostics;
  size_t m_pos = 0;
  int m_line = 1;
  size_t m_line_start = 0;
  std::vector<Token> m_tokens;
};

}  // namespace

std::vector<Token> Lex(std::string_view text, const std::string& file, Diagnostics* diagnostics) {
  return Lexer(text, file, diagnostics).Run();
}

std::string_view KindName(TokenKind k) {
  switch (k) {
    case TokenKind::kIdent: return "a name";
    case TokenKind::kNumber: return "a number";
    case TokenKind::kComma: return "','";
    case TokenKind::kPlus: return "'+'";
    case TokenKind::kMinus: return "'-'";
    case TokenKind::kDot: return "'.'";
    case TokenKind::kNewline: return "the end of the line";
    case TokenKind::kEnd: return "the end of the input";
    case TokenKind::kInvalid: return "an unexpected character";
  }
  return "a token";
}

}  // namespace ps1x::lex
