// Parser tests: one block per syntax feature (the list in asm/parser.h), then one test per P-code
// asserting the code, line:col and a message substring. Expected values are written from the syntax
// in docs/hardware.md sections 4-6 and columns counted by hand on the input shown.
#include "asm/parser.h"

#include <gtest/gtest.h>

namespace ps1x {
namespace {

Program ParseOk(std::string_view text) {
  ParseResult r = Parse(text, "t.psh");
  for (const auto& d : r.diagnostics) ADD_FAILURE() << FormatDiagnostic(d, text);
  EXPECT_TRUE(r.program.has_value());
  return r.program ? *r.program : Program{};
}

// The single instruction of "ps.1.4\n<line>".
Instruction One(std::string_view line) {
  const Program p = ParseOk("ps.1.4\n" + std::string(line));
  EXPECT_EQ(p.instructions.size(), 1u);
  return p.instructions.empty() ? Instruction{} : p.instructions[0];
}

// ------------------------------------------------------------------------------ version line

TEST(ParserVersion, ReadEvenWhenALaterLineFails) {
  const ParseResult bad = Parse("ps.1.3\nmov r0, r1.gb\n", "t.psh");
  EXPECT_FALSE(bad.program.has_value());
  ASSERT_TRUE(bad.version.has_value());
  EXPECT_EQ(bad.version->Number(), 13);
  EXPECT_FALSE(Parse("mov r0, r1.gb\n", "t.psh").version.has_value());
  EXPECT_FALSE(Parse("ps.2.0\nmov r0, r1\n", "t.psh").version.has_value());
}

TEST(ParserVersion, AllSpellings_GiveMajorMinorAndLocation) {
  struct Case {
    const char* text;
    int minor;
  };
  const Case cases[] = {
      {"ps.1.1", 1}, {"ps_1_2", 2}, {"PS.1.3", 3}, {"Ps_1_4", 4}, {"ps . 1.4", 4}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const Program p = ParseOk(std::string("; header\n\n   ") + c.text + "  ; trailing\n");
    EXPECT_EQ(p.version.major, 1);
    EXPECT_EQ(p.version.minor, c.minor);
    EXPECT_EQ(p.version.Number(), 10 + c.minor);
    EXPECT_EQ(p.version_loc, (SourceLoc{3, 4}));
  }
}

// ------------------------------------------------------------------------------ instructions

TEST(ParserInstruction, EveryOpcodeInTheTable_ParsesWithItsOperandCount) {
  int count = 0;
  const OpcodeInfo* table = OpcodeTable(&count);
  for (int i = 0; i < count; ++i) {
    const OpcodeInfo& info = table[i];
    SCOPED_TRACE(std::string(info.name));
    std::string line(info.name);
    if (info.kind == OpKind::kDef) {
      line += " c3, 1, 0, 0, 1";
    } else {
      std::string sep = " ";
      if (info.has_dst) {
        line += " t3";
        sep = ", ";
      }
      for (int s = 0; s < info.num_sources; ++s) {
        line += sep + "t" + std::to_string(s);
        sep = ", ";
      }
    }
    const Instruction ins = One(line);
    EXPECT_EQ(ins.op, info.op);
    EXPECT_EQ(ins.dst.has_value(), info.has_dst);
    EXPECT_EQ(static_cast<int>(ins.srcs.size()), info.num_sources);
    EXPECT_EQ(ins.loc, (SourceLoc{2, 1}));
    EXPECT_EQ(ins.text, line);
  }
}

TEST(ParserInstruction, MnemonicsAndRegisters_AnyCase) {
  const Instruction ins = One("MaD R1, T2, C3, V1");
  EXPECT_EQ(ins.op, Opcode::kMad);
  EXPECT_EQ(ins.dst->reg, (Register{RegFile::kTemp, 1}));
  EXPECT_EQ(ins.srcs[0].reg, (Register{RegFile::kTexture, 2}));
  EXPECT_EQ(ins.srcs[1].reg, (Register{RegFile::kConst, 3}));
  EXPECT_EQ(ins.srcs[2].reg, (Register{RegFile::kColor, 1}));
}

TEST(ParserInstruction, RegisterIndices_AnyUpTo99AreSyntax) {
  // r5 on ps.1.1 or c99 anywhere is the validator's to reject.
  const Program p = ParseOk("ps.1.1\nmov r99, c0\nmov r5, t7\n");
  EXPECT_EQ(p.instructions[0].dst->reg.index, 99);
  EXPECT_EQ(p.instructions[1].srcs[0].reg.index, 7);
}

TEST(ParserInstruction, InstructionModifiers_ShiftAndSatInEitherOrder) {
  struct Case {
    const char* mnemonic;
    int shift;
    bool sat;
  };
  const Case cases[] = {
      {"mul", 0, false},       {"mul_x2", 1, false},     {"mul_x4", 2, false},
      {"mul_x8", 3, false},    {"mul_d2", -1, false},    {"mul_d4", -2, false},
      {"mul_d8", -3, false},   {"mul_sat", 0, true},     {"mul_x4_sat", 2, true},
      {"mul_sat_x4", 2, true}, {"MUL_D2_SAT", -1, true},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.mnemonic);
    const Instruction ins = One(std::string(c.mnemonic) + " r0, r1, r2");
    EXPECT_EQ(ins.shift, c.shift);
    EXPECT_EQ(ins.saturate, c.sat);
    if (c.shift != 0 || c.sat)
      EXPECT_EQ(ins.modifier_loc, (SourceLoc{2, 4}));  // the '_' after "mul"
    else
      EXPECT_EQ(ins.modifier_loc, (SourceLoc{}));
  }
}

TEST(ParserInstruction, Coissue_PlusPrefixSetsFlagAndLocation) {
  const Program p = ParseOk("ps.1.1\nmul r0.rgb, v0, v1\n  + mov r0.a, v0\n");
  ASSERT_EQ(p.instructions.size(), 2u);
  EXPECT_FALSE(p.instructions[0].coissue);
  EXPECT_TRUE(p.instructions[1].coissue);
  EXPECT_EQ(p.instructions[1].op, Opcode::kMov);
  EXPECT_EQ(p.instructions[1].loc, (SourceLoc{3, 3}));
  EXPECT_EQ(p.instructions[1].text, "+ mov r0.a, v0");
}

TEST(ParserInstruction, Phase_AndNop_TakeNoOperands) {
  const Program p = ParseOk("ps.1.4\ntexld r0, t0\nphase\nnop\ntexld r1, r0\nmov r0, r1\n");
  ASSERT_EQ(p.instructions.size(), 5u);
  EXPECT_EQ(p.instructions[1].op, Opcode::kPhase);
  EXPECT_FALSE(p.instructions[1].dst.has_value());
  EXPECT_EQ(p.instructions[2].op, Opcode::kNop);
  EXPECT_EQ(p.instructions[3].srcs[0].reg, (Register{RegFile::kTemp, 0}));
}

TEST(ParserInstruction, Text_IsTheLineWithoutCommentsOrOuterSpace) {
  const Program p = ParseOk("ps.1.1\r\n\t mul  r0, v0,v1   ; why\r\n");
  EXPECT_EQ(p.instructions[0].text, "mul  r0, v0,v1");
}

// ------------------------------------------------------------------------------ def

TEST(ParserDef, Values_ExactlyAsWrittenWithLocations) {
  const Instruction ins = One("def c7, 0.5, -1.0, .25, 1e-3f");
  EXPECT_EQ(ins.op, Opcode::kDef);
  EXPECT_EQ(ins.dst->reg, (Register{RegFile::kConst, 7}));
  EXPECT_EQ(ins.def_values[0], 0.5f);
  EXPECT_EQ(ins.def_values[1], -1.0f);
  EXPECT_EQ(ins.def_values[2], 0.25f);
  EXPECT_EQ(ins.def_values[3], 1e-3f);
  // "def c7, 0.5, -1.0, .25, 1e-3f": values start at columns 9, 14, 20, 25.
  EXPECT_EQ(ins.def_locs[0], (SourceLoc{2, 9}));
  EXPECT_EQ(ins.def_locs[1], (SourceLoc{2, 14}));
  EXPECT_EQ(ins.def_locs[2], (SourceLoc{2, 20}));
  EXPECT_EQ(ins.def_locs[3], (SourceLoc{2, 25}));
}

TEST(ParserDef, OutOfRangeValues_AreKeptForTheValidator) {
  const Instruction ins = One("def c0, 1.25, -2, +3, 100");
  EXPECT_EQ(ins.def_values[0], 1.25f);
  EXPECT_EQ(ins.def_values[1], -2.0f);
  EXPECT_EQ(ins.def_values[2], 3.0f);
  EXPECT_EQ(ins.def_values[3], 100.0f);
}

// ------------------------------------------------------------------------------ sources

TEST(ParserSource, PrefixModifiers_NegateAndInvert) {
  const Instruction ins = One("mad r0, -r1, 1-r2, 1 - r3");
  EXPECT_EQ(ins.srcs[0].mods, kModNegate);
  EXPECT_EQ(ins.srcs[0].modifier_loc, (SourceLoc{2, 9}));
  EXPECT_EQ(ins.srcs[0].loc, (SourceLoc{2, 10}));
  EXPECT_EQ(ins.srcs[1].mods, kModInvert);
  EXPECT_EQ(ins.srcs[1].modifier_loc, (SourceLoc{2, 14}));
  EXPECT_EQ(ins.srcs[1].loc, (SourceLoc{2, 16}));
  EXPECT_EQ(ins.srcs[2].mods, kModInvert);
  EXPECT_EQ(ins.srcs[2].loc, (SourceLoc{2, 24}));
}

TEST(ParserSource, SuffixModifiers_EverySpelling) {
  struct Case {
    const char* text;
    uint8_t mods;
  };
  const Case cases[] = {
      {"r1_bias", kModBias},
      {"r1_bx2", kModBx2},
      {"r1_x2", kModX2},
      {"r1_dz", kModDz},
      {"r1_db", kModDz},
      {"t1_dw", kModDw},
      {"t1_da", kModDw},
      {"-r1_bx2", kModNegate | kModBx2},
      {"-r1_BIAS", kModNegate | kModBias},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const Instruction ins = One(std::string("mov r0, ") + c.text);
    EXPECT_EQ(ins.srcs[0].mods, c.mods);
  }
  // "mov r0, r1_bx2": the modifier's '_' is column 11.
  EXPECT_EQ(One("mov r0, r1_bx2").srcs[0].modifier_loc, (SourceLoc{2, 11}));
}

// Microsoft's "source register swizzling" page: a selector of fewer than four letters is its last
// letter repeated (.z = .zzzz, .xy = .xyyy), and .rgba name the same components as .xyzw. So
// every length of a replicate spells the same selector, and .xyz/.xyw (texld/texcrd, section 5.2)
// are .xyzz/.xyww. The table is written from those two rules, not from the parser's table.
TEST(ParserSource, Selectors_EveryDocumentedSpelling) {
  struct Case {
    const char* sel;
    Selector selector;
    TexSwizzle swizzle;
  };
  const Case cases[] = {
      {"r", Selector::kR, TexSwizzle::kNone},       {"rr", Selector::kR, TexSwizzle::kNone},
      {"rrr", Selector::kR, TexSwizzle::kNone},     {"rrrr", Selector::kR, TexSwizzle::kNone},
      {"x", Selector::kR, TexSwizzle::kNone},       {"xxxx", Selector::kR, TexSwizzle::kNone},
      {"g", Selector::kG, TexSwizzle::kNone},       {"gggg", Selector::kG, TexSwizzle::kNone},
      {"y", Selector::kG, TexSwizzle::kNone},       {"yyy", Selector::kG, TexSwizzle::kNone},
      {"b", Selector::kB, TexSwizzle::kNone},       {"bbbb", Selector::kB, TexSwizzle::kNone},
      {"z", Selector::kB, TexSwizzle::kNone},       {"zzzz", Selector::kB, TexSwizzle::kNone},
      {"a", Selector::kA, TexSwizzle::kNone},       {"aa", Selector::kA, TexSwizzle::kNone},
      {"aaaa", Selector::kA, TexSwizzle::kNone},    {"w", Selector::kA, TexSwizzle::kNone},
      {"ww", Selector::kA, TexSwizzle::kNone},      {"www", Selector::kA, TexSwizzle::kNone},
      {"wwww", Selector::kA, TexSwizzle::kNone},    {"WwWw", Selector::kA, TexSwizzle::kNone},
      {"A", Selector::kA, TexSwizzle::kNone},       {"rgba", Selector::kNone, TexSwizzle::kNone},
      {"xyzw", Selector::kNone, TexSwizzle::kNone}, {"xyz", Selector::kNone, TexSwizzle::kXyz},
      {"xyzz", Selector::kNone, TexSwizzle::kXyz},  {"rgb", Selector::kNone, TexSwizzle::kXyz},
      {"rgbb", Selector::kNone, TexSwizzle::kXyz},  {"xyw", Selector::kNone, TexSwizzle::kXyw},
      {"xyww", Selector::kNone, TexSwizzle::kXyw},  {"rga", Selector::kNone, TexSwizzle::kXyw},
      {"rgaa", Selector::kNone, TexSwizzle::kXyw},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.sel);
    const Instruction ins = One(std::string("mov r0, -r1_bx2.") + c.sel);
    EXPECT_EQ(ins.srcs[0].selector, c.selector);
    EXPECT_EQ(ins.srcs[0].swizzle, c.swizzle);
    EXPECT_EQ(ins.srcs[0].mods, kModNegate | kModBx2);
    EXPECT_EQ(ins.srcs[0].selector_loc, (SourceLoc{2, 16}));
  }
}

