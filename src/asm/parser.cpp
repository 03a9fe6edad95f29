// The ps.1.x parser: tokens -> Program. Syntax only (parser.h); codes in diagnostic_codes.md.
// One statement per line; an error skips the rest of its line, so one bad line gives one
// diagnostic and the following lines are still checked.
#include "asm/parser.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "asm/lexer.h"

namespace ps1x {

namespace {

using lex::Token;
using lex::TokenKind;

// More errors than this on one input are noise (binary garbage): stop and say so.
constexpr int kMaxErrors = 50;
// Text quoted in a message is cut to this many bytes.
constexpr size_t kMaxQuoted = 40;

// ---------------------------------------------------------------------------------------------
// Tables (CONTRIBUTING.md style rule 3)

struct ShiftRow {
  std::string_view name;
  int shift;
};
// Instruction modifiers, section 6.2. Legality per version is the validator's.
constexpr ShiftRow kShifts[] = {
    {"x2", 1}, {"x4", 2}, {"x8", 3}, {"d2", -1}, {"d4", -2}, {"d8", -3},
};

struct SourceModRow {
  std::string_view name;
  uint8_t bit;
};
// Source modifiers written as suffixes, section 6.3 and 5.2 (_db/_da are the DX8 spellings of
// _dz/_dw).
constexpr SourceModRow kSourceMods[] = {
    {"bias", kModBias}, {"bx2", kModBx2}, {"x2", kModX2}, {"dz", kModDz},
    {"db", kModDz},     {"dw", kModDw},   {"da", kModDw},
};

// Source selectors, section 6.4 (replicates) and 5.2 (texld/texcrd .xyz/.xyw). Microsoft's
// "source register swizzling" page defines a selector shorter than four letters as its last letter
// repeated (.w = .wwww, .xyz = .xyzz), and either letter set names a component (r=x ... a=w), so
// a spelling is read as four component indices and looked up here. Which of these a version and
// an instruction allow is the validator's (docs/hardware.md 6.4).
constexpr std::string_view kComponentLetters[] = {"rx", "gy", "bz", "aw"};

struct SelectorRow {
  uint8_t components[4];
  Selector selector;
  TexSwizzle swizzle;
};
constexpr SelectorRow kSelectors[] = {
    {{0, 1, 2, 3}, Selector::kNone, TexSwizzle::kNone},  // the default, written out
    {{0, 0, 0, 0}, Selector::kR, TexSwizzle::kNone},
    {{1, 1, 1, 1}, Selector::kG, TexSwizzle::kNone},
    {{2, 2, 2, 2}, Selector::kB, TexSwizzle::kNone},
    {{3, 3, 3, 3}, Selector::kA, TexSwizzle::kNone},
    {{0, 1, 2, 2}, Selector::kNone, TexSwizzle::kXyz},
    {{0, 1, 3, 3}, Selector::kNone, TexSwizzle::kXyw},
};

// The row a selector's letters spell, or nullptr.
const SelectorRow* FindSelector(std::string_view letters) {
  if (letters.empty() || letters.size() > 4) return nullptr;
  uint8_t c[4] = {};
  for (size_t i = 0; i < 4; ++i) {
    if (i >= letters.size()) {
      c[i] = c[i - 1];
      continue;
    }
    const char l = static_cast<char>(std::tolower(static_cast<unsigned char>(letters[i])));
    size_t k = 0;
    while (k < 4 && kComponentLetters[k].find(l) == std::string_view::npos) ++k;
    if (k == 4) return nullptr;
    c[i] = static_cast<uint8_t>(k);
  }
  for (const auto& r : kSelectors)
    if (std::equal(c, c + 4, r.components)) return &r;
  return nullptr;
}

// The selectors a version allows, for the message that rejects another (docs/hardware.md 6.4).
std::string ExpectedSelectors(int major, int minor) {
  const char* list = major == 1 && minor < 4
                         ? ".a (.w), or .b (.z) in an instruction writing .a alone"
                         : ".r .g .b .a (.x .y .z .w), or .xyz .xyw (.rgb .rga) on a texld/texcrd "
                           "source";
  return fmt::format(
      "expected a ps.{}.{} selector: {}; a short selector is its last letter "
      "repeated (.a = .aaaa)",
      major, minor, list);
}

struct RegFileRow {
  char letter;
  RegFile file;
};
constexpr RegFileRow kRegFiles[] = {
    {'r', RegFile::kTemp},
    {'t', RegFile::kTexture},
    {'c', RegFile::kConst},
    {'v', RegFile::kColor},
};

// Write-mask spellings, section 6.5: either set, letters in component order.
constexpr std::string_view kMaskSpellings[] = {"rgba", "xyzw"};

// ---------------------------------------------------------------------------------------------
// Small helpers

char Lower(char c) {
  return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
}

std::string LowerString(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = Lower(c);
  return out;
}

bool EqualNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (Lower(a[i]) != Lower(b[i])) return false;
  return true;
}

bool AllDigits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

// Quotes text for a message: cut at kMaxQuoted bytes (on a UTF-8 boundary), control bytes escaped.
std::string Quote(std::string_view s) {
  std::string out = "'";
  size_t n = s.size();
  bool cut = false;
  if (n > kMaxQuoted) {
    n = kMaxQuoted;
    while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
    cut = true;
  }
  for (size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7F)
      out += fmt::format("\\x{:02x}", c);
    else
      out += static_cast<char>(c);
  }
  if (cut) out += "...";
  out += "'";
  return out;
}

