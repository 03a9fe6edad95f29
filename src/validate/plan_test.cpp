// MakePlan: stages, per-channel reads/writes and liveness, each expectation derived by hand
// from the shader's data flow (docs/design.md decision 4, docs/hardware.md 2.5 and 6.6).
#include "validate/plan.h"

#include <gtest/gtest.h>

#include "asm/parser.h"
#include "validate/validate.h"

namespace ps1x {
namespace {

Program MustParse(const std::string& text) {
  ParseResult r = Parse(text, "test.psh");
  EXPECT_TRUE(r.program.has_value()) << (r.diagnostics.empty() ? "" : r.diagnostics[0].message);
  return r.program.value_or(Program{});
}

// The plan of a shader that must also validate (MakePlan expects validated input).
Plan PlanOf(const std::string& text) {
  Program p = MustParse(text);
  ValidationResult v = Validate(p, nullptr);
  for (const auto& d : v.diagnostics)
    if (d.severity == Severity::kError) ADD_FAILURE() << FormatDiagnostic(d);
  return MakePlan(p);
}

std::vector<bool> Liveness(const Plan& plan) {
  std::vector<bool> live;
  for (const auto& s : plan.stages) live.push_back(s.live);
  return live;
}

uint8_t Channels(const std::vector<RegisterUse>& uses, Register reg) {
  for (const auto& u : uses)
    if (u.reg == reg) return u.channels;
  return 0;
}

constexpr Register R(int i) {
  return {RegFile::kTemp, i};
}
constexpr Register T(int i) {
  return {RegFile::kTexture, i};
}
constexpr Register C(int i) {
  return {RegFile::kConst, i};
}
constexpr Register V(int i) {
  return {RegFile::kColor, i};
}

TEST(Plan, TextureStageWhoseRegisterIsNeverRead_IsDead) {
  Plan plan = PlanOf("ps.1.1\ntex t0\ntex t1\nmov r0, t0\n");
  ASSERT_EQ(plan.stages.size(), 3u);
  EXPECT_EQ(Liveness(plan), (std::vector<bool>{true, false, true}));
  EXPECT_EQ(plan.live_stage_count(), 2);
  EXPECT_EQ(plan.samplers, std::vector<int>{0});  // stage 1 is not sampled: it is not run
  EXPECT_EQ(Channels(plan.inputs, T(1)), 0);
}

TEST(Plan, FullyOverwrittenResult_IsDead_PartialOverwriteKeepsIt) {
  EXPECT_EQ(Liveness(PlanOf("ps.1.1\nmov r0, v0\nmov r0, v1\n")), (std::vector<bool>{false, true}));
  // r0.a of the first mov reaches the output.
  EXPECT_EQ(Liveness(PlanOf("ps.1.1\nmov r0, v0\nmov r0.rgb, v1\n")),
            (std::vector<bool>{true, true}));
  // r1 is never read.
  EXPECT_EQ(Liveness(PlanOf("ps.1.1\nmov r1, v0\nmov r0, v1\n")), (std::vector<bool>{false, true}));
}

TEST(Plan, OnlyTheChannelsReadKeepAStageAlive) {
  // r1.a is written first; the final read takes only r1.rgb (mask .rgb), so stage 0 is dead.
  Plan plan = PlanOf("ps.1.1\nmov r1.a, v0\nmov r1.rgb, v1\nmov r0.rgb, r1\n+mov r0.a, v0\n");
  EXPECT_EQ(Liveness(plan), (std::vector<bool>{false, true, true}));
  EXPECT_EQ(Channels(plan.stages[2].reads, R(1)), kMaskRgb);
}

TEST(Plan, LiveStageWritesOnlyTheChannelsReadLater) {
  // The Phong shader's start: dp3_sat r1 writes rgba, but mul r1.rgb overwrites rgb before any
  // read, so only r1.a (the power chain's input) is written; dp3 still reads rgb of t0 and v1.
  const std::string text =
      "ps.1.1\ntex t0\ntex t2\ndp3_sat r1, t0_bx2, v1_bx2\nmul r1.rgb, t2, v0\nmul r0, r1, r1.a\n";
  Plan plan = PlanOf(text);
  ASSERT_EQ(plan.stages.size(), 5u);
  EXPECT_EQ(plan.stages[2].masks, std::vector<uint8_t>{kMaskA});
  EXPECT_EQ(Channels(plan.stages[2].writes, R(1)), kMaskA);
  EXPECT_EQ(Channels(plan.stages[2].reads, T(0)), kMaskRgb);
  EXPECT_EQ(Channels(plan.stages[2].reads, V(1)), kMaskRgb);
  EXPECT_EQ(plan.stages[3].masks, std::vector<uint8_t>{kMaskRgb});  // read by mul r0 (rgb)
  EXPECT_EQ(plan.stages[4].masks, std::vector<uint8_t>{kMaskAll});  // r0 is the output
  // The engines run LiveProgram: the masks narrowed, the text as written.
  const Program p = MustParse(text);
  const Program live = LiveProgram(p, MakePlan(p));
  EXPECT_EQ(live.instructions[2].dst->mask, kMaskA);
  EXPECT_EQ(live.instructions[2].text, p.instructions[2].text);
  EXPECT_EQ(live.instructions[3].dst->mask, kMaskRgb);
}

TEST(Plan, PairHalfWhoseChannelsAreNeverRead_IsDropped) {
  // mov r1.a, v0 is overwritten by mov r1.a, v1 before any read: the pair runs its rgb half
  // only, and reads only what that half reads (v0.rgb, v1.rgb).
  Plan plan = PlanOf("ps.1.1\nmul r1.rgb, v0, v1\n+mov r1.a, v0\nmov r1.a, v1\nmul r0, r1, r1\n");
  ASSERT_EQ(plan.stages.size(), 3u);
  EXPECT_EQ(Liveness(plan), (std::vector<bool>{true, true, true}));
  EXPECT_EQ(plan.stages[0].instructions, std::vector<int>{0});
  EXPECT_EQ(plan.stages[0].masks, std::vector<uint8_t>{kMaskRgb});
  EXPECT_EQ(Channels(plan.stages[0].reads, V(0)), kMaskRgb);
  EXPECT_EQ(Channels(plan.stages[0].writes, R(1)), kMaskRgb);
}

TEST(Plan, CoissuedRgbCndReturnsSrc1_ItsConditionIsNotRead) {
  // docs/hardware.md 11.1: the co-issued rgb cnd of 1.1 returns src1, so r0.a written by the
  // first mov is never consumed and that stage is dead.
  Plan plan = PlanOf("ps.1.1\nmov r0.a, v1\nmov r1.a, v0\n+cnd r1.rgb, r0.a, v0, v1\nmov r0, r1\n");
  ASSERT_EQ(plan.stages.size(), 3u);
  EXPECT_EQ(Liveness(plan), (std::vector<bool>{false, true, true}));
  EXPECT_EQ(Channels(plan.stages[1].reads, R(0)), 0);
}

TEST(Plan, TexkillIsASideEffect_AlwaysLive) {
  EXPECT_EQ(Liveness(PlanOf("ps.1.1\ntexkill t0\nmov r0, v0\n")), (std::vector<bool>{true, true}));
}

TEST(Plan, CoissuedPairIsOneStage_ReadsMergedPerChannel) {
  Plan plan = PlanOf("ps.1.1\ndef c0, 1, 1, 1, 0.5\nmul r0.rgb, v0, v1\n+mov r0.a, c0\n");
  ASSERT_EQ(plan.stages.size(), 1u);
  const Stage& s = plan.stages[0];
  EXPECT_EQ(s.instructions, (std::vector<int>{1, 2}));
  EXPECT_EQ(Channels(s.reads, V(0)), kMaskRgb);
  EXPECT_EQ(Channels(s.reads, V(1)), kMaskRgb);
  EXPECT_EQ(Channels(s.reads, C(0)), kMaskA);
  EXPECT_EQ(Channels(s.writes, R(0)), kMaskAll);
  EXPECT_TRUE(s.live);
}

TEST(Plan, ReplicateSelectorReadsOneChannel_Dp3ReadsRgb) {
  Plan plan = PlanOf("ps.1.1\ndp3 r1.rgb, v0, v1\n+mov r1.a, v0.b\nmul r0, r1, r1.a\n");
  EXPECT_EQ(Channels(plan.stages[0].reads, V(0)), kMaskRgb | kMaskB);
  EXPECT_EQ(Channels(plan.stages[0].reads, V(1)), kMaskRgb);
  EXPECT_EQ(Channels(plan.stages[1].reads, R(1)), kMaskAll);
}

TEST(Plan, MatrixPadsStayLiveWithTheirFinalRow) {
  Plan plan = PlanOf("ps.1.1\ntex t0\ntexm3x2pad t1, t0_bx2\ntexm3x2tex t2, t0_bx2\nmov r0, t2\n");
  EXPECT_EQ(Liveness(plan), (std::vector<bool>{true, true, true, true}));
  EXPECT_EQ(plan.samplers, (std::vector<int>{0, 2}));
}

TEST(Plan, Ps14PhaseDestroysAlpha_APhase1AlphaWriteIsDead) {
  // mov r1.a in phase 1 is lost at the marker (section 2.5), so nothing reads it.
  Plan plan = PlanOf(
      "ps.1.4\ndef c0, 0, 0, 0, 1\ntexld r1, t1\nmov r1.a, c0\nphase\nmov r0.rgb, r1\n+mov r0.a, "
      "c0\n");
  ASSERT_EQ(plan.stages.size(), 3u);
  EXPECT_EQ(plan.stages[0].phase, 1);
  EXPECT_EQ(plan.stages[1].phase, 1);
  EXPECT_EQ(plan.stages[2].phase, 2);
  EXPECT_EQ(Liveness(plan), (std::vector<bool>{true, false, true}));
  EXPECT_EQ(Channels(plan.inputs, T(1)), kMaskRgb);  // texld r1, t1 reads t1.xyz
}

TEST(Plan, DependentReadKeepsPhase1CoordinatesLive) {
  Plan plan = PlanOf("ps.1.4\ntexcrd r0.rgb, t0\nphase\ntexld r1, r0\nmov r0, r1\n");
  EXPECT_EQ(Liveness(plan), (std::vector<bool>{true, true, true}));
  EXPECT_EQ(Channels(plan.stages[1].reads, R(0)), kMaskRgb);
  EXPECT_EQ(plan.samplers, std::vector<int>{1});
}

TEST(Staging, CountsCostsAndClampsConstants) {
  // ps.1.2: cmp and dp4 cost 2 each (section 3): 2 + 2 + 1 = 5 slots.
  Program p = MustParse(
      "ps.1.2\ndef c0, 1.5, -2, 0.5, 0\ntex t0\ncmp r1, t0, c0, v0\ndp4 r0, r1, v1\nadd r0, r0, "
      "c0\n");
  ValidationResult v = Validate(p, nullptr);  // nv2x: step 1/255, nearest
  EXPECT_TRUE(v.valid());
  EXPECT_EQ(v.report.arith.used, 5);
  EXPECT_EQ(v.report.texture.used, 1);
  ASSERT_EQ(v.report.constants.size(), 1u);
  const ConstantReport& c0 = v.report.constants[0];
  EXPECT_TRUE(c0.was_clamped);
  EXPECT_EQ(c0.clamped, (std::array<float, 4>{1.0f, -1.0f, 0.5f, 0.0f}));
  ASSERT_TRUE(c0.counts);
  // 0.5 * 255 = 127.5 rounds to nearest with ties up: 128.
  EXPECT_EQ(*c0.counts, (std::array<long long, 4>{255, -255, 128, 0}));
  EXPECT_EQ(CountSeverity(v.diagnostics, Severity::kWarning), 2);  // 1.5 and -2 clamped
}

TEST(Staging, Ps14SlotsPerPhase_BemCostsTwo) {
  Program p = MustParse(
      // The D3D bem example: texcrd supplies r0.b, bem rewrites r0.rg, phase 2 reads r0.xyz.
      "ps.1.4\ntexld r1, t1\ntexcrd r0.rgb, t0\nbem r0.rg, r0, r1\nphase\ntexld r0, r0\n");
  ValidationResult v = Validate(p, nullptr);
  for (const auto& d : v.diagnostics) ADD_FAILURE() << FormatDiagnostic(d);
  ASSERT_EQ(v.report.phases.size(), 2u);
  EXPECT_EQ(v.report.phases[0].arith.used, 2);
  EXPECT_EQ(v.report.phases[0].texture.used, 2);
  EXPECT_EQ(v.report.phases[1].arith.used, 0);
  EXPECT_EQ(v.report.phases[1].texture.used, 1);
  EXPECT_EQ(v.report.arith.limit, 16);
}

}  // namespace
}  // namespace ps1x