TEST(ParserSource, TexldSwizzles_XyzXywAndTheirRgbSpellings) {
  struct Case {
    const char* src;
    TexSwizzle swizzle;
    uint8_t mods;
  };
  const Case cases[] = {
      {"t1", TexSwizzle::kNone, 0},
      {"t1.xyz", TexSwizzle::kXyz, 0},
      {"t1.rgb", TexSwizzle::kXyz, 0},
      {"t1.xyw", TexSwizzle::kXyw, 0},
      {"t1.rga", TexSwizzle::kXyw, 0},
      {"t1_dw.xyw", TexSwizzle::kXyw, kModDw},
      {"t1.xyw_dw", TexSwizzle::kXyw, kModDw},
      {"r2_dz.xyz", TexSwizzle::kXyz, kModDz},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.src);
    const Instruction ins = One(std::string("texld r0, ") + c.src);
    EXPECT_EQ(ins.srcs[0].swizzle, c.swizzle);
    EXPECT_EQ(ins.srcs[0].selector, Selector::kNone);
    EXPECT_EQ(ins.srcs[0].mods, c.mods);
  }
}

// ------------------------------------------------------------------------------ write masks

TEST(ParserMask, EveryInOrderSubset_InBothSpellings) {
  static constexpr char kRgba[] = "rgba";
  static constexpr char kXyzw[] = "xyzw";
  for (unsigned mask = 1; mask < 16; ++mask) {
    for (const char* letters : {kRgba, kXyzw}) {
      std::string text;
      for (int i = 0; i < 4; ++i)
        if (mask & (1u << i)) text += letters[i];
      SCOPED_TRACE(text);
      const Instruction ins = One("mov r0." + text + ", r1");
      EXPECT_EQ(ins.dst->mask, mask);
      EXPECT_TRUE(ins.dst->mask_written);
      EXPECT_EQ(ins.dst->mask_loc, (SourceLoc{2, 7}));
      EXPECT_EQ(ins.dst->loc, (SourceLoc{2, 5}));
    }
  }
  const Instruction plain = One("mov r0, r1");
  EXPECT_EQ(plain.dst->mask, kMaskAll);
  EXPECT_FALSE(plain.dst->mask_written);
}