std::string Found(const Token& t) {
  switch (t.kind) {
    case TokenKind::kNewline:
    case TokenKind::kEnd: return std::string(lex::KindName(t.kind));
    case TokenKind::kIdent:
    case TokenKind::kNumber:
    case TokenKind::kComma:
    case TokenKind::kPlus:
    case TokenKind::kMinus:
    case TokenKind::kDot:
    case TokenKind::kInvalid: return Quote(t.text);
  }
  return Quote(t.text);
}

// An identifier split at '_': "mul_x4_sat" -> "mul", "x4", "sat". A suffix's loc is its '_'.
struct Piece {
  std::string_view text;
  SourceLoc loc;
};

std::vector<Piece> SplitPieces(const Token& t) {
  std::vector<Piece> pieces;
  size_t start = 0;
  SourceLoc loc = t.loc;
  for (size_t i = 0; i <= t.text.size(); ++i) {
    if (i == t.text.size() || t.text[i] == '_') {
      pieces.push_back({t.text.substr(start, i - start), loc});
      start = i + 1;
      loc = {t.loc.line, t.loc.col + static_cast<int>(i)};
    }
  }
  return pieces;
}

// ---------------------------------------------------------------------------------------------
// Input screening (P000): size, NUL bytes, UTF-8.

SourceLoc LocOfOffset(std::string_view text, size_t offset) {
  SourceLoc loc{1, 1};
  size_t line_start = 0;
  for (size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++loc.line;
      line_start = i + 1;
    }
  }
  loc.col = static_cast<int>(offset - line_start) + 1;
  return loc;
}

// Offset of the first byte that is not part of a well-formed UTF-8 sequence, or npos.
size_t FirstInvalidUtf8(std::string_view s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte (RFC 3629 table)
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;  // no overlong forms
      if (c == 0xED) hi = 0x9F;  // no surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;  // nothing above U+10FFFF
    } else {
      return i;
    }
    if (i + len > s.size()) return i;
    for (size_t k = 1; k < len; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      const unsigned min = k == 1 ? lo : 0x80, max = k == 1 ? hi : 0xBF;
      if (d < min || d > max) return i;
    }
    i += len;
  }
  return std::string_view::npos;
}

// ---------------------------------------------------------------------------------------------

class Parser {
 public:
  Parser(std::string_view text, const std::string& file) : m_text(text), m_file(file) {}

  ParseResult Run() {
    m_program.file = m_file;
    m_tokens = lex::Lex(m_text, m_file, &m_diagnostics);
    m_errors = CountSeverity(m_diagnostics, Severity::kError);
    while (!AtEnd() && m_errors < kMaxErrors) {
      if (Peek().kind == TokenKind::kNewline) {
        ++m_pos;
        continue;
      }
      if (!Statement()) SkipLine();
    }
    const bool stopped = m_errors >= kMaxErrors && !AtEnd();
    const SourceLoc stop_loc = Peek().loc;
    if (!m_have_version && !m_reported_missing_version) {
      // Nothing but comments and blank lines (or nothing at all).
      Error("P001", {1, 1},
            "expected a version line (ps.1.1, ps.1.2, ps.1.3 or ps.1.4), found no instructions");
    }
    // Lexer diagnostics (P013) were added first; report everything in source order.
    std::stable_sort(
        m_diagnostics.begin(), m_diagnostics.end(), [](const Diagnostic& a, const Diagnostic& b) {
          return a.loc.line != b.loc.line ? a.loc.line < b.loc.line : a.loc.col < b.loc.col;
        });
    if (stopped)
      m_diagnostics.push_back({Severity::kNote, "P014", m_file, stop_loc,
                               fmt::format("stopped after {} errors", kMaxErrors)});
    ParseResult result;
    if (m_have_version) result.version = m_program.version;
    if (!HasErrors(m_diagnostics)) result.program = std::move(m_program);
    result.diagnostics = std::move(m_diagnostics);
    return result;
  }

