// Interpreter behaviour: co-issue, constants, phase, the cnd co-issue quirk, texkill, texture
// stages, coverage, stage images and the per-pixel trace. Expected values derived by hand.
#include "reference/interpreter.h"

#include <gtest/gtest.h>

#include "reference/test_programs.h"

namespace ps1x {
namespace {

using namespace ps1x::testing;

TEST(CoIssue, BothHalvesReadBeforeEitherWrites) {
  // mov r0, c1 (0.25 -> 64); then  mov r0.rgb, c0 (1.0)  +mov r0.a, r0.b
  // The alpha half reads r0.b before the rgb half writes it: 64, not 255 (6.6).
  ShaderInputs in = Frame(1, 1);
  SetConst(&in, 0, 1, 1, 1, 1);
  SetConst(&in, 1, 0.25f, 0.25f, 0.25f, 0.25f);
  Program p = MakeProgram(
      11, {Ins(Opcode::kMov, DR(0), {C(1)}), Ins(Opcode::kMov, DR(0, kMaskRgb), {C(0)}),
           Ins(Opcode::kMov, DR(0, kMaskA), {R(0, 0, Selector::kB)}, {0, false, true})});
  auto r0 = RunPixel(p, Prof("nv2x"), in);
  EXPECT_EQ(r0, (std::array<double, 4>{255, 255, 255, 64}));
  Plan plan = SimplePlan(p);
  ASSERT_EQ(plan.stages.size(), 2u);
  EXPECT_EQ(plan.stages[1].instructions.size(), 2u);
}

TEST(CoIssue, RgbHalfDoesNotSeeAlphaHalf) {
  // mov r0, c1 (0.25); then  mov r0.a, c0 (1)  +mov r0.rgb, r0.a  -> rgb reads the old 0.25 = 64
  ShaderInputs in = Frame(1, 1);
  SetConst(&in, 0, 1, 1, 1, 1);
  SetConst(&in, 1, 0.25f, 0.25f, 0.25f, 0.25f);
  Program p = MakeProgram(
      11, {Ins(Opcode::kMov, DR(0), {C(1)}), Ins(Opcode::kMov, DR(0, kMaskA), {C(0)}),
           Ins(Opcode::kMov, DR(0, kMaskRgb), {R(0, 0, Selector::kA)}, {0, false, true})});
  EXPECT_EQ(RunPixel(p, Prof("nv2x"), in), (std::array<double, 4>{64, 64, 64, 255}));
}

TEST(Constants, DefClampedAndApiOverrides) {
  // def c0, 1.5, -1.5, 0.5, -0.25 -> clamp to [-1,1] -> nv2x (255, -255, 128, -64)
  Program p = MakeProgram(11, {Def(0, 1.5f, -1.5f, 0.5f, -0.25f), Def(1, 0.1f, 0.1f, 0.1f, 0.1f),
                               Def(1, 0.5f, 0.5f, 0.5f, 0.5f),  // last duplicate wins
                               Ins(Opcode::kAdd, DR(0), {C(0), C(1, kModNegate)})});
  ShaderInputs in = Frame(1, 1);
  // r0 = c0 - c1 = (255 - 128, -255 - 128 -> -383 -> clip -256, 0, -64 - 128 = -192)
  EXPECT_EQ(RunPixel(p, Prof("nv2x"), in), (std::array<double, 4>{127, -256, 0, -192}));
  SetConst(&in, 1, 0, 0, 0, 0);  // API constant overrides the def (README "ps1x run")
  EXPECT_EQ(RunPixel(p, Prof("nv2x"), in), (std::array<double, 4>{255, -255, 128, -64}));
}

TEST(Phase, AlphaBecomesZeroAndReadWarns) {
  // ps.1.4: mov r0, c0 (0.5 -> 2048 on r200); phase; mov r0.rgb, r0 -> (2048, 2048, 2048, 0)
  ShaderInputs in = Frame(1, 1);
  SetConst(&in, 0, 0.5f, 0.5f, 0.5f, 0.5f);
  Program p = MakeProgram(14, {Ins(Opcode::kMov, DR(0), {C(0)}), PhaseIns(),
                               Ins(Opcode::kMov, DR(0, kMaskRgb), {R(0)})});
  ReferenceOutput out = RunReference(p, SimplePlan(p), Prof("r200"), in);
  const glm::vec4& r0 = out.result.r0.values[0];
  EXPECT_EQ(r0, glm::vec4(2048, 2048, 2048, 0));
  EXPECT_TRUE(out.diagnostics.empty()) << "rgb read only: no warning";

  // reading r0.a after the marker warns (X001) and reads 0: mov r0, r0 -> alpha 0
  Program q = MakeProgram(
      14, {Ins(Opcode::kMov, DR(0), {C(0)}), PhaseIns(), Ins(Opcode::kMov, DR(0), {R(0)})});
  ReferenceOutput out2 = RunReference(q, SimplePlan(q), Prof("r200"), in);
  EXPECT_EQ(out2.result.r0.values[0].w, 0.0f);
  ASSERT_EQ(out2.diagnostics.size(), 1u);
  EXPECT_EQ(out2.diagnostics[0].code, "X001");
  EXPECT_EQ(out2.diagnostics[0].severity, Severity::kWarning);
}

TEST(CndCoissueQuirk, RgbHalfReturnsSrc1) {
  // r0 = c0 with r0.a = 0 (condition false). Pair  mov r0.a, c3  +cnd r0.rgb, r0.a, c1, c2:
  // docs/hardware.md 11.1 / Wine: src1 (c1 = 1.0 -> 255) whatever the condition.
  ShaderInputs in = Frame(1, 1);
  SetConst(&in, 0, 0, 0, 0, 0);
  SetConst(&in, 1, 1, 1, 1, 1);
  SetConst(&in, 2, 0.25f, 0.25f, 0.25f, 0.25f);
  SetConst(&in, 3, 0.5f, 0.5f, 0.5f, 0.5f);
  Program quirk = MakeProgram(
      11,
      {Ins(Opcode::kMov, DR(0), {C(0)}), Ins(Opcode::kMov, DR(0, kMaskA), {C(3)}),
       Ins(Opcode::kCnd, DR(0, kMaskRgb), {R(0, 0, Selector::kA), C(1), C(2)}, {0, false, true})});
  EXPECT_EQ(RunPixel(quirk, Prof("nv2x"), in), (std::array<double, 4>{255, 255, 255, 128}));
  // Not co-issued: the condition (r0.a = 0) picks src2 = 64
  Program plain =
      MakeProgram(11, {Ins(Opcode::kMov, DR(0), {C(0)}),
                       Ins(Opcode::kCnd, DR(0, kMaskRgb), {R(0, 0, Selector::kA), C(1), C(2)})});
  EXPECT_EQ(RunPixel(plain, Prof("nv2x"), in), (std::array<double, 4>{64, 64, 64, 0}));
  // The co-issued alpha half behaves normally: mov r0.rgb, c3  +cnd r0.a, r0.a, c1, c2 -> a = 64
  Program alpha = MakeProgram(
      11,
      {Ins(Opcode::kMov, DR(0), {C(0)}), Ins(Opcode::kMov, DR(0, kMaskRgb), {C(3)}),
       Ins(Opcode::kCnd, DR(0, kMaskA), {R(0, 0, Selector::kA), C(1), C(2)}, {0, false, true})});
  EXPECT_EQ(RunPixel(alpha, Prof("nv2x"), in), (std::array<double, 4>{128, 128, 128, 64}));
  // ps.1.4 is unaffected: per component on c0 = 0 -> src2
  Program v14 =
      MakeProgram(14, {Ins(Opcode::kMov, DR(0, kMaskA), {C(3)}),
                       Ins(Opcode::kCnd, DR(0, kMaskRgb), {C(0), C(1), C(2)}, {0, false, true})});
  auto r = RunPixel(v14, Prof("r200"), in);
  EXPECT_EQ(r[0], 1024);  // 0.25 * 4096
}

TEST(Texkill, TestsXyzOnly) {
  // texkill t0 on a 2x1 frame: pixel 0 TC0 = (0.5, -0.1, 0, 1) -> killed; pixel 1
  // TC0 = (0.5, 0.5, 0, -1) -> kept (w ignored, 11.6). r0 = c0 = 1.0; background (0, 0.5, 0, 1).
  ShaderInputs in = Frame(2, 1);
  in.pixels.texcoord[0] = {glm::vec4(0.5f, -0.1f, 0, 1), glm::vec4(0.5f, 0.5f, 0, -1)};
  in.pixels.background = glm::vec4(0, 0.5f, 0, 1);
  SetConst(&in, 0, 1, 1, 1, 1);
  Program p = MakeProgram(11, {Ins(Opcode::kTexkill, DT(0), {}), Ins(Opcode::kMov, DR(0), {C(0)})});
  ReferenceOutput out = RunReference(p, SimplePlan(p), Prof("nv2x"), in);
  ASSERT_EQ(out.result.killed.size(), 2u);
  EXPECT_EQ(out.result.killed[0], 1);
  EXPECT_EQ(out.result.killed[1], 0);
  EXPECT_EQ(out.result.r0.values[0], glm::vec4(0, 128, 0, 255)) << "background 0.5 -> 127.5 -> 128";
  EXPECT_EQ(out.result.r0.values[1], glm::vec4(255));
}

TEST(Texkill, Ps14TestsRegister) {
  // texcrd r1.rgb, t0; texkill r1 with TC0 = (0.2, 0.3, -0.01, 0) -> z < 0 -> killed
  ShaderInputs in = Frame(1, 1);
  in.pixels.texcoord[0] = {glm::vec4(0.2f, 0.3f, -0.01f, 0)};
  Program p = MakeProgram(14, {Ins(Opcode::kTexcrd, DR(1, kMaskRgb), {T(0)}),
                               Ins(Opcode::kTexkill, DR(1), {}), Ins(Opcode::kMov, DR(0), {R(1)})});
  ReferenceOutput out = RunReference(p, SimplePlan(p), Prof("r200"), in);
  ASSERT_EQ(out.result.killed.size(), 1u);
  EXPECT_EQ(out.result.killed[0], 1);
}

TEST(Coverage, UncoveredPixelsGetBackground) {
  ShaderInputs in = Frame(2, 1);
  in.pixels.coverage = {0, 1};
  in.pixels.background = glm::vec4(1, 0, 0, 1);
  SetConst(&in, 0, 0.5f, 0.5f, 0.5f, 0.5f);
  Program p = MakeProgram(11, {Ins(Opcode::kMov, DR(0), {C(0)})});
  ReferenceOutput out =
      RunReference(p, SimplePlan(p), Prof("nv2x"), in, {std::make_pair(0, 0), true});
  EXPECT_EQ(out.result.r0.values[0], glm::vec4(255, 0, 0, 255));
  EXPECT_EQ(out.result.r0.values[1], glm::vec4(128));
  ASSERT_TRUE(out.trace);
  EXPECT_FALSE(out.trace->covered);
  EXPECT_TRUE(out.trace->stages.empty());
}

TEST(Texture, TexThenBx2_0x80OnBothGrids) {
  // tex t0 of a 1x1 texture 0x80; mov r0, t0_bx2. nv2x: 128 -> h 256 -> 2 (256 - 255) = 2 -> 1
  // count. d3d8-min: 129 -> h 258 -> 2 (258 - 256) = 4 -> 2 counts.
  ShaderInputs in = Frame(1, 1);
  in.stages[0] = Texture2D(1, 1, {0x80, 0x80, 0x80, 0x80});
  Program p =
      MakeProgram(11, {Ins(Opcode::kTex, DT(0), {}), Ins(Opcode::kMov, DR(0), {T(0, kModBx2)})});
  EXPECT_EQ(RunPixel(p, Prof("nv2x"), in), (std::array<double, 4>{1, 1, 1, 1}));
  EXPECT_EQ(RunPixel(p, Prof("d3d8-min"), in), (std::array<double, 4>{2, 2, 2, 2}));
  // float: 2 (128/255 - 0.5) = 1/255
  auto f = RunPixel(p, Prof("float"), in);
  EXPECT_NEAR(f[0], 1.0 / 255, 1e-7);
}

TEST(Texture, UnboundStageIsOpaqueBlack) {
  ShaderInputs in = Frame(1, 1);
  Program p = MakeProgram(11, {Ins(Opcode::kTex, DT(2), {}), Ins(Opcode::kMov, DR(0), {T(2)})});
  EXPECT_EQ(RunPixel(p, Prof("nv2x"), in), (std::array<double, 4>{0, 0, 0, 255}));
}

TEST(Texture, TexcoordClampsAndSetsW) {
  // TC0 = (1.5, -0.2, 0.25, 0.7) -> (1, 0, 0.25, 1) -> nv2x (255, 0, 64, 255)
  ShaderInputs in = Frame(1, 1);
  in.pixels.texcoord[0] = {glm::vec4(1.5f, -0.2f, 0.25f, 0.7f)};
  Program p =
      MakeProgram(11, {Ins(Opcode::kTexcoord, DT(0), {}), Ins(Opcode::kMov, DR(0), {T(0)})});
  EXPECT_EQ(RunPixel(p, Prof("nv2x"), in), (std::array<double, 4>{255, 0, 64, 255}));
}

TEST(Texture, TexcrdDoesNotClamp) {
  // texcrd r0.rgb, t0 on r200: (1.5, -0.25, 9) -> (6144, -1024, 32768 clipped at 8); alpha 0
  ShaderInputs in = Frame(1, 1);
  in.pixels.texcoord[0] = {glm::vec4(1.5f, -0.25f, 9.0f, 1)};
  Program p = MakeProgram(14, {Ins(Opcode::kTexcrd, DR(0, kMaskRgb), {T(0)})});
  ReferenceOutput out = RunReference(p, SimplePlan(p), Prof("r200"), in);
  EXPECT_EQ(out.result.r0.values[0], glm::vec4(6144, -1024, 32768, 0));
  EXPECT_EQ(out.result.totals.clipped[2], 1);
}

TEST(Texture, TexldDivideByW) {
  // texld r0, t0_dw.xyw on a 4x1 texture (r = 0, 85, 170, 255), TC0 = (1.5, 0, 0, 2):
  // x / w = 0.75 -> floor(0.75 * 4) = 3 -> 255. With w = 0: 1.0 -> floor(4) = 4 -> wraps to 0.
  ShaderInputs in = Frame(2, 1);
  in.pixels.texcoord[0] = {glm::vec4(1.5f, 0, 0, 2), glm::vec4(1.5f, 0, 0, 0)};
  in.stages[0] = Texture2D(4, 1, {0, 0, 0, 255, 85, 0, 0, 255, 170, 0, 0, 255, 255, 0, 0, 255});
  Source s = T(0, kModDw);
  s.swizzle = TexSwizzle::kXyw;
  Program p = MakeProgram(14, {Ins(Opcode::kTexld, DR(0), {s})});
  ReferenceOutput out = RunReference(p, SimplePlan(p), Prof("r200"), in);
  EXPECT_EQ(out.result.r0.values[0].x, 4096) << "255 -> 4096";
  EXPECT_EQ(out.result.r0.values[1].x, 0);
}

TEST(Texture, TexbemHandMatrix) {
  // t0: V8U8 (du, dv) = (64, -64) -> nv2x Round(64 * 255 / 128) = 127.5 -> 128 (du = 128/255),
  // dv = -127.5 -> -127 (-127/255). Stage 1 matrix M00 = 0, M01 = 0.5, M10 = 0.5, M11 = 0, so
  // u' = u + M00 du + M10 dv = 0.375 + 0.5 (-127/255) = 0.12598 -> floor(0.504) = 0
  // v' = v + M01 du + M11 dv = 0.625 + 0.5 (128/255) = 0.87598 -> floor(3.504) = 3
  // on a 4x4 texture whose texel (x, y) has r = 16 x + y, g = 0 -> 3.
  ShaderInputs in = Frame(1, 1);
  in.pixels.texcoord[1] = {glm::vec4(0.375f, 0.625f, 0, 1)};
  in.stages[0] = Texture2D(1, 1, {64, static_cast<uint8_t>(-64), 0, 0}, Filter::kNearest,
                           Wrap::kWrap, TexelFormat::kV8U8);
  std::vector<uint8_t> texels;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      texels.insert(texels.end(), {static_cast<uint8_t>(16 * x + y), 0, 0, 255});
  in.stages[1] = Texture2D(4, 4, texels);
  in.stages[1].bumpenv = {0.0f, 0.5f, 0.5f, 0.0f, 1, 0};
  Program p = MakeProgram(11, {Ins(Opcode::kTex, DT(0), {}), Ins(Opcode::kTexbem, DT(1), {T(0)}),
                               Ins(Opcode::kMov, DR(0), {T(1)})});
  EXPECT_EQ(RunPixel(p, Prof("nv2x"), in)[0], 3);  // texel (0, 3): 16 * 0 + 3
  // Transposed orientation would give u' = 0.375 + 0.5 du = 0.625 -> 2, v' = 0.625 + 0.5 dv =
  // 0.376 -> 1 -> 33: the test tells the two apart.

  // texbeml with LSCALE 0.5, LOFFSET 0.25: t0.b of V8U8 reads 1.0 -> L = 0.75; rgb 3 * 0.75 =
  // 2.25 -> 2, alpha 255 unscaled.
  in.stages[1].bumpenv.lscale = 0.5f;
  in.stages[1].bumpenv.loffset = 0.25f;
  Program q = MakeProgram(11, {Ins(Opcode::kTex, DT(0), {}), Ins(Opcode::kTexbeml, DT(1), {T(0)}),
                               Ins(Opcode::kMov, DR(0), {T(1)})});
  auto r = RunPixel(q, Prof("nv2x"), in);
  EXPECT_EQ(r[0], 2);
  EXPECT_EQ(r[3], 255);
}

TEST(Texture, Texm3x3SpecReflection) {
  // Identity matrix rows in TC1..TC3 and t0 = normal (0, 0, 1) via texcoord (TC0 = (0,0,1)):
  // N = (0, 0, 1); E = c0 = (0, 0.6, 0.8): R = 2 (N.E)/(N.N) N - E = (0, -0.6, 0.8)
  // -> cube face +Z (|z| largest): s = (x/|z| + 1)/2 = 0.5, t = (-y/|z| + 1)/2 = 0.875.
  // A 4x4 face: texel (floor(2), floor(3.5)) = (2, 3); the texel holds r = 16 x + y + 10 f.
  ShaderInputs in = Frame(1, 1);
  in.pixels.texcoord[0] = {glm::vec4(0, 0, 1, 1)};
  in.pixels.texcoord[1] = {glm::vec4(1, 0, 0, 0)};
  in.pixels.texcoord[2] = {glm::vec4(0, 1, 0, 0)};
  in.pixels.texcoord[3] = {glm::vec4(0, 0, 1, 0)};
  SetConst(&in, 0, 0, 0.6f, 0.8f, 0);
  StageBinding cube;
  cube.bound = true;
  cube.texture.type = TextureType::kCube;
  cube.texture.width = cube.texture.height = 4;
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x)
        cube.texture.texels.insert(cube.texture.texels.end(),
                                   {static_cast<uint8_t>(16 * x + y + 10 * f), 0, 0, 255});
  in.stages[3] = cube;
  Program p = MakeProgram(
      11, {Ins(Opcode::kTexcoord, DT(0), {}), Ins(Opcode::kTexm3x3pad, DT(1), {T(0)}),
           Ins(Opcode::kTexm3x3pad, DT(2), {T(0)}), Ins(Opcode::kTexm3x3spec, DT(3), {T(0), C(0)}),
           Ins(Opcode::kMov, DR(0), {T(3)})});
  EXPECT_EQ(RunPixel(p, Prof("nv2x"), in)[0], 16 * 2 + 3 + 10 * 4);
}

TEST(Texture, Texm3x2DepthAndTexdepth) {
  // texm3x2pad t1, t0; texm3x2depth t2, t0 with t0 = (0.5, 0.5, 0.5, 1) via texcoord:
  // u' = TC1.xyz . t0 = (0.5, 0.5, 0) . (128/255...) ; use exact t0 = 1: TC0 = (1, 1, 1)
  // u' = (0.25, 0.25, 0) . (1, 1, 1) = 0.5; w = (0.5, 0.5, 0) . (1,1,1) = 1 -> depth 0.5
  ShaderInputs in = Frame(1, 1);
  in.pixels.texcoord[0] = {glm::vec4(1, 1, 1, 1)};
  in.pixels.texcoord[1] = {glm::vec4(0.25f, 0.25f, 0, 0)};
  in.pixels.texcoord[2] = {glm::vec4(0.5f, 0.5f, 0, 0)};
  SetConst(&in, 0, 1, 1, 1, 1);
  Program p = MakeProgram(
      13, {Ins(Opcode::kTexcoord, DT(0), {}), Ins(Opcode::kTexm3x2pad, DT(1), {T(0)}),
           Ins(Opcode::kTexm3x2depth, DT(2), {T(0)}), Ins(Opcode::kMov, DR(0), {C(0)})});
  ReferenceOutput out = RunReference(p, SimplePlan(p), Prof("nv2x"), in);
  ASSERT_EQ(out.result.depth.size(), 1u);
  EXPECT_EQ(out.result.depth[0], 0.5f);

  // texdepth r5 (1.4): r5 = (-0.25, -0.5) -> -0.25 / -0.5 = 0.5 (Wine's test, 11.3)
  ShaderInputs in2 = Frame(1, 1);
  SetConst(&in2, 0, -0.25f, -0.5f, 0, 0);
  SetConst(&in2, 1, 1, 1, 1, 1);
  Program q =
      MakeProgram(14, {Ins(Opcode::kMov, DR(5), {C(0)}), PhaseIns(),
                       Ins(Opcode::kTexdepth, DR(5), {}), Ins(Opcode::kMov, DR(0), {C(1)})});
  ReferenceOutput out2 = RunReference(q, SimplePlan(q), Prof("r200"), in2);
  ASSERT_EQ(out2.result.depth.size(), 1u);
  EXPECT_EQ(out2.result.depth[0], 0.5f);
}

TEST(Texture, Texreg2arAndDp3) {
  // t0 = texel (a = 255, r = 0) -> texreg2ar t1, t0 samples (u, v) = (1.0, 0) on a 2x2
  // texture, nearest: floor(2) = 2 wraps to 0, row 0 -> texel (0, 0) r = 7.
  ShaderInputs in = Frame(1, 1);
  in.stages[0] = Texture2D(1, 1, {0, 0, 0, 255});
  in.stages[1] = Texture2D(2, 2, {7, 0, 0, 255, 9, 0, 0, 255, 11, 0, 0, 255, 13, 0, 0, 255});
  Program p = MakeProgram(11, {Ins(Opcode::kTex, DT(0), {}), Ins(Opcode::kTexreg2ar, DT(1), {T(0)}),
                               Ins(Opcode::kMov, DR(0), {T(1)})});
  EXPECT_EQ(RunPixel(p, Prof("nv2x"), in)[0], 7);
  // texdp3 t1, t0 with t0 = texel (255, 128, 0) = (1, 128/255, 0) and TC1 = (0.25, 0.5, 0.5):
  // (0.25 * 255 + 0.5 * 128 + 0) / 255 = 127.75 / 255 -> 128 counts in every channel
  in.stages[0] = Texture2D(1, 1, {255, 128, 0, 0});
  in.pixels.texcoord[1] = {glm::vec4(0.25f, 0.5f, 0.5f, 1)};
  Program q = MakeProgram(12, {Ins(Opcode::kTex, DT(0), {}), Ins(Opcode::kTexdp3, DT(1), {T(0)}),
                               Ins(Opcode::kMov, DR(0), {T(1)})});
  EXPECT_EQ(RunPixel(q, Prof("nv2x"), in), (std::array<double, 4>{128, 128, 128, 128}));
}

TEST(Results, StageImagesCountsAndTrace) {
  // mul_x4 r0, c0, c0 with c0 = 0.75 clips every channel at every pixel of a 2x2 frame.
  ShaderInputs in = Frame(2, 2);
  SetConst(&in, 0, 0.75f, 0.75f, 0.75f, 0.75f);
  Program p = MakeProgram(
      11, {Ins(Opcode::kMov, DR(1, kMaskA), {C(0)}), Ins(Opcode::kMul, DR(0), {C(0), C(0)}, {2})});
  ReferenceOptions opt;
  opt.trace_pixel = std::make_pair(1, 1);
  ReferenceOutput out = RunReference(p, SimplePlan(p), Prof("nv2x"), in, opt);
  ASSERT_EQ(out.result.stages.size(), 2u);
  ASSERT_EQ(out.result.stages[0].written.size(), 1u);
  EXPECT_EQ(out.result.stages[0].written[0].reg, (Register{RegFile::kTemp, 1}));
  EXPECT_EQ(out.result.stages[0].written[0].mask, kMaskA);
  EXPECT_EQ(out.result.stages[0].written[0].values[3].w, 191) << "0.75 * 255 = 191.25 -> 191";
  EXPECT_EQ(out.result.stages[1].counts.clipped, (std::array<int64_t, 4>{4, 4, 4, 4}));
  EXPECT_EQ(out.result.totals.clipped[0], 4);
  ASSERT_TRUE(out.trace);
  ASSERT_EQ(out.trace->stages.size(), 2u);
  const TraceInstruction& ti = out.trace->stages[1].instructions[0];
  ASSERT_EQ(ti.sources.size(), 2u);
  EXPECT_EQ(ti.sources[0].raw[0], 191);
  EXPECT_EQ(ti.sources[0].modified[0], 191);
  EXPECT_NEAR(ti.exact[0], 191.0 * 191.0 * 4 / 255, 1e-9);  // 572.25...
  EXPECT_EQ(ti.result[0], 255);
  EXPECT_EQ(ti.clipped, kMaskAll);
  EXPECT_EQ(ti.written, kMaskAll);
  EXPECT_EQ(out.trace->final_8bit, (std::array<int, 4>{255, 255, 255, 255}));

  // keep_stage_images = false: counts stay, images go
  opt.keep_stage_images = false;
  ReferenceOutput lean = RunReference(p, SimplePlan(p), Prof("nv2x"), in, opt);
  EXPECT_TRUE(lean.result.stages[1].written.empty());
  EXPECT_EQ(lean.result.stages[1].counts.clipped[0], 4);
}

}  // namespace
}  // namespace ps1x