// ------------------------------------------------------------------------------ layout

TEST(ParserLayout, CommentsBlankLinesCrlfAndBom) {
  const Program p = ParseOk(
      "\xEF\xBB\xBF// header\r\n"
      "ps.1.1 /* inline */\r\n"
      "\r\n"
      "/* a block\r\n"
      "   comment */ tex t0\r\n"
      "mov r0, t0 ; done\r\n");
  ASSERT_EQ(p.instructions.size(), 2u);
  EXPECT_EQ(p.instructions[0].op, Opcode::kTex);
  EXPECT_EQ(p.instructions[0].loc, (SourceLoc{5, 15}));
  EXPECT_EQ(p.instructions[1].loc, (SourceLoc{6, 1}));
  EXPECT_EQ(p.version_loc, (SourceLoc{2, 1}));
}

TEST(ParserLayout, EveryInstructionKeepsSourceOrder) {
  const Program p = ParseOk("ps.1.1\ndef c0, 1, 1, 1, 1\ntex t0\nmov r0, t0\n");
  ASSERT_EQ(p.instructions.size(), 3u);
  EXPECT_EQ(p.instructions[0].op, Opcode::kDef);
  EXPECT_EQ(p.instructions[1].op, Opcode::kTex);
  EXPECT_EQ(p.instructions[2].op, Opcode::kMov);
  EXPECT_EQ(p.file, "t.psh");
}