 private:
  // --- token access ---
  const Token& Peek(size_t ahead = 0) const {
    const size_t i = m_pos + ahead;
    return i < m_tokens.size() ? m_tokens[i] : m_tokens.back();
  }
  bool AtEnd() const { return Peek().kind == TokenKind::kEnd; }
  bool AtLineEnd() const {
    return Peek().kind == TokenKind::kNewline || Peek().kind == TokenKind::kEnd;
  }
  const Token& Next() {
    const Token& t = Peek();
    if (m_pos < m_tokens.size() - 1) ++m_pos;
    return t;
  }
  void SkipLine() {
    while (!AtLineEnd()) ++m_pos;
  }

  bool Error(const char* code, SourceLoc loc, std::string message) {
    m_diagnostics.push_back({Severity::kError, code, m_file, loc, std::move(message)});
    ++m_errors;
    return false;
  }

  // The source text from token `first` to the end of the last token before the line end.
  std::string LineText(size_t first) const {
    size_t last = first;
    for (size_t i = first; i < m_tokens.size(); ++i) {
      const TokenKind k = m_tokens[i].kind;
      if (k == TokenKind::kNewline || k == TokenKind::kEnd) break;
      last = i;
    }
    const size_t begin = m_tokens[first].offset;
    return std::string(m_text.substr(begin, m_tokens[last].End() - begin));
  }

  // The text of the run of tokens starting at the current one with no space between them.
  std::string_view AdjacentSpan(size_t from) const {
    size_t end = m_tokens[from].End();
    for (size_t i = from + 1; i < m_tokens.size(); ++i) {
      const TokenKind k = m_tokens[i].kind;
      if (m_tokens[i].offset != end || k == TokenKind::kNewline || k == TokenKind::kEnd ||
          k == TokenKind::kComma)
        break;
      end = m_tokens[i].End();
    }
    return m_text.substr(m_tokens[from].offset, end - m_tokens[from].offset);
  }

  // --- statements ---
  bool Statement() {
    const size_t first = m_pos;
    const Token& head = Peek();
    Instruction ins;
    ins.loc = head.loc;
    if (head.kind == TokenKind::kPlus) {
      ins.coissue = true;
      Next();
    }
    const Token& mnemonic = Peek();
    if (mnemonic.kind != TokenKind::kIdent) {
      return Error("P002", mnemonic.loc,
                   fmt::format("expected an instruction (for example mov, mad, tex), found {}",
                               Found(mnemonic)));
    }
    const std::vector<Piece> pieces = SplitPieces(mnemonic);
    const std::string name = LowerString(pieces[0].text);
    if (name == "ps" || name == "vs") {
      if (ins.coissue)
        return Error("P010", head.loc, "expected an instruction after '+', found the version line");
      const bool ok = VersionLine();
      // A malformed version line has been reported; do not report it missing as well.
      m_reported_missing_version = true;
      return ok;
    }
    const std::optional<Opcode> op = LookupOpcode(pieces[0].text);
    if (!op) {
      return Error("P002", mnemonic.loc,
                   fmt::format("expected an instruction (for example mov, mad, tex), found {}",
                               Quote(pieces[0].text)));
    }
    if (!m_have_version && !m_reported_missing_version) {
      m_reported_missing_version = true;
      Error("P001", head.loc,
            fmt::format("expected the version line (ps.1.1 .. ps.1.4) before the first "
                        "instruction, found {}",
                        Quote(mnemonic.text)));
    }
    Next();
    ins.op = *op;
    const OpcodeInfo& info = Info(*op);
    const bool structural = info.kind == OpKind::kDef || info.kind == OpKind::kPhase;
    if (structural && ins.coissue)
      return Error("P012", head.loc,
                   fmt::format("expected an arithmetic instruction after the co-issue '+', found "
                               "'{}'",
                               info.name));
    if (!InstructionModifiers(pieces, structural, info, &ins)) return false;

    const int wanted = info.kind == OpKind::kDef ? 5 : (info.has_dst ? 1 : 0) + info.num_sources;
    if (!OperandCount(info, wanted, mnemonic)) return false;

    if (info.kind == OpKind::kDef) {
      if (!DefOperands(&ins)) return false;
    } else {
      if (info.has_dst) {
        Dest d;
        if (!Destination(&d)) return false;
        ins.dst = d;
      }
      for (int i = 0; i < info.num_sources; ++i) {
        if (!Comma()) return false;
        Source s;
        if (!SourceOperand(&s)) return false;
        ins.srcs.push_back(s);
      }
    }
    if (!AtLineEnd())
      return Error("P010", Peek().loc,
                   fmt::format("expected ',' or the end of the line, found {}", Found(Peek())));
    ins.text = LineText(first);
    m_program.instructions.push_back(std::move(ins));
    return true;
  }