namespace ps1x {
namespace {

using namespace ps1x::testing;

TEST(Results, TruncateProfileFloorsTiesAndNegatives) {
  // d3d8-min with truncate: 0.5 * (1/256) = 0.5 count -> floor 0; -0.5 count -> floor -1
  Profile trunc = Prof("d3d8-min");
  trunc.rounding = Rounding::kTruncate;
  ShaderInputs in = Frame(1, 1);
  SetConst(&in, 0, 0.5f, -0.5f, 0.5f, -0.5f);
  SetConst(&in, 1, 1.0f / 256, 1.0f / 256, 1.0f / 256, 1.0f / 256);
  Program p = MakeProgram(11, {Ins(Opcode::kMul, DR(0), {C(0), C(1)})});
  EXPECT_EQ(RunPixel(p, trunc, in), (std::array<double, 4>{0, -1, 0, -1}));
}

TEST(Results, DeadStagesAreNotRun) {
  // mov r1, c0 is dead (never read); a plan that says so yields one stage result
  ShaderInputs in = Frame(1, 1);
  Program p = MakeProgram(11, {Ins(Opcode::kMov, DR(1), {C(0)}), Ins(Opcode::kMov, DR(0), {C(1)})});
  Plan plan = SimplePlan(p);
  plan.stages[0].live = false;
  ReferenceOutput out = RunReference(p, plan, Prof("nv2x"), in);
  ASSERT_EQ(out.result.stages.size(), 1u);
  EXPECT_EQ(out.result.stages[0].stage, 1);
}

TEST(Results, TextureTraceShowsAddressing) {
  // tex t0 at pixel (1, 0) of a 2x1 frame: u = 0.75 -> nearest texel floor(1.5) = 1 (r = 255)
  ShaderInputs in = Frame(2, 1);
  in.stages[0] = Texture2D(2, 1, {0, 0, 0, 255, 255, 0, 0, 255});
  Program p = MakeProgram(11, {Ins(Opcode::kTex, DT(0), {}), Ins(Opcode::kMov, DR(0), {T(0)})});
  ReferenceOutput out =
      RunReference(p, SimplePlan(p), Prof("nv2x"), in, {std::make_pair(1, 0), true});
  ASSERT_TRUE(out.trace);
  const TraceInstruction& tex = out.trace->stages[0].instructions[0];
  auto find = [&](const char* name) -> const TraceValue* {
    for (const auto& a : tex.address)
      if (a.name == name) return &a;
    return nullptr;
  };
  ASSERT_TRUE(find("coord"));
  EXPECT_EQ(find("coord")->value[0], 0.75);
  ASSERT_TRUE(find("texel_index"));
  EXPECT_EQ(find("texel_index")->value[0], 1);
  ASSERT_TRUE(find("texel8"));
  EXPECT_EQ(find("texel8")->value[0], 255);
  EXPECT_EQ(tex.result[0], 255);
  EXPECT_EQ(tex.written, kMaskAll);
}

}  // namespace
}  // namespace ps1x
