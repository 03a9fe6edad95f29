// Every fixture shader through the real front end (parse -> validate -> MakePlan) and the
// reference: it runs, stays inside the profile's range, and the validator's liveness plan gives
// the same r0 as running every stage (a dead stage must not matter).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "asm/parser.h"
#include "reference/interpreter.h"
#include "reference/test_programs.h"
#include "validate/validate.h"

namespace ps1x {
namespace {

using namespace ps1x::testing;

std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ShaderInputs FixtureInputs(int w, int h) {
  ShaderInputs in = Frame(w, h);
  std::vector<uint8_t> texels;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      texels.insert(texels.end(),
                    {static_cast<uint8_t>(32 * x), static_cast<uint8_t>(32 * y),
                     static_cast<uint8_t>(200 - 16 * x), static_cast<uint8_t>(255 - 8 * y)});
  for (int s = 0; s < kMaxTextureStages; ++s) {
    in.stages[s] = Texture2D(8, 8, texels, s % 2 ? Filter::kLinear : Filter::kNearest);
    in.stages[s].bumpenv = {0.25f, 0.0f, 0.0f, 0.25f, 1, 0};
  }
  for (int i = 0; i < kMaxColors; ++i)
    in.pixels.color[i] =
        EvaluateAffine({{0.2f, 0.4f, 0.6f, 0.8f}, {0.5f, 0, 0, 0}, {0, 0.5f, 0, 0}}, w, h);
  return in;
}

TEST(Fixtures, EveryValidShaderRunsAndLivenessAgrees) {
  std::filesystem::path dir = std::filesystem::path(PS1X_SOURCE_DIR) / "fixtures" / "shaders";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no fixtures";
  int ran = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".psh") continue;
    std::string name = entry.path().filename().string();
    ParseResult parsed = Parse(ReadText(entry.path()), name);
    if (!parsed.program) continue;
    ValidationResult v = Validate(*parsed.program, nullptr);
    if (!v.valid() || !v.report.plan) {
      std::printf("skipped (not valid): %s\n", name.c_str());
      continue;
    }
    const Profile& profile = DefaultProfileFor(parsed.program->version.Number());
    ShaderInputs in = FixtureInputs(8, 8);
    ReferenceOutput live =
        RunReference(*parsed.program, *v.report.plan, profile, in, {std::make_pair(3, 4), true});
    ReferenceOutput all = RunReference(*parsed.program, SimplePlan(*parsed.program), profile, in);
    ASSERT_EQ(live.result.r0.values.size(), 64u) << name;
    for (size_t i = 0; i < 64; ++i) {
      for (int c = 0; c < 4; ++c) {
        float value = live.result.r0.values[i][c];
        EXPECT_GE(value, profile.range_min) << name;
        EXPECT_LE(value, profile.range_max) << name;
        EXPECT_EQ(value, std::floor(value)) << name << ": counts are integers";
      }
      EXPECT_EQ(live.result.r0.values[i], all.result.r0.values[i]) << name << " pixel " << i;
    }
    ASSERT_TRUE(live.trace) << name;
    EXPECT_EQ(live.trace->stages.size(), live.result.stages.size()) << name;
    ++ran;
  }
  std::printf("%d fixture shaders ran\n", ran);
  EXPECT_GT(ran, 0);
}

TEST(Fixtures, PowM8MatchesHandBuiltChain) {
  // fixtures/shaders/pow_m8.psh is the technique's chain with def'd constants; a hand-built
  // copy with the same constants must give the same 256-level table.
  std::filesystem::path file =
      std::filesystem::path(PS1X_SOURCE_DIR) / "fixtures" / "shaders" / "pow_m8.psh";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no pow_m8 fixture";
  ParseResult parsed = Parse(ReadText(file), "pow_m8.psh");
  ASSERT_TRUE(parsed.program);
  ValidationResult v = Validate(*parsed.program, nullptr);
  ASSERT_TRUE(v.valid());
  ShaderInputs in = Frame(256, 1);
  std::vector<uint8_t> ramp;
  for (int k = 0; k < 256; ++k)
    ramp.insert(ramp.end(),
                {static_cast<uint8_t>(k), static_cast<uint8_t>(k), static_cast<uint8_t>(k), 255});
  in.stages[0] = Texture2D(256, 1, ramp);
  ReferenceOutput a = RunReference(*parsed.program, *v.report.plan, Prof("nv2x"), in);
  Program hand = MakeProgram(
      11, {Def(0, 0.552707f, 0.552707f, 0.552707f, 0.552707f),
           Def(1, -0.478382f, -0.478382f, -0.478382f, -0.478382f), Ins(Opcode::kTex, DT(0), {}),
           Ins(Opcode::kMad, DR(0), {T(0), C(0), C(1)}, {2, true}),
           Ins(Opcode::kMul, DR(0), {R(0), R(0)}, {2}), Ins(Opcode::kMul, DR(0), {R(0), R(0)}, {2}),
           Ins(Opcode::kMul, DR(0), {R(0), R(0)}, {2})});
  ReferenceOutput b = RunReference(hand, SimplePlan(hand), Prof("nv2x"), in);
  EXPECT_EQ(a.result.r0.values, b.result.r0.values);
  // x = 1 (texel 255): A' + B' = 0.074325 -> 19 counts; 4 * 19 = 76; 76^2 * 4 / 255 = 90.6 -> 91;
  // 91^2 * 4 / 255 = 129.9 -> 130; 130^2 * 4 / 255 = 265.1 -> clipped at 255
  EXPECT_EQ(a.result.r0.values[255].x, 255);
}

}  // namespace
}  // namespace ps1x