  bool VersionLine() {
    const Token& head = Peek();
    const std::vector<Piece> pieces = SplitPieces(head);
    const bool vertex = EqualNoCase(pieces[0].text, "vs");
    std::string_view major, minor;
    std::string_view spelled = AdjacentSpan(m_pos);
    Next();
    if (pieces.size() == 3) {  // ps_1_1
      major = pieces[1].text;
      minor = pieces[2].text;
    } else if (pieces.size() == 1 && Peek().kind == TokenKind::kDot &&
               Peek(1).kind == TokenKind::kNumber) {  // ps.1.1 (the number token is "1.1")
      Next();
      const std::string_view num = Next().text;
      const size_t dot = num.find('.');
      if (dot != std::string_view::npos) {
        major = num.substr(0, dot);
        minor = num.substr(dot + 1);
      }
    }
    const std::string expected = "expected a version ps.1.1, ps.1.2, ps.1.3 or ps.1.4";
    if (vertex)
      return Error("P008", head.loc,
                   fmt::format("{}, found the vertex shader version {}", expected, Quote(spelled)));
    if (!AllDigits(major) || !AllDigits(minor) || major.size() > 2 || minor.size() > 2)
      return Error("P008", head.loc, fmt::format("{}, found {}", expected, Quote(spelled)));
    const int maj = std::stoi(std::string(major)), min = std::stoi(std::string(minor));
    if (maj == 1 && min == 0)
      return Error("P008", head.loc,
                   fmt::format("{}, found ps.1.0, which D3D9 dropped and ps1x does not support "
                               "(it has other slot and read-port limits)",
                               expected));
    if (maj != 1 || min < 1 || min > 4)
      return Error(
          "P008", head.loc,
          fmt::format("{}, found {} (ps1x emulates ps.1.x only)", expected, Quote(spelled)));
    if (!AtLineEnd())
      return Error(
          "P010", Peek().loc,
          fmt::format("expected the end of the line after the version, found {}", Found(Peek())));
    if (m_have_version)
      return Error("P011", head.loc,
                   fmt::format("expected one version line, found a second one (the first is on "
                               "line {})",
                               m_program.version_loc.line));
    if (!m_program.instructions.empty() && !m_reported_missing_version) {
      m_reported_missing_version = true;
      return Error("P001", head.loc,
                   "expected the version line before every instruction, found it after one");
    }
    m_have_version = true;
    m_program.version = {maj, min};
    m_program.version_loc = head.loc;
    return true;
  }

