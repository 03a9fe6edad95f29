// Printer tests: the canonical spellings, exact float round trip, and the round trip
// Parse -> Print -> Parse over every fixture in fixtures/shaders.
#include "asm/printer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "asm/parser.h"

namespace ps1x {
namespace {

Program ParseOk(std::string_view text) {
  ParseResult r = Parse(text, "t.psh");
  for (const auto& d : r.diagnostics) ADD_FAILURE() << FormatDiagnostic(d, text);
  return r.program ? *r.program : Program{};
}

TEST(Printer, RegisterNamesAndMasks) {
  EXPECT_EQ(RegisterName({RegFile::kTemp, 0}), "r0");
  EXPECT_EQ(RegisterName({RegFile::kTexture, 3}), "t3");
  EXPECT_EQ(RegisterName({RegFile::kConst, 7}), "c7");
  EXPECT_EQ(RegisterName({RegFile::kColor, 1}), "v1");
  EXPECT_EQ(MaskSuffix(kMaskAll), "");
  EXPECT_EQ(MaskSuffix(kMaskRgb), ".rgb");
  EXPECT_EQ(MaskSuffix(kMaskA), ".a");
  EXPECT_EQ(MaskSuffix(kMaskR | kMaskB | kMaskA), ".rba");
}

TEST(Printer, SourceText_PrefixesRegisterSuffixesSelector) {
  Source s;
  s.reg = {RegFile::kTemp, 0};
  s.mods = kModNegate | kModBx2;
  s.selector = Selector::kA;
  EXPECT_EQ(SourceText(s), "-r0_bx2.a");
  s.mods = kModInvert;
  s.selector = Selector::kB;
  EXPECT_EQ(SourceText(s), "1-r0.b");
  s.reg = {RegFile::kTexture, 1};
  s.mods = kModDw;
  s.selector = Selector::kNone;
  s.swizzle = TexSwizzle::kXyw;
  EXPECT_EQ(SourceText(s), "t1_dw.xyw");
}

TEST(Printer, CanonicalForm_OfMixedSpellings) {
  const Program p = ParseOk(
      "; comment\n"
      "PS_1_4\n"
      "DEF c0, .5, -1.0, 1e-3f, +1\n"
      "texcrd r0.xyz, t0.RGB\n"
      "MUL_SAT_X4 r1.xyzw, -r0_BX2.w, 1 - c0.x\n"
      "+ mov_d2 r1.w, r0_x2.z   // pair\n"
      "phase\n"
      "texld r2, r0_db\n"
      "texld r3, t1.xyzz\n"
      "add r4.rgb, c2.WWWW, r3.bbb\n");
  // A selector is printed in its shortest spelling (.wwww = .a, .xyzz = .xyz: the last letter of
  // a short selector is repeated), the rgba set for replicates and xyzw for texld/texcrd.
  EXPECT_EQ(Print(p),
            "ps.1.4\n"
            "def c0, 0.5, -1, 0.001, 1\n"
            "texcrd r0.rgb, t0.xyz\n"
            "mul_x4_sat r1, -r0_bx2.a, 1-c0.r\n"
            "+mov_d2 r1.a, r0_x2.b\n"
            "phase\n"
            "texld r2, r0_dz\n"
            "texld r3, t1.xyz\n"
            "add r4.rgb, c2.a, r3.b\n");
}

TEST(Printer, DefFloats_ReadBackBitExact) {
  // The article's constant, values that need 9 significant digits, and tiny/huge magnitudes.
  const float values[] = {0.074325f, 1.0f / 3.0f, 0.1f,        -0.0f,      1e-30f,
                          3.4e38f,   -1.0f / 255, 16777217.0f, 0.99999994f};
  for (float v : values) {
    Program p;
    Instruction def;
    def.op = Opcode::kDef;
    def.dst = Dest{};
    def.dst->reg = {RegFile::kConst, 0};
    def.def_values = {v, -v, v, v};
    p.instructions.push_back(def);
    const Program q = ParseOk(Print(p));
    ASSERT_EQ(q.instructions.size(), 1u);
    for (int i = 0; i < 4; ++i) {
      uint32_t a, b;
      const float want = i == 1 ? -v : v;
      std::memcpy(&a, &want, 4);
      std::memcpy(&b, &q.instructions[0].def_values[static_cast<size_t>(i)], 4);
      EXPECT_EQ(a, b) << "value " << want << " printed as " << Print(p);
    }
  }
}

TEST(Printer, DefFloats_RandomBitPatternsRoundTrip) {
  std::mt19937 rng(12345);
  Program p;
  for (int n = 0; n < 500; ++n) {
    Instruction def;
    def.op = Opcode::kDef;
    def.dst = Dest{};
    def.dst->reg = {RegFile::kConst, n % 8};
    for (float& v : def.def_values) {
      do {
        const auto bits = static_cast<uint32_t>(rng());
        std::memcpy(&v, &bits, 4);
      } while (!std::isfinite(v));
    }
    p.instructions.push_back(def);
  }
  const Program q = ParseOk(Print(p));
  EXPECT_TRUE(SameIr(p, q));
}

std::vector<std::filesystem::path> FixtureShaders() {
  const char* env = std::getenv("PS1X_SOURCE_DIR");
  const std::filesystem::path root = env ? env : PS1X_SOURCE_DIR;
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(root / "fixtures" / "shaders"))
    if (e.path().extension() == ".psh") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string ReadAll(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(Printer, RoundTrip_EveryFixtureShader) {
  const auto files = FixtureShaders();
  ASSERT_GE(files.size(), 20u);  // every fixture shader
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    const std::string text = ReadAll(path);
    const ParseResult first = Parse(text, path.string());
    for (const auto& d : first.diagnostics) ADD_FAILURE() << FormatDiagnostic(d, text);
    ASSERT_TRUE(first.program);
    const std::string printed = Print(*first.program);
    const ParseResult second = Parse(printed, "printed");
    ASSERT_TRUE(second.program) << printed;
    EXPECT_TRUE(SameIr(*first.program, *second.program)) << printed;
    // Canonical text is a fixed point of the formatter.
    EXPECT_EQ(Print(*second.program), printed);
  }
}

// Hand counts of the fixtures' header lines ("; slots: arith A, tex T") must agree with the
// instruction lines they describe, counted here by the ps.1.x rules of docs/hardware.md
// section 3 (co-issued second halves are free, cmp/dp4 cost 2 in 1.2/1.3, texbeml tex+arith).
// This checks the fixtures, which the validator's tests then use as expectations.
TEST(Printer, FixtureHeaders_SlotCountsMatchTheInstructions) {
  for (const auto& path : FixtureShaders()) {
    SCOPED_TRACE(path.string());
    const std::string text = ReadAll(path);
    const size_t at = text.find("; slots: arith ");
    ASSERT_NE(at, std::string::npos) << "no '; slots:' header";
    int arith = -1, tex = -1;
    ASSERT_EQ(std::sscanf(text.c_str() + at, "; slots: arith %d, tex %d", &arith, &tex), 2);
    const ParseResult r = Parse(text, path.string());
    ASSERT_TRUE(r.program);
    const int version = r.program->version.Number();
    int want_arith = 0, want_tex = 0;
    for (const auto& ins : r.program->instructions) {
      const OpKind kind = Info(ins.op).kind;
      if (kind == OpKind::kTexture) ++want_tex;
      if (ins.op == Opcode::kTexbeml) ++want_arith;
      if (kind != OpKind::kArith || ins.coissue) continue;
      const bool double_cost = ((ins.op == Opcode::kCmp || ins.op == Opcode::kDp4) &&
                                (version == 12 || version == 13)) ||
                               ins.op == Opcode::kBem;
      want_arith += double_cost ? 2 : 1;
    }
    EXPECT_EQ(arith, want_arith);
    EXPECT_EQ(tex, want_tex);
  }
}

}  // namespace
}  // namespace ps1x
