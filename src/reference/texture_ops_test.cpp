// The long tail of texture instructions (docs/hardware.md 5.1, 5.2) on hand textures; each
// expected texel is derived in the comment from the addressing rule and sampling.h.
#include <gtest/gtest.h>

#include "reference/interpreter.h"
#include "reference/test_programs.h"

namespace ps1x {
namespace {

using namespace ps1x::testing;

// 4x4 rgba8 texture whose texel (x, y) has r = 16 x + y.
StageBinding Grid4() {
  std::vector<uint8_t> texels;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      texels.insert(texels.end(), {static_cast<uint8_t>(16 * x + y), 0, 0, 255});
  return Texture2D(4, 4, texels);
}

TEST(TextureOps, Texm3x2tex) {
  // t0 = texcoord (1, 1, 1) = 1.0 per channel; u' = (0.25, 0.25, 0) . t0 = 0.5,
  // v' = (0.125, 0.25, 0.5) . t0 = 0.875 -> texel (floor 2, floor 3.5 = 3) of stage 2 -> 35
  ShaderInputs in = Frame(1, 1);
  in.pixels.texcoord[0] = {glm::vec4(1, 1, 1, 1)};
  in.pixels.texcoord[1] = {glm::vec4(0.25f, 0.25f, 0, 0)};
  in.pixels.texcoord[2] = {glm::vec4(0.125f, 0.25f, 0.5f, 0)};
  in.stages[2] = Grid4();
  Program p =
      MakeProgram(11, {Ins(Opcode::kTexcoord, DT(0), {}), Ins(Opcode::kTexm3x2pad, DT(1), {T(0)}),
                       Ins(Opcode::kTexm3x2tex, DT(2), {T(0)}), Ins(Opcode::kMov, DR(0), {T(2)})});
  EXPECT_EQ(RunPixel(p, Prof("nv2x"), in)[0], 35);
}

ShaderInputs Matrix3Inputs() {
  // rows (0.25,0.25,0), (0.125,0.25,0.5), (0.25,0,0) on t0 = (1,1,1): (u', v', w') = (0.5, 0.875,
  // 0.25)
  ShaderInputs in = Frame(1, 1);
  in.pixels.texcoord[0] = {glm::vec4(1, 1, 1, 1)};
  in.pixels.texcoord[1] = {glm::vec4(0.25f, 0.25f, 0, 0)};
  in.pixels.texcoord[2] = {glm::vec4(0.125f, 0.25f, 0.5f, 0)};
  in.pixels.texcoord[3] = {glm::vec4(0.25f, 0, 0, 0)};
  return in;
}

Program Matrix3(Opcode last, int version) {
  return MakeProgram(version,
                     {Ins(Opcode::kTexcoord, DT(0), {}), Ins(Opcode::kTexm3x3pad, DT(1), {T(0)}),
                      Ins(Opcode::kTexm3x3pad, DT(2), {T(0)}), Ins(last, DT(3), {T(0)}),
                      Ins(Opcode::kMov, DR(0), {T(3)})});
}

TEST(TextureOps, Texm3x3texVolume) {
  // 4x4x4 volume, texel r = 16 x + y + 64 z, nearest at (0.5, 0.875, 0.25) -> (2, 3, 1) -> 99
  ShaderInputs in = Matrix3Inputs();
  StageBinding vol;
  vol.bound = true;
  vol.texture.type = TextureType::kVolume;
  vol.texture.width = vol.texture.height = vol.texture.depth = 4;
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x)
        vol.texture.texels.insert(vol.texture.texels.end(),
                                  {static_cast<uint8_t>(16 * x + y + 64 * z), 0, 0, 255});
  in.stages[3] = vol;
  EXPECT_EQ(RunPixel(Matrix3(Opcode::kTexm3x3tex, 11), Prof("nv2x"), in)[0], 99);
}

TEST(TextureOps, Texm3x3StoresVector) {
  // t3 = (0.5, 0.875, 0.25, 1) -> nv2x (127.5 -> 128, 223.125 -> 223, 63.75 -> 64, 255)
  EXPECT_EQ(RunPixel(Matrix3(Opcode::kTexm3x3, 12), Prof("nv2x"), Matrix3Inputs()),
            (std::array<double, 4>{128, 223, 64, 255}));
}

TEST(TextureOps, Texm3x3vspecEyeFromQ) {
  // Identity rows and N = t0 = (0,0,1): N = (0,0,1); E = (TC1.q, TC2.q, TC3.q) = (0, 0.6, 0.8);
  // R = 2 (0.8) / 1 N - E = (0, -0.6, 0.8) -> cube +Z, s = 0.5, t = (0.6/0.8 + 1)/2 = 0.875 ->
  // 4x4 face texel (2, 3); texel r = 16 x + y + 10 face -> 32 + 3 + 40 = 75
  ShaderInputs in = Frame(1, 1);
  in.pixels.texcoord[0] = {glm::vec4(0, 0, 1, 1)};
  in.pixels.texcoord[1] = {glm::vec4(1, 0, 0, 0)};
  in.pixels.texcoord[2] = {glm::vec4(0, 1, 0, 0.6f)};
  in.pixels.texcoord[3] = {glm::vec4(0, 0, 1, 0.8f)};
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
  EXPECT_EQ(RunPixel(Matrix3(Opcode::kTexm3x3vspec, 11), Prof("nv2x"), in)[0], 75);
}

TEST(TextureOps, Texreg2gbAndRgb) {
  // t0 texel (128, 64, 192): gb -> (64/255, 192/255) = (0.251, 0.753) -> (floor 1.004, floor 3.012)
  // = (1, 3) -> 19; rgb (2D uses r, g) -> (0.502, 0.251) -> (2, 1) -> 33
  ShaderInputs in = Frame(1, 1);
  in.stages[0] = Texture2D(1, 1, {128, 64, 192, 255});
  in.stages[1] = Grid4();
  Program gb =
      MakeProgram(11, {Ins(Opcode::kTex, DT(0), {}), Ins(Opcode::kTexreg2gb, DT(1), {T(0)}),
                       Ins(Opcode::kMov, DR(0), {T(1)})});
  EXPECT_EQ(RunPixel(gb, Prof("nv2x"), in)[0], 19);
  Program rgb =
      MakeProgram(12, {Ins(Opcode::kTex, DT(0), {}), Ins(Opcode::kTexreg2rgb, DT(1), {T(0)}),
                       Ins(Opcode::kMov, DR(0), {T(1)})});
  EXPECT_EQ(RunPixel(rgb, Prof("nv2x"), in)[0], 33);
}

TEST(TextureOps, Texdp3tex) {
  // t0 = texel (255, 128, 0) = (1, 128/255, 0); TC1 = (0.25, 0.5, 0): u = 0.25 + 0.25098 =
  // 0.50098, v = 0 -> texel (floor 2.004 = 2, 0) -> 32
  ShaderInputs in = Frame(1, 1);
  in.stages[0] = Texture2D(1, 1, {255, 128, 0, 255});
  in.stages[1] = Grid4();
  in.pixels.texcoord[1] = {glm::vec4(0.25f, 0.5f, 0, 1)};
  Program p = MakeProgram(12, {Ins(Opcode::kTex, DT(0), {}), Ins(Opcode::kTexdp3tex, DT(1), {T(0)}),
                               Ins(Opcode::kMov, DR(0), {T(1)})});
  EXPECT_EQ(RunPixel(p, Prof("nv2x"), in)[0], 32);
}

TEST(TextureOps, Ps14DependentReadWithDz) {
  // phase 1: texcrd r1.rgb, t0 with TC0 = (0.5, 0.25, 0.5) -> r200 (2048, 1024, 2048);
  // phase 2: texld r0, r1_dz -> (x/z, y/z) = (1.0, 0.5) -> floor(4) = 4 wraps to 0, floor(2) = 2
  // -> texel (0, 2) r = 2 -> r200 Round(2 * 4096 / 255) = 32.1 -> 32
  ShaderInputs in = Frame(1, 1);
  in.pixels.texcoord[0] = {glm::vec4(0.5f, 0.25f, 0.5f, 1)};
  in.stages[0] = Grid4();
  Program p = MakeProgram(14, {Ins(Opcode::kTexcrd, DR(1, kMaskRgb), {T(0)}), PhaseIns(),
                               Ins(Opcode::kTexld, DR(0), {R(1, kModDz)})});
  EXPECT_EQ(RunPixel(p, Prof("r200"), in)[0], 32);
}

TEST(TextureOps, Q8W8V8U8AllSigned) {
  // bytes (0x80, 0x7f, 0xc0, 0x40) = (-128, 127, -64, 64): nv2x Round(s * 255 / 128):
  // -255, 253.01 -> 253, -127.5 -> -127, 127.5 -> 128
  ShaderInputs in = Frame(1, 1);
  in.stages[0] = Texture2D(1, 1, {0x80, 0x7f, 0xc0, 0x40}, Filter::kNearest, Wrap::kWrap,
                           TexelFormat::kQ8W8V8U8);
  Program p = MakeProgram(11, {Ins(Opcode::kTex, DT(0), {}), Ins(Opcode::kMov, DR(0), {T(0)})});
  EXPECT_EQ(RunPixel(p, Prof("nv2x"), in), (std::array<double, 4>{-255, 253, -127, 128}));
}

// D3DTTFF_PROJECTED (docs/hardware.md 5.1): `tex` divides the first COUNT-1 coordinates by
// coordinate COUNT before sampling. A 4x4 texture whose texel (col, row) has red 40 col + 10 row,
// nearest and wrapping: the sampled texel is (floor(4 u) mod 4, floor(4 v) mod 4), and under
// nv2x (D = 255) r0.r holds the red byte as its count.
TEST(TextureOps, TexProjected_DividesByTheLastCoordinate) {
  std::vector<uint8_t> texels;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col)
      texels.insert(texels.end(), {static_cast<uint8_t>(40 * col + 10 * row), 0, 0, 255});
  ShaderInputs in = Frame(1, 1);
  in.stages[0] = Texture2D(4, 4, texels);
  const Program tex =
      MakeProgram(11, {Ins(Opcode::kTex, DT(0), {}), Ins(Opcode::kMov, DR(0), {T(0)})});
  // Not projected: (0.5, 0.25) -> texel (2, 1) -> 90.
  in.pixels.texcoord[0] = {glm::vec4(0.5f, 0.25f, 0.0f, 2.0f)};
  EXPECT_EQ(RunPixel(tex, Prof("nv2x"), in)[0], 90);
  // COUNT4: (0.5 / 2, 0.25 / 2) = (0.25, 0.125) -> texel (1, 0) -> 40.
  in.stages[0].projected = 4;
  EXPECT_EQ(RunPixel(tex, Prof("nv2x"), in)[0], 40);
  // COUNT3: divided by z = 0.5: (0.375, 0.625) -> (0.75, 1.25) -> texel (3, 5 mod 4 = 1) -> 130.
  in.stages[0].projected = 3;
  in.pixels.texcoord[0] = {glm::vec4(0.375f, 0.625f, 0.5f, 7.0f)};
  EXPECT_EQ(RunPixel(tex, Prof("nv2x"), in)[0], 130);
  // COUNT2: u / v = 0.375 / 0.625 = 0.6, the 2nd coordinate is 0 -> texel (2, 0) -> 80.
  in.stages[0].projected = 2;
  EXPECT_EQ(RunPixel(tex, Prof("nv2x"), in)[0], 80);
  // A zero divisor gives 1.0 for each divided coordinate (as _dw does): (1, 1) -> texel (0, 0).
  in.stages[0].projected = 4;
  in.pixels.texcoord[0] = {glm::vec4(0.3f, 0.6f, 0.0f, 0.0f)};
  EXPECT_EQ(RunPixel(tex, Prof("nv2x"), in)[0], 0);
  // ps.1.4 ignores the flag: texld samples (0.3, 0.6) -> texel (1, 2) -> 60.
  const Program texld = MakeProgram(14, {Ins(Opcode::kTexld, DR(0), {T(0)})});
  EXPECT_FLOAT_EQ(static_cast<float>(RunPixel(texld, Prof("float"), in)[0]), 60.0f / 255.0f);
}

}  // namespace
}  // namespace ps1x