  bool InstructionModifiers(const std::vector<Piece>& pieces, bool structural,
                            const OpcodeInfo& info, Instruction* ins) {
    bool have_shift = false;
    for (size_t i = 1; i < pieces.size(); ++i) {
      const Piece& p = pieces[i];
      if (i == 1) ins->modifier_loc = p.loc;
      if (structural || info.kind == OpKind::kNop)
        return Error("P004", p.loc,
                     fmt::format("expected no modifier on '{}', found {}", info.name,
                                 Quote(fmt::format("_{}", p.text))));
      const std::string m = LowerString(p.text);
      if (m == "sat") {
        if (ins->saturate) return Error("P004", p.loc, "expected '_sat' once, found it twice");
        ins->saturate = true;
        continue;
      }
      bool found = false;
      for (const auto& row : kShifts) {
        if (row.name != m) continue;
        if (have_shift)
          return Error("P004", p.loc,
                       fmt::format("expected at most one shift (_x2 _x4 _x8 _d2 _d4 _d8), found "
                                   "a second one {}",
                                   Quote(fmt::format("_{}", p.text))));
        have_shift = true;
        ins->shift = row.shift;
        found = true;
      }
      if (!found)
        return Error("P004", p.loc,
                     fmt::format("expected an instruction modifier (_x2 _x4 _x8 _d2 _d4 _d8 "
                                 "_sat), found {}",
                                 Quote(fmt::format("_{}", p.text))));
    }
    return true;
  }

  // Counts the comma-separated operands on the rest of the line and compares with the table.
  bool OperandCount(const OpcodeInfo& info, int wanted, const Token& mnemonic) {
    int found = 0;
    SourceLoc extra_loc;
    bool start_of_operand = true;
    for (size_t i = m_pos; i < m_tokens.size(); ++i) {
      const Token& t = m_tokens[i];
      if (t.kind == TokenKind::kNewline || t.kind == TokenKind::kEnd) break;
      if (start_of_operand) {
        ++found;
        if (found == wanted + 1) extra_loc = t.loc;
        start_of_operand = false;
      }
      if (t.kind == TokenKind::kComma) {
        start_of_operand = true;
        if (found == wanted && extra_loc.line == 0) extra_loc = t.loc;
      }
    }
    if (start_of_operand && found > 0) ++found;  // a trailing comma: an empty last operand
    if (found == wanted) return true;
    std::string shape;
    if (info.kind == OpKind::kDef)
      shape = "c# and 4 numbers";
    else if (wanted == 0)
      shape = "no operands";
    else if (info.has_dst)
      shape = wanted == 1 ? "a destination"
                          : fmt::format("a destination and {} source{}", wanted - 1,
                                        wanted == 2 ? "" : "s");
    else
      shape = fmt::format("{} sources", wanted);
    return Error("P006", found > wanted ? extra_loc : mnemonic.loc,
                 fmt::format("expected {} operand{} for '{}' ({}), found {}", wanted,
                             wanted == 1 ? "" : "s", info.name, shape, found));
  }

  bool Comma() {
    if (Peek().kind == TokenKind::kComma) {
      Next();
      return true;
    }
    return Error("P010", Peek().loc,
                 fmt::format("expected ',' between operands, found {}", Found(Peek())));
  }

  // A register name such as "r0" or "C7": letter then 1-2 digits.
  bool RegisterName(const Piece& p, Register* reg, const char* role) {
    const std::string expected = fmt::format("expected {} register (r#, t#, c#, v#), found ", role);
    if (p.text.empty()) return Error("P003", p.loc, expected + "nothing");
    const char letter = Lower(p.text[0]);
    const RegFileRow* row = nullptr;
    for (const auto& r : kRegFiles)
      if (r.letter == letter) row = &r;
    const std::string_view digits = p.text.substr(1);
    if (!row || !AllDigits(digits)) return Error("P003", p.loc, expected + Quote(p.text));
    if (digits.size() > 2)
      return Error("P003", p.loc,
                   fmt::format("expected a register number 0..99, found {}", Quote(p.text)));
    reg->file = row->file;
    reg->index = std::stoi(std::string(digits));
    return true;
  }

  bool Destination(Dest* d) {
    const Token& t = Peek();
    if (t.kind != TokenKind::kIdent)
      return Error(
          "P003", t.loc,
          fmt::format("expected a destination register (r#, t#, c#, v#), found {}", Found(t)));
    const std::vector<Piece> pieces = SplitPieces(t);
    d->loc = t.loc;
    if (!RegisterName(pieces[0], &d->reg, "a destination")) return false;
    if (pieces.size() > 1)
      return Error("P004", pieces[1].loc,
                   fmt::format("expected no modifier on a destination register, found {} (an "
                               "instruction modifier goes on the mnemonic)",
                               Quote(fmt::format("_{}", pieces[1].text))));
    Next();
    if (Peek().kind != TokenKind::kDot) return true;
    d->mask_loc = Next().loc;
    const Token& m = Peek();
    if (m.kind != TokenKind::kIdent)
      return Error("P005", m.loc,
                   fmt::format("expected a write mask (r, g, b, a or x, y, z, w in order) after "
                               "'.', found {}",
                               Found(m)));
    Next();
    return WriteMask(m, d);
  }