// ------------------------------------------------------------------------------ P-codes
// One test per code: the code, the location and a substring of the message.

struct Expect {
  const char* code;
  SourceLoc loc;
  const char* substring;
};

void ExpectFirstError(std::string_view text, const Expect& want) {
  const ParseResult r = Parse(text, "t.psh");
  EXPECT_FALSE(r.program.has_value());
  ASSERT_FALSE(r.diagnostics.empty());
  const Diagnostic& d = r.diagnostics[0];
  EXPECT_EQ(d.severity, Severity::kError);
  EXPECT_EQ(d.code, want.code) << d.message;
  EXPECT_EQ(d.loc, want.loc) << d.message;
  EXPECT_NE(d.message.find(want.substring), std::string::npos) << d.message;
  EXPECT_EQ(d.file, "t.psh");
}

TEST(ParserCodes, P000_TooLarge) {
  const std::string big(kMaxShaderBytes + 1, ' ');
  ExpectFirstError(big, {"P000", {}, "at most 1048576 bytes, found 1048577"});
}

TEST(ParserCodes, P000_NulByte) {
  ExpectFirstError(std::string("ps.1.1\nmov r0,\0 v0", 18), {"P000", {2, 8}, "NUL byte"});
}

TEST(ParserCodes, P000_InvalidUtf8) {
  ExpectFirstError("ps.1.1\n; caf\xC3\n",
                   {"P000", {2, 6}, "expected UTF-8 text, found the byte 0xc3"});
  ExpectFirstError("\xC0\xAF", {"P000", {1, 1}, "UTF-8"});        // overlong '/'
  ExpectFirstError("; \xED\xA0\x80", {"P000", {1, 3}, "UTF-8"});  // surrogate
}

