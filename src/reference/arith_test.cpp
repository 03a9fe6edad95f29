// One row per opcode and modifier case, run through the whole interpreter (constants in,
// r0 out). Expected grid integers are derived by hand in each row.
#include <gtest/gtest.h>

#include <cmath>

#include "reference/interpreter.h"
#include "reference/test_programs.h"

namespace ps1x {
namespace {

using namespace ps1x::testing;

struct OpRow {
  const char* name;
  const char* profile;
  int version;
  std::vector<glm::vec4> constants;  // c0.. set through the API
  std::vector<Instruction> program;
  std::array<double, 4> expected;    // r0 counts
  std::array<int64_t, 4> clipped{};  // expected clip counters (one pixel)
  std::array<int64_t, 4> saturated{};
};

void RunRows(const std::vector<OpRow>& rows) {
  for (const auto& row : rows) {
    ShaderInputs in = Frame(1, 1);
    for (size_t i = 0; i < row.constants.size(); ++i) {
      in.constants[i] = row.constants[i];
      in.constant_set[i] = true;
    }
    Program p = MakeProgram(row.version, row.program);
    ReferenceOutput out = RunReference(p, SimplePlan(p), Prof(row.profile), in);
    const glm::vec4& r0 = out.result.r0.values[0];
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(r0[c], row.expected[c]) << row.name << " component " << c;
      EXPECT_EQ(out.result.totals.clipped[c], row.clipped[c]) << row.name << " clipped " << c;
      EXPECT_EQ(out.result.totals.saturated[c], row.saturated[c]) << row.name << " saturated " << c;
    }
  }
}

const glm::vec4 kHalf(0.5f), kOne(1.0f), kZero(0.0f), kQuarter(0.25f);

TEST(ArithOps, TableNv2x) {
  // nv2x: D = 255; 0.5 -> 128 (127.5 ties up), 0.25 -> 64 (63.75), 1 -> 255.
  std::vector<OpRow> rows = {
      {"mov", "nv2x", 11, {kHalf}, {Ins(Opcode::kMov, DR(0), {C(0)})}, {128, 128, 128, 128}},
      // add: h = 256 + 128 = 384 over 2D -> 192 counts
      {"add",
       "nv2x",
       11,
       {kHalf, kQuarter},
       {Ins(Opcode::kAdd, DR(0), {C(0), C(1)})},
       {192, 192, 192, 192}},
      // sub: 64 - 128 = -64
      {"sub",
       "nv2x",
       11,
       {kHalf, kQuarter},
       {Ins(Opcode::kSub, DR(0), {C(1), C(0)})},
       {-64, -64, -64, -64}},
      // mul: 128 * 128 / 255 = 64.25 -> 64
      {"mul", "nv2x", 11, {kHalf}, {Ins(Opcode::kMul, DR(0), {C(0), C(0)})}, {64, 64, 64, 64}},
      // mad: (256 * 256 + 2 * 255 * 128) / 1020 = 130816 / 1020 = 128.25 -> 128
      {"mad",
       "nv2x",
       11,
       {kHalf, kQuarter},
       {Ins(Opcode::kMad, DR(0), {C(0), C(0), C(1)})},
       {128, 128, 128, 128}},
      // lrp 0.25 * 1 + 0.75 * 0: h0 h1 = 128 * 510 = 65280; (510 - 128) * 0; /1020 = 64
      {"lrp",
       "nv2x",
       11,
       {kQuarter, kOne, kZero},
       {Ins(Opcode::kLrp, DR(0), {C(0), C(1), C(2)})},
       {64, 64, 64, 64}},
      // lrp 0.5, 1, 0.25: 256 * 510 + (510 - 256) * 128 = 130560 + 32512 = 163072 / 1020 = 159.87
      // -> 160
      {"lrp mix",
       "nv2x",
       11,
       {kHalf, kOne, kQuarter},
       {Ins(Opcode::kLrp, DR(0), {C(0), C(1), C(2)})},
       {160, 160, 160, 160}},
      // dp3 (0.5,0.5,0.5).(1,0.5,0): 256 * 510 + 256 * 256 = 196096 / 1020 = 192.25 -> 192
      {"dp3",
       "nv2x",
       11,
       {glm::vec4(0.5f, 0.5f, 0.5f, 1), glm::vec4(1, 0.5f, 0, 1)},
       {Ins(Opcode::kDp3, DR(0), {C(0), C(1)})},
       {192, 192, 192, 192}},
      // dp4 adds the alpha term 256 * 510 = 130560: 326656 / 1020 = 320.25 -> 320 -> clipped to 255
      {"dp4 clips",
       "nv2x",
       12,
       {glm::vec4(0.5f, 0.5f, 0.5f, 0.5f), glm::vec4(1, 0.5f, 0, 1)},
       {Ins(Opcode::kDp4, DR(0), {C(0), C(1)})},
       {255, 255, 255, 255},
       {1, 1, 1, 1}},
      // _x4 overflow: 0.75 -> 191; 191 * 191 * 4 / 255 = 572.25 -> clips at 1.0 = 255
      {"mul_x4 overflow",
       "nv2x",
       11,
       {glm::vec4(0.75f)},
       {Ins(Opcode::kMul, DR(0), {C(0), C(0)}, {2})},
       {255, 255, 255, 255},
       {1, 1, 1, 1}},
      // negative: -572 -> clips at -256 (-256/255 is nv2x's lowest value)
      {"mul_x4 negative overflow",
       "nv2x",
       11,
       {glm::vec4(0.75f)},
       {Ins(Opcode::kMul, DR(0), {C(0, kModNegate), C(0)}, {2})},
       {-256, -256, -256, -256},
       {1, 1, 1, 1}},
      // sat after the shift: same product saturates, not clips
      {"mul_x4_sat",
       "nv2x",
       11,
       {glm::vec4(0.75f)},
       {Ins(Opcode::kMul, DR(0), {C(0), C(0)}, {2, true})},
       {255, 255, 255, 255},
       {},
       {1, 1, 1, 1}},
      // _d2 then sat of a negative: -64 / 2 = -32 -> sat 0
      {"sub_d2_sat",
       "nv2x",
       11,
       {kHalf, kQuarter},
       {Ins(Opcode::kSub, DR(0), {C(1), C(0)}, {-1, true})},
       {0, 0, 0, 0},
       {},
       {1, 1, 1, 1}},
      // largest magnitude: sub -1 - 1 = -2 -> -256 (clipped); (-256/255)^2: 512 * 512 / 1020 =
      // 257.0039 -> 257 -> clipped at 255
      {"largest product",
       "nv2x",
       11,
       {kOne},
       {Ins(Opcode::kSub, DR(1), {C(0, kModNegate), C(0)}), Ins(Opcode::kMul, DR(0), {R(1), R(1)})},
       {255, 255, 255, 255},
       {2, 2, 2, 2}},
      // bx2 of -0.5 (NV clamp): -128 -> max 0 -> 2 (0 - 255) = -510 half-steps = -255
      {"bx2 negative nv",
       "nv2x",
       11,
       {glm::vec4(-0.5f)},
       {Ins(Opcode::kMov, DR(0), {C(0, kModBx2)})},
       {-255, -255, -255, -255}},
      // bias of -0.5 (NV clamp): -255 half-steps = -127.5 counts -> tie up -> -127
      {"bias negative nv",
       "nv2x",
       11,
       {glm::vec4(-0.5f)},
       {Ins(Opcode::kMov, DR(0), {C(0, kModBias)})},
       {-127, -127, -127, -127}},
      // 1-x of -0.5 (NV clamp): 510 - 0 = 510 half-steps = 255
      {"invert negative nv",
       "nv2x",
       11,
       {glm::vec4(-0.5f)},
       {Ins(Opcode::kMov, DR(0), {C(0, kModInvert)})},
       {255, 255, 255, 255}},
  };
  RunRows(rows);
}

TEST(ArithOps, BinaryGridsAndR200) {
  std::vector<OpRow> rows = {
      // d3d8-min D = 256, no NV clamps: bx2 of -0.5 = -128: 2 (-256 - 256) = -1024 half-steps =
      // -512 counts -> clipped at -256
      {"bx2 negative exact",
       "d3d8-min",
       11,
       {glm::vec4(-0.5f)},
       {Ins(Opcode::kMov, DR(0), {C(0, kModBx2)})},
       {-256, -256, -256, -256},
       {1, 1, 1, 1}},
      // r200 D = 4096: bias of -0.5: -4096 - 4096 = -8192 half-steps = -4096 (-1.0)
      {"bias negative exact",
       "r200",
       14,
       {glm::vec4(-0.5f)},
       {Ins(Opcode::kMov, DR(0), {C(0, kModBias)})},
       {-4096, -4096, -4096, -4096}},
      // 1-x of -0.5: 8192 + 4096 = 12288 half-steps = 6144 (1.5)
      {"invert negative exact",
       "r200",
       14,
       {glm::vec4(-0.5f)},
       {Ins(Opcode::kMov, DR(0), {C(0, kModInvert)})},
       {6144, 6144, 6144, 6144}},
      // rounding tie on a binary grid: 0.5 * (1/256) = 1/512 = 0.5 count -> nearest ties up -> 1
      {"tie up",
       "d3d8-min",
       11,
       {kHalf, glm::vec4(1.0f / 256)},
       {Ins(Opcode::kMul, DR(0), {C(0), C(1)})},
       {1, 1, 1, 1}},
      // -0.5 count -> floor(-0.5 + 0.5) = 0
      {"negative tie up",
       "d3d8-min",
       11,
       {glm::vec4(-0.5f), glm::vec4(1.0f / 256)},
       {Ins(Opcode::kMul, DR(0), {C(0), C(1)})},
       {0, 0, 0, 0}},
      // r200 largest: add_x8 1 + 1 = 16 -> 8 (clipped, 32768); mul_x8 8 * 8 * 8 = 512 -> 8
      // (clipped)
      {"r200 8x8",
       "r200",
       14,
       {kOne},
       {Ins(Opcode::kAdd, DR(1), {C(0), C(0)}, {3}), Ins(Opcode::kMul, DR(0), {R(1), R(1)}, {3})},
       {32768, 32768, 32768, 32768},
       {2, 2, 2, 2}},
      // -8 * 8 = -64 -> -8 (clipped)
      {"r200 -8x8",
       "r200",
       14,
       {kOne},
       {Ins(Opcode::kAdd, DR(1), {C(0), C(0)}, {3}),
        Ins(Opcode::kMul, DR(0), {R(1, kModNegate), R(1)})},
       {-32768, -32768, -32768, -32768},
       {2, 2, 2, 2}},
      // 8 * (1/4096): h = 65536, 2: n = 131072, q = 4 * 4096^2 -> 131072 * 4096 / 67108864 = 8
      {"r200 8 x lsb",
       "r200",
       14,
       {kOne, glm::vec4(1.0f / 4096)},
       {Ins(Opcode::kAdd, DR(1), {C(0), C(0)}, {3}), Ins(Opcode::kMul, DR(0), {R(1), C(1)})},
       {8, 8, 8, 8},
       {1, 1, 1, 1}},
      // dp4_x8 of (8,8,8,8) with itself: 4 * 64 * 8 = 2048 -> 8 (clipped); n = 4 * 2^32 * 8 = 2^37
      {"r200 dp4 largest",
       "r200",
       14,
       {kOne},
       {Ins(Opcode::kAdd, DR(1), {C(0), C(0)}, {3}), Ins(Opcode::kDp4, DR(0), {R(1), R(1)}, {3})},
       {32768, 32768, 32768, 32768},
       {2, 2, 2, 2}},
      // r200 _x2 source modifier (1.4) and _d8: 0.5 _x2 = 1.0; * 1 / 8 = 0.125 = 512
      {"x2 source, d8",
       "r200",
       14,
       {kHalf, kOne},
       {Ins(Opcode::kMul, DR(0), {C(0, kModX2), C(1)}, {-3})},
       {512, 512, 512, 512}},
  };
  RunRows(rows);
}

TEST(ArithOps, Cnd_ConditionExactlyHalf) {
  const glm::vec4 c1(1, 1, 1, 1), c2(0, 0, 0, 0);
  std::vector<OpRow> rows = {
      // ps.1.1 on d3d8-min: r0.a = 0.5 = 128/256 exactly; h = 256 > D = 256 is false -> src2
      {"1.1 d3d8-min 0.5 -> src2",
       "d3d8-min",
       11,
       {kHalf, c1, c2},
       {Ins(Opcode::kMov, DR(0), {C(0)}),
        Ins(Opcode::kCnd, DR(0), {R(0, 0, Selector::kA), C(1), C(2)})},
       {0, 0, 0, 0}},
      // 129/256 > 0.5 -> src1 (256 counts)
      {"1.1 d3d8-min 129/256 -> src1",
       "d3d8-min",
       11,
       {glm::vec4(129.0f / 256), c1, c2},
       {Ins(Opcode::kMov, DR(0), {C(0)}),
        Ins(Opcode::kCnd, DR(0), {R(0, 0, Selector::kA), C(1), C(2)})},
       {256, 256, 256, 256}},
      // nv2x: "0.5" is 128/255 = 0.50196 (0.5 is not on the grid): 256 > 255 -> src1
      {"1.1 nv2x 0.5 -> src1",
       "nv2x",
       11,
       {kHalf, c1, c2},
       {Ins(Opcode::kMov, DR(0), {C(0)}),
        Ins(Opcode::kCnd, DR(0), {R(0, 0, Selector::kA), C(1), C(2)})},
       {255, 255, 255, 255}},
      // nv2x 127/255 = 0.498 -> src2
      {"1.1 nv2x 127/255 -> src2",
       "nv2x",
       11,
       {glm::vec4(127.0f / 255), c1, c2},
       {Ins(Opcode::kMov, DR(0), {C(0)}),
        Ins(Opcode::kCnd, DR(0), {R(0, 0, Selector::kA), C(1), C(2)})},
       {0, 0, 0, 0}},
      // 1.1 tests r0.a for every component, whatever r0.rgb holds: r0 = (1,1,1, 0.25) -> src2
      {"1.1 uses r0.a only",
       "nv2x",
       11,
       {glm::vec4(1, 1, 1, 0.25f), c1, c2},
       {Ins(Opcode::kMov, DR(0), {C(0)}),
        Ins(Opcode::kCnd, DR(0), {R(0, 0, Selector::kA), C(1), C(2)})},
       {0, 0, 0, 0}},
      // 1.4 per component on r200 (D = 4096): (0.5, 0.5 + 1/4096, 0.25, 1): 2048 > 2048 no;
      // 2049 yes; no; yes -> (src2, src1, src2, src1) = (0, 4096, 0, 4096)
      {"1.4 per component",
       "r200",
       14,
       {glm::vec4(0.5f, 0.5f + 1.0f / 4096, 0.25f, 1), c1, c2},
       {Ins(Opcode::kCnd, DR(0), {C(0), C(1), C(2)})},
       {0, 4096, 0, 4096}},
  };
  RunRows(rows);
}

TEST(ArithOps, Cmp_ZeroSelectsSrc1) {
  // cmp: s0 >= 0 -> src1. (0, -1/4096, 1/4096, -0.0) -> (src1, src2, src1, src1): -0.0 is count 0
  std::vector<OpRow> rows = {
      {"1.4 cmp",
       "r200",
       14,
       {glm::vec4(0.0f, -1.0f / 4096, 1.0f / 4096, -0.0f), glm::vec4(1), glm::vec4(-1)},
       {Ins(Opcode::kCmp, DR(0), {C(0), C(1), C(2)})},
       {4096, -4096, 4096, 4096}},
      // ps.1.2 on nv2x: 0 -> src1; -1/255 -> src2
      {"1.2 cmp",
       "nv2x",
       12,
       {glm::vec4(0.0f, -1.0f / 255, 0, 0), glm::vec4(1), glm::vec4(0)},
       {Ins(Opcode::kCmp, DR(0), {C(0), C(1), C(2)})},
       {255, 0, 255, 255}},
  };
  RunRows(rows);
}

TEST(ArithOps, Bem_HandMatrix) {
  // bem r1.rg, c0, c1 with stage 1's matrix M00 = 0.5, M01 = 0.25, M10 = -0.5, M11 = 1 (r200):
  // r = 0.25 + 0.5 * 0.5 + (-0.5) * 0.25 = 0.375 -> 1536; g = 0.25 + 0.25 * 0.5 + 1 * 0.25 = 0.625
  // -> 2560. Matrix entries are grid counts: 2048, 1024, -2048, 4096.
  ShaderInputs in = Frame(1, 1);
  SetConst(&in, 0, 0.25f, 0.25f, 0, 0);
  SetConst(&in, 1, 0.5f, 0.25f, 0, 0);
  in.stages[1].bumpenv = {0.5f, 0.25f, -0.5f, 1.0f, 1, 0};
  Program p = MakeProgram(14, {Ins(Opcode::kBem, DR(1, kMaskR | kMaskG), {C(0), C(1)}),
                               Ins(Opcode::kMov, DR(0), {R(1)})});
  auto r0 = RunPixel(p, Prof("r200"), in);
  EXPECT_EQ(r0[0], 1536);
  EXPECT_EQ(r0[1], 2560);
}

TEST(ArithOps, FloatProfileIsPlainFloat) {
  // float: bx2 of the texel-free constant 0.5 is 0; mad 0.3 * 0.7 + 0.1 in float32
  ShaderInputs in = Frame(1, 1);
  SetConst(&in, 0, 0.3f, 0.3f, 0.3f, 0.3f);
  SetConst(&in, 1, 0.7f, 0.7f, 0.7f, 0.7f);
  SetConst(&in, 2, 0.1f, 0.1f, 0.1f, 0.1f);
  Program p = MakeProgram(11, {Ins(Opcode::kMad, DR(0), {C(0), C(1), C(2)}, {1})});
  auto r0 = RunPixel(p, Prof("float"), in);
  EXPECT_EQ(static_cast<float>(r0[0]), (0.3f * 0.7f + 0.1f) * 2.0f);
  // and no range clamp: the result is above 1
  EXPECT_GT(r0[0], 0.6);
}

TEST(ArithOps, FloatProfileFlushesDenormalsToSignedZero) {
  // docs/arithmetic.md "Float profile": every step's denormal result becomes a zero of its sign
  // (D3D10+ float rules; llvmpipe's FTZ/DAZ). 2^-64 2^-64 = 2^-128 is denormal; 2^-63 2^-63 =
  // 2^-126 is the smallest normal float and stays.
  const float t = std::ldexp(1.0f, -64), u = std::ldexp(1.0f, -63), tiny = std::ldexp(1.5f, -126);
  ShaderInputs in = Frame(1, 1);
  SetConst(&in, 0, t, -t, u, 1e-40f);  // the last is a denormal constant: flushed on load
  SetConst(&in, 1, t, t, u, 1.0f);
  SetConst(&in, 2, tiny, tiny, tiny, tiny);
  Program mul = MakeProgram(14, {Ins(Opcode::kMul, DR(0), {C(0), C(1)})});
  auto r0 = RunPixel(mul, Prof("float"), in);
  EXPECT_EQ(r0[0], 0.0);
  EXPECT_TRUE(std::signbit(r0[1])) << "-2^-128 flushes to -0";
  EXPECT_EQ(r0[1], 0.0);
  EXPECT_EQ(r0[2], std::ldexp(1.0, -126));
  EXPECT_EQ(r0[3], 0.0);
  // mad: the product is flushed before the sum (gradual underflow would give 1.75 2^-126).
  Program mad = MakeProgram(14, {Ins(Opcode::kMad, DR(0), {C(0), C(1), C(2)})});
  r0 = RunPixel(mad, Prof("float"), in);
  EXPECT_EQ(r0[0], static_cast<double>(tiny));
  // _d8 of 2^-126 is 2^-129, denormal: flushed after the shift.
  Program d8 = MakeProgram(14, {Ins(Opcode::kMul, DR(0), {C(0), C(1)}, {-3})});
  r0 = RunPixel(d8, Prof("float"), in);
  EXPECT_EQ(r0[2], 0.0);
}

}  // namespace
}  // namespace ps1x