  bool WriteMask(const Token& m, Dest* d) {
    const std::string text = LowerString(m.text);
    const std::string message =
        fmt::format("expected a write mask of r, g, b, a (or x, y, z, w) in that order, found {}",
                    Quote(m.text));
    for (std::string_view spelling : kMaskSpellings) {
      if (spelling.find(text[0]) == std::string_view::npos) continue;
      uint8_t mask = 0;
      size_t last = 0;
      for (size_t i = 0; i < text.size(); ++i) {
        const size_t bit = spelling.find(text[i]);
        if (bit == std::string_view::npos || (i > 0 && bit <= last))
          return Error("P005", m.loc, message);
        last = bit;
        mask = static_cast<uint8_t>(mask | (1u << bit));
      }
      d->mask = mask;
      d->mask_written = true;
      return true;
    }
    return Error("P005", m.loc, message);
  }

  bool SourceModifier(const Piece& p, Source* s) {
    const std::string m = LowerString(p.text);
    if (s->modifier_loc.line == 0) s->modifier_loc = p.loc;
    for (const auto& row : kSourceMods) {
      if (row.name != m) continue;
      if (s->mods & row.bit)
        return Error("P004", p.loc,
                     fmt::format("expected each source modifier once, found {} again",
                                 Quote(fmt::format("_{}", p.text))));
      s->mods = static_cast<uint8_t>(s->mods | row.bit);
      return true;
    }
    return Error("P004", p.loc,
                 fmt::format("expected a source modifier (_bias _bx2 _x2 _dz _db _dw _da), "
                             "found {}",
                             Quote(fmt::format("_{}", p.text))));
  }

  bool SourceOperand(Source* s) {
    if (Peek().kind == TokenKind::kMinus) {
      s->mods |= kModNegate;
      s->modifier_loc = Next().loc;
    }
    if (Peek().kind == TokenKind::kNumber && Peek().text == "1" &&
        Peek(1).kind == TokenKind::kMinus) {
      s->mods |= kModInvert;
      if (s->modifier_loc.line == 0) s->modifier_loc = Peek().loc;
      Next();
      Next();
    }
    const Token& t = Peek();
    if (t.kind != TokenKind::kIdent)
      return Error("P003", t.loc,
                   fmt::format("expected a source register (r#, t#, c#, v#), found {}",
                               t.kind == TokenKind::kNumber || t.kind == TokenKind::kMinus ||
                                       t.kind == TokenKind::kDot
                                   ? Quote(AdjacentSpan(m_pos))
                                   : Found(t)));
    const std::vector<Piece> pieces = SplitPieces(t);
    s->loc = t.loc;
    if (!RegisterName(pieces[0], &s->reg, "a source")) return false;
    for (size_t i = 1; i < pieces.size(); ++i)
      if (!SourceModifier(pieces[i], s)) return false;
    Next();
    if (Peek().kind != TokenKind::kDot) return true;
    s->selector_loc = Next().loc;
    const Token& sel = Peek();
    const std::string expected =
        ExpectedSelectors(m_program.version.major, m_program.version.minor);
    if (sel.kind != TokenKind::kIdent)
      return Error("P009", sel.loc, fmt::format("{}, found {} after '.'", expected, Found(sel)));
    Next();
    const std::vector<Piece> sel_pieces = SplitPieces(sel);
    const SelectorRow* row = FindSelector(sel_pieces[0].text);
    if (!row)
      return Error(
          "P009", sel.loc,
          fmt::format("{}, found {}", expected, Quote("." + std::string(sel_pieces[0].text))));
    s->selector = row->selector;
    s->swizzle = row->swizzle;
    // ".xyw_dw": a projective-divide modifier written after the selection (section 5.2).
    for (size_t i = 1; i < sel_pieces.size(); ++i)
      if (!SourceModifier(sel_pieces[i], s)) return false;
    return true;
  }