TEST(ParserCodes, P001_MissingVersion) {
  ExpectFirstError("; no version\nmov r0, v0\n", {"P001", {2, 1}, "found 'mov'"});
}

TEST(ParserCodes, P001_EmptyInput) {
  ExpectFirstError("", {"P001", {1, 1}, "expected a version line"});
  ExpectFirstError("; only a comment\n\n", {"P001", {1, 1}, "found no instructions"});
}

TEST(ParserCodes, P002_UnknownOpcode) {
  ExpectFirstError("ps.1.1\n  frob r0, v0\n", {"P002", {2, 3}, "found 'frob'"});
}

TEST(ParserCodes, P003_BadRegister) {
  ExpectFirstError("ps.1.1\nmov r0, x9\n",
                   {"P003", {2, 9}, "expected a source register (r#, t#, c#, v#), found 'x9'"});
  ExpectFirstError("ps.1.1\nmov r100, v0\n", {"P003", {2, 5}, "0..99, found 'r100'"});
  ExpectFirstError("ps.1.1\ndef r0, 1, 1, 1, 1\n", {"P003", {2, 5}, "constant register c#"});
  ExpectFirstError("ps.1.1\nmov r0, 0.5\n", {"P003", {2, 9}, "found '0.5'"});
}

TEST(ParserCodes, P004_BadModifier) {
  ExpectFirstError("ps.1.1\nmul_x3 r0, v0, v1\n", {"P004", {2, 4}, "found '_x3'"});
  ExpectFirstError("ps.1.1\nmul_x2_x4 r0, v0, v1\n", {"P004", {2, 7}, "at most one shift"});
  ExpectFirstError("ps.1.1\nmov r0, v0_bx3\n", {"P004", {2, 11}, "source modifier"});
  ExpectFirstError("ps.1.1\nmov r0_sat, v0\n", {"P004", {2, 7}, "destination"});
  ExpectFirstError("ps.1.1\ndef_sat c0, 1, 1, 1, 1\n", {"P004", {2, 4}, "no modifier on 'def'"});
}

TEST(ParserCodes, P005_BadMask) {
  ExpectFirstError("ps.1.4\nmov r0.gr, v0\n", {"P005", {2, 8}, "in that order, found 'gr'"});
  ExpectFirstError("ps.1.4\nmov r0.rgw, v0\n", {"P005", {2, 8}, "found 'rgw'"});
  ExpectFirstError("ps.1.4\nmov r0.rr, v0\n", {"P005", {2, 8}, "found 'rr'"});
  ExpectFirstError("ps.1.4\nmov r0., v0\n", {"P005", {2, 8}, "found ','"});
}

TEST(ParserCodes, P006_WrongOperandCount) {
  ExpectFirstError("ps.1.1\nmad r0, v0, v1\n",
                   {"P006",
                    {2, 1},
                    "expected 4 operands for 'mad' (a destination and 3 sources), "
                    "found 3"});
  ExpectFirstError("ps.1.1\nmov r0, v0, v1\n", {"P006", {2, 13}, "found 3"});
  ExpectFirstError("ps.1.4\nphase r0\n", {"P006", {2, 7}, "no operands"});
  ExpectFirstError("ps.1.1\ndef c0, 1, 1, 1\n", {"P006", {2, 1}, "c# and 4 numbers"});
}

