// Canonical text: lower case, `ps.1.x`, full masks omitted, rgba spellings, `_shift_sat` order,
// source as [-][1-]reg[_mods][.sel], def values in the shortest text that reads back as the same
// float (fmt's default float format), comments and blank lines dropped.
#include "asm/printer.h"

#include <fmt/format.h>

namespace ps1x {

namespace {

struct RegFileName {
  RegFile file;
  char letter;
};
constexpr RegFileName kRegFileNames[] = {
    {RegFile::kTemp, 'r'},
    {RegFile::kTexture, 't'},
    {RegFile::kConst, 'c'},
    {RegFile::kColor, 'v'},
};

struct ShiftName {
  int shift;
  std::string_view suffix;
};
constexpr ShiftName kShiftNames[] = {
    {1, "_x2"}, {2, "_x4"}, {3, "_x8"}, {-1, "_d2"}, {-2, "_d4"}, {-3, "_d8"},
};

struct ModName {
  uint8_t bit;
  std::string_view suffix;
};
// Suffix modifiers in a fixed order; negate and invert are prefixes.
constexpr ModName kModNames[] = {
    {kModBias, "_bias"}, {kModBx2, "_bx2"}, {kModX2, "_x2"}, {kModDz, "_dz"}, {kModDw, "_dw"},
};

std::string_view SelectorText(Selector s) {
  switch (s) {
    case Selector::kNone: return "";
    case Selector::kR: return ".r";
    case Selector::kG: return ".g";
    case Selector::kB: return ".b";
    case Selector::kA: return ".a";
  }
  return "";
}

std::string_view SwizzleText(TexSwizzle s) {
  switch (s) {
    case TexSwizzle::kNone: return "";
    case TexSwizzle::kXyz: return ".xyz";
    case TexSwizzle::kXyw: return ".xyw";
  }
  return "";
}

}  // namespace

std::string RegisterName(const Register& r) {
  char letter = '?';
  for (const auto& row : kRegFileNames)
    if (row.file == r.file) letter = row.letter;
  return fmt::format("{}{}", letter, r.index);
}

std::string MaskSuffix(uint8_t mask) {
  if ((mask & kMaskAll) == kMaskAll) return "";
  std::string out = ".";
  static constexpr char kLetters[] = "rgba";
  for (int i = 0; i < 4; ++i)
    if (mask & (1 << i)) out += kLetters[i];
  return out;
}

std::string SourceText(const Source& s) {
  std::string out;
  if (s.mods & kModNegate) out += '-';
  if (s.mods & kModInvert) out += "1-";
  out += RegisterName(s.reg);
  for (const auto& m : kModNames)
    if (s.mods & m.bit) out += m.suffix;
  // One "." suffix in the text gives either a replicate or a texld/texcrd swizzle, never both.
  out += SelectorText(s.selector);
  out += SwizzleText(s.swizzle);
  return out;
}

std::string InstructionText(const Instruction& ins) {
  const OpcodeInfo& info = Info(ins.op);
  std::string out;
  if (ins.coissue) out += '+';
  out += info.name;
  for (const auto& row : kShiftNames)
    if (row.shift == ins.shift) out += row.suffix;
  if (ins.saturate) out += "_sat";
  std::string sep = " ";
  if (ins.dst) {
    out += sep + RegisterName(ins.dst->reg);
    if (info.kind != OpKind::kDef) out += MaskSuffix(ins.dst->mask);
    sep = ", ";
  }
  if (info.kind == OpKind::kDef) {
    for (float v : ins.def_values) out += fmt::format(", {}", v);
    return out;
  }
  for (const auto& s : ins.srcs) {
    out += sep + SourceText(s);
    sep = ", ";
  }
  return out;
}

std::string Print(const Program& p) {
  std::string out = fmt::format("ps.{}.{}\n", p.version.major, p.version.minor);
  for (const auto& ins : p.instructions) out += InstructionText(ins) + "\n";
  return out;
}

}  // namespace ps1x