  bool DefOperands(Instruction* ins) {
    const Token& t = Peek();
    if (t.kind != TokenKind::kIdent)
      return Error("P003", t.loc,
                   fmt::format("expected a constant register c# after 'def', found {}", Found(t)));
    const std::vector<Piece> pieces = SplitPieces(t);
    Dest d;
    d.loc = t.loc;
    if (!RegisterName(pieces[0], &d.reg, "a constant")) return false;
    if (d.reg.file != RegFile::kConst)
      return Error(
          "P003", t.loc,
          fmt::format("expected a constant register c# after 'def', found {}", Quote(t.text)));
    if (pieces.size() > 1)
      return Error("P004", pieces[1].loc,
                   fmt::format("expected no modifier on the def register, found {}",
                               Quote(fmt::format("_{}", pieces[1].text))));
    Next();
    if (Peek().kind == TokenKind::kDot)
      return Error("P005", Peek().loc,
                   "expected no write mask on the def register (def writes "
                   "all four components), found '.'");
    ins->dst = d;
    for (int i = 0; i < 4; ++i) {
      if (!Comma()) return false;
      ins->def_locs[static_cast<size_t>(i)] = Peek().loc;
      if (!DefNumber(&ins->def_values[static_cast<size_t>(i)])) return false;
    }
    return true;
  }

  // A def value: optional sign, decimal digits with optional fraction and exponent, optional 'f'.
  bool DefNumber(float* value) {
    const Token& t = Peek();
    if (AtLineEnd() || t.kind == TokenKind::kComma)
      return Error("P007", t.loc, fmt::format("expected a number, found {}", Found(t)));
    const std::string_view span = AdjacentSpan(m_pos);
    const size_t span_end = t.offset + span.size();
    while (!AtLineEnd() && Peek().offset < span_end) Next();
    std::string_view body = span;
    bool negative = false;
    if (!body.empty() && (body[0] == '-' || body[0] == '+')) {
      negative = body[0] == '-';
      body.remove_prefix(1);
    }
    if (!body.empty() && (body.back() == 'f' || body.back() == 'F')) body.remove_suffix(1);
    const std::string message =
        fmt::format("expected a decimal number such as 0.5 or -1, found {}", Quote(span));
    // from_chars would also take "inf" and "nan": demand a digit or '.' first.
    if (body.empty() || !((body[0] >= '0' && body[0] <= '9') || body[0] == '.'))
      return Error("P007", t.loc, message);
    float v = 0.0f;
    const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), v);
    if (ec == std::errc::result_out_of_range)
      return Error(
          "P007", t.loc,
          fmt::format("expected a number within 32-bit float range, found {}", Quote(span)));
    if (ec != std::errc() || end != body.data() + body.size() || !std::isfinite(v))
      return Error("P007", t.loc, message);
    *value = negative ? -v : v;
    return true;
  }

  std::string_view m_text;
  const std::string& m_file;
  std::vector<Token> m_tokens;
  size_t m_pos = 0;
  Diagnostics m_diagnostics;
  int m_errors = 0;
  Program m_program;
  bool m_have_version = false;
  bool m_reported_missing_version = false;
};

}  // namespace

ParseResult Parse(std::string_view text, const std::string& file) {
  ParseResult result;
  auto reject = [&](SourceLoc loc, std::string message) {
    result.diagnostics.push_back({Severity::kError, "P000", file, loc, std::move(message)});
    return result;
  };
  if (text.size() > kMaxShaderBytes)
    return reject({}, fmt::format("expected a shader of at most {} bytes, found {} bytes",
                                  kMaxShaderBytes, text.size()));
  const size_t nul = text.find('\0');
  if (nul != std::string_view::npos)
    return reject(LocOfOffset(text, nul),
                  "expected shader text, found a NUL byte (is this a binary file?)");
  const size_t bad = FirstInvalidUtf8(text);
  if (bad != std::string_view::npos)
    return reject(LocOfOffset(text, bad),
                  fmt::format("expected UTF-8 text, found the byte 0x{:02x}",
                              static_cast<unsigned char>(text[bad])));
  // A UTF-8 byte order mark is blanked rather than removed so columns still count bytes.
  std::string blanked;
  if (text.size() >= 3 && std::memcmp(text.data(), "\xEF\xBB\xBF", 3) == 0) {
    blanked = std::string(text);
    blanked.replace(0, 3, "   ");
    text = blanked;
  }
  return Parser(text, file).Run();
}

}  // namespace ps1x