TEST(ParserCodes, P007_BadDefNumber) {
  ExpectFirstError("ps.1.1\ndef c0, 1, nan, 0, 0\n", {"P007", {2, 12}, "found 'nan'"});
  ExpectFirstError("ps.1.1\ndef c0, 1, 0x10, 0, 0\n", {"P007", {2, 12}, "found '0x10'"});
  ExpectFirstError("ps.1.1\ndef c0, 1e40, 0, 0, 0\n", {"P007", {2, 9}, "32-bit float range"});
}

TEST(ParserCodes, P008_UnsupportedVersion) {
  ExpectFirstError("ps.1.0\n", {"P008", {1, 1}, "ps.1.0"});
  ExpectFirstError("ps_2_0\n", {"P008", {1, 1}, "found 'ps_2_0'"});
  ExpectFirstError("vs.1.1\n", {"P008", {1, 1}, "vertex shader"});
  ExpectFirstError("ps.1\n", {"P008", {1, 1}, "expected a version ps.1.1"});
}

TEST(ParserCodes, P009_BadSelector) {
  ExpectFirstError("ps.1.4\nmov r0, r1.gb\n", {"P009", {2, 12}, "found '.gb'"});
  // Spellings no ps.1.x version has: arbitrary swizzles (Microsoft's swizzling page lists them
  // from ps_2_0 on), a partial one whose repeat is no replicate (.xy = .xyyy), five letters, other
  // letters. The message names the version's own list.
  const char* bad[] = {"xy", "xyyy", "wzyx", "yzxw", "zxyw", "xyzwx", "wwwww", "q", "wwwq", "xyzx"};
  for (const char* sel : bad) {
    SCOPED_TRACE(sel);
    const std::string found = std::string("found '.") + sel + "'";
    ExpectFirstError(std::string("ps.1.4\nmov r0, r1.") + sel + "\n",
                     {"P009", {2, 12}, "expected a ps.1.4 selector: .r .g .b .a (.x .y .z .w)"});
    ExpectFirstError(std::string("ps.1.4\nmov r0, r1.") + sel + "\n",
                     {"P009", {2, 12}, found.c_str()});
    ExpectFirstError(std::string("ps.1.1\nmov r0, r1.") + sel + "\n",
                     {"P009", {2, 12}, "expected a ps.1.1 selector: .a (.w), or .b (.z)"});
  }
}

TEST(ParserCodes, P010_SyntaxError) {
  ExpectFirstError("ps.1.1\nmov r0 v0, v1\n", {"P010", {2, 8}, "expected ',' between operands"});
  ExpectFirstError("ps.1.1 extra\n", {"P010", {1, 8}, "after the version"});
  ExpectFirstError("ps.1.1\nmov r0, v0.a.a\n", {"P010", {2, 13}, "found '.'"});
}

TEST(ParserCodes, P011_SecondVersionLine) {
  ExpectFirstError("ps.1.1\nmov r0, v0\nps.1.1\n", {"P011", {3, 1}, "first is on line 1"});
}

TEST(ParserCodes, P012_CoissueOnDefOrPhase) {
  ExpectFirstError("ps.1.4\n+phase\n", {"P012", {2, 1}, "found 'phase'"});
}

TEST(ParserCodes, P013_UnterminatedComment) {
  ExpectFirstError("ps.1.1\nmov r0, v0 /* open\n", {"P013", {2, 12}, "'*/'"});
}

TEST(ParserCodes, ErrorsOnSeveralLines_AllReportedInSourceOrder) {
  const ParseResult r = Parse("ps.1.1\nfoo r0\nmov r0, x1\n/* open", "t.psh");
  ASSERT_EQ(r.diagnostics.size(), 3u);
  EXPECT_EQ(r.diagnostics[0].code, "P002");
  EXPECT_EQ(r.diagnostics[1].code, "P003");
  EXPECT_EQ(r.diagnostics[2].code, "P013");
}

TEST(ParserCodes, FormatDiagnostic_FileLineColCodeAndCaret) {
  const std::string text = "ps.1.1\nmov r0, x9\n";
  const ParseResult r = Parse(text, "s.psh");
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(FormatDiagnostic(r.diagnostics[0], text),
            "s.psh:2:9: error[P003]: expected a source register (r#, t#, c#, v#), found 'x9'\n"
            "  mov r0, x9\n"
            "          ^");
}

}  // namespace
}  // namespace ps1x
