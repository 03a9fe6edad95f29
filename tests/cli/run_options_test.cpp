// The `ps1x run` input contract: flags -> ShaderInputs. Expected values come from the
// contract text (u = (x+0.5)/W, ORIGIN + u*DU + v*DV, defaults) worked out by hand here.
#include "run/run_options.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace ps1x::run {
namespace {

// Parses argv-like words through the real CLI11 registration, then ParseRunFlags.
std::string ParseWords(std::vector<std::string> words, RunOptions* out) {
  CLI::App app{"test"};
  RunFlags flags;
  AddRunFlags(&app, &flags);
  words.insert(words.begin(), "shader.psh");
  std::vector<const char*> argv{"run"};
  for (const std::string& w : words) argv.push_back(w.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  return ParseRunFlags(flags, out);
}

TEST(RunOptions, Defaults_MatchTheContract) {
  RunOptions o;
  ASSERT_EQ(ParseWords({}, &o), "");
  EXPECT_EQ(o.shader, "shader.psh");
  EXPECT_EQ(o.width, 256);
  EXPECT_EQ(o.height, 256);
  EXPECT_EQ(o.engine, Engine::kReference);
  EXPECT_EQ(o.backend, Backend::kOsMesa);
  EXPECT_FALSE(o.trace.has_value());
  for (int i = 0; i < kMaxConstants; ++i) {
    EXPECT_FALSE(o.inputs.constant_set[static_cast<size_t>(i)]);
    EXPECT_EQ(o.inputs.constants[static_cast<size_t>(i)], glm::vec4(0, 0, 0, 0));
  }
  for (const StageBinding& s : o.inputs.stages) EXPECT_FALSE(s.bound);

  // Size 4x2: pixel (x, y) has u = (x+0.5)/4, v = (y+0.5)/2; tN = (u, v, 0, 1), vN = 1.
  RunOptions small;
  ASSERT_EQ(ParseWords({"--size", "4x2"}, &small), "");
  FillPixelInputs(small, 0x3, 0x3f, &small.inputs.pixels);
  const PixelInputs& p = small.inputs.pixels;
  ASSERT_EQ(p.texcoord[5].size(), 8u);
  EXPECT_EQ(p.texcoord[5][1 * 4 + 3], glm::vec4(0.875f, 0.75f, 0, 1));  // x=3, y=1
  EXPECT_EQ(p.texcoord[0][0], glm::vec4(0.125f, 0.25f, 0, 1));
  EXPECT_EQ(p.color[1][7], glm::vec4(1, 1, 1, 1));
}

TEST(RunOptions, FillPixelInputs_OnlySelectedPlanes) {
  RunOptions o;
  ASSERT_EQ(ParseWords({"--size", "3x3"}, &o), "");
  FillPixelInputs(o, 0x2, 0x4, &o.inputs.pixels);
  EXPECT_TRUE(o.inputs.pixels.color[0].empty());
  EXPECT_EQ(o.inputs.pixels.color[1].size(), 9u);
  EXPECT_TRUE(o.inputs.pixels.texcoord[0].empty());
  EXPECT_EQ(o.inputs.pixels.texcoord[2].size(), 9u);
}

TEST(RunOptions, AffineInputs_OriginPlusUDuPlusVDv) {
  RunOptions o;
  // v0 = (0,0,0,1) + u*(1,0,0,0) + v*(0,1,0,0); t1 = (0.5,0.5) with w defaulting to 1.
  ASSERT_EQ(ParseWords({"--size", "2x4", "--color", "v0=0,0,0,1:1:0,1", "--texcoord", "t1=0.5,0.5",
                        "--color", "v1=1,0,0"},
                       &o),
            "");
  FillPixelInputs(o, 0x3, 0x3, &o.inputs.pixels);
  const PixelInputs& p = o.inputs.pixels;
  // Pixel (1, 2): u = 0.75, v = 0.625.
  EXPECT_EQ(p.color[0][2 * 2 + 1], glm::vec4(0.75f, 0.625f, 0, 1));
  EXPECT_EQ(p.color[1][0], glm::vec4(1, 0, 0, 1));  // missing alpha of an ORIGIN is 1
  EXPECT_EQ(p.texcoord[1][5], glm::vec4(0.5f, 0.5f, 0, 1));
  EXPECT_EQ(p.texcoord[0][5], glm::vec4(0.75f, 0.625f, 0, 1));  // t0 kept its default
}

TEST(RunOptions, Constants_SetAndMarkOverride) {
  RunOptions o;
  ASSERT_EQ(ParseWords({"--const", "c0=0.5,0.25,1,0", "--const", "c7=-2,0,0,3"}, &o), "");
  EXPECT_TRUE(o.inputs.constant_set[0]);
  EXPECT_TRUE(o.inputs.constant_set[7]);
  EXPECT_FALSE(o.inputs.constant_set[3]);
  EXPECT_EQ(o.inputs.constants[0], glm::vec4(0.5f, 0.25f, 1, 0));
  EXPECT_EQ(o.inputs.constants[7], glm::vec4(-2, 0, 0, 3));  // clamping is the profile's job
}

TEST(RunOptions, Projected_StageAndCount) {
  RunOptions o;
  ASSERT_EQ(ParseWords({"--projected", "0", "--projected", "2=3"}, &o), "");
  EXPECT_EQ(o.inputs.stages[0].projected, 4);  // D3DTTFF_COUNT4 unless given: divide by q
  EXPECT_EQ(o.inputs.stages[1].projected, 0);
  EXPECT_EQ(o.inputs.stages[2].projected, 3);
}

TEST(RunOptions, Stages_TextureSamplerFormatBumpenv) {
  RunOptions o;
  ASSERT_EQ(
      ParseWords({"--texture", "0=ramp", "--texture", "2=solid:1,0,0.5,1", "--sampler",
                  "0=linear,clamp", "--sampler", "2=clamp", "--texture", "3=checker:8", "--format",
                  "3=v8u8", "--bumpenv", "1=1,0,0,1", "--bumpenv", "3=0.5,-0.5,0.25,2,4,-1"},
                 &o),
      "");
  const auto& s = o.inputs.stages;
  EXPECT_TRUE(s[0].bound);
  EXPECT_EQ(s[0].texture.width, 256);
  EXPECT_EQ(s[0].sampler.filter, Filter::kLinear);
  EXPECT_EQ(s[0].sampler.wrap, Wrap::kClamp);
  EXPECT_FALSE(s[1].bound);  // a bump matrix alone binds nothing
  EXPECT_EQ(s[1].bumpenv.m00, 1.0f);
  EXPECT_EQ(s[1].bumpenv.lscale, 1.0f);  // defaults when only the matrix is given
  EXPECT_EQ(s[1].bumpenv.loffset, 0.0f);
  EXPECT_TRUE(s[2].bound);
  EXPECT_EQ(s[2].texture.width, 1);
  EXPECT_EQ(s[2].texture.texels, (std::vector<uint8_t>{255, 0, 128, 255}));  // 127.5 ties up
  EXPECT_EQ(s[2].sampler.filter, Filter::kNearest);
  EXPECT_EQ(s[2].sampler.wrap, Wrap::kClamp);
  EXPECT_EQ(s[3].texture.format, TexelFormat::kV8U8);
  EXPECT_EQ(s[3].bumpenv.m01, -0.5f);
  EXPECT_EQ(s[3].bumpenv.m10, 0.25f);
  EXPECT_EQ(s[3].bumpenv.lscale, 4.0f);
  EXPECT_EQ(s[3].bumpenv.loffset, -1.0f);
  EXPECT_FALSE(s[4].bound);
  EXPECT_FALSE(s[5].bound);
}

TEST(RunOptions, EngineBackendOutputTrace) {
  RunOptions o;
  ASSERT_EQ(ParseWords({"--engine", "fused", "--backend", "egl", "-o", "x.EXR", "--size", "10x20",
                        "--trace", "9,19", "--json"},
                       &o),
            "");
  EXPECT_EQ(o.engine, Engine::kFused);
  EXPECT_EQ(o.backend, Backend::kEgl);
  EXPECT_EQ(o.output, "x.EXR");
  ASSERT_TRUE(o.trace.has_value());
  EXPECT_EQ(o.trace->first, 9);
  EXPECT_EQ(o.trace->second, 19);
  EXPECT_TRUE(o.json);
}

struct BadCase {
  std::vector<std::string> words;
  std::string message;  // expected substring
};

class RunOptionsBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(RunOptionsBad, OneLineNamingFlagAndValue) {
  RunOptions o;
  std::string error = ParseWords(GetParam().words, &o);
  EXPECT_NE(error.find(GetParam().message), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

INSTANTIATE_TEST_SUITE_P(
    Flags, RunOptionsBad,
    ::testing::Values(
        BadCase{{"--const", "c9=1"}, "--const: expected cN=r,g,b,a with N in 0..7, found 'c9=1'"},
        BadCase{{"--const", "c1=1,2,3"}, "found 'c1=1,2,3'"},
        BadCase{{"--const", "c1=1,2,3,4,5"}, "--const: expected cN=r,g,b,a"},
        BadCase{{"--const", "c1=1,x,3,4"}, "found 'c1=1,x,3,4'"},
        BadCase{{"--const", "c1=1,nan,3,4"}, "--const:"},
        BadCase{{"--const", "r1=1,1,1,1"}, "--const:"},
        BadCase{{"--const", "c0=1,1,1,1", "--const", "c0=0,0,0,0"}, "at most once"},
        BadCase{{"--size", "0x5"}, "--size: expected WxH with W and H in 1..8192, found '0x5'"},
        BadCase{{"--size", "8193x1"}, "--size:"}, BadCase{{"--size", "64"}, "--size:"},
        BadCase{{"--size", "-4x4"}, "--size:"},
        BadCase{{"--engine", "gl"}, "--engine: expected reference, multipass or fused, found 'gl'"},
        BadCase{{"--backend", "glx"}, "--backend: expected osmesa or egl"},
        BadCase{{"--color", "v2=1,1,1,1"}, "--color: expected vN=ORIGIN[:DU:DV] with N in 0..1"},
        BadCase{{"--color", "v0=1,1,1,1:0"}, "--color:"},
        BadCase{{"--color", "v0=1,1,1,1,1"}, "--color:"}, BadCase{{"--color", "v0="}, "--color:"},
        BadCase{{"--texcoord", "t6=0,0"}, "--texcoord: expected tN=ORIGIN[:DU:DV] with N in 0..5"},
        BadCase{{"--texcoord", "t0=0,0:1:2:3"}, "--texcoord:"},
        BadCase{{"--texture", "6=ramp"},
                "--texture: expected N=FILE|solid:r,g,b,a|ramp|checker:SIZE"},
        BadCase{{"--texture", "0="}, "--texture:"},
        BadCase{{"--texture", "0=checker:0"}, "--texture: expected checker:SIZE"},
        BadCase{{"--texture", "0=solid:1,1"}, "--texture: expected solid:r,g,b,a"},
        BadCase{{"--texture", "0=/nonexistent/ps1x/tex.png"}, "/nonexistent/ps1x/tex.png"},
        BadCase{{"--texture", "0=ramp", "--texture", "0=ramp"}, "at most once"},
        BadCase{{"--format", "0=rgb8", "--texture", "0=ramp"},
                "--format: expected N=rgba8|v8u8|q8w8v8u8"},
        BadCase{{"--format", "1=v8u8"}, "--format: stage 1 has a format but no --texture"},
        BadCase{{"--sampler", "0=bilinear"}, "--sampler: expected N=nearest|linear[,wrap|clamp]"},
        BadCase{{"--sampler", "0=linear,nearest"}, "--sampler:"},
        BadCase{{"--sampler", "7=linear"}, "--sampler:"},
        BadCase{{"--bumpenv", "0=1,0,0"}, "--bumpenv: expected N=m00,m01,m10,m11[,lscale,loffset]"},
        BadCase{{"--bumpenv", "0=1,0,0,1,2"}, "--bumpenv:"},
        BadCase{{"--projected", "6"}, "--projected: expected N or N=COUNT with N in 0..5"},
        BadCase{{"--projected", "0=5"}, "--projected:"},
        BadCase{{"--projected", "0=4x"}, "--projected:"},
        BadCase{{"--projected", "1", "--projected", "1=3"}, "at most once"},
        BadCase{{"--trace", "4,4", "--size", "4x4"},
                "--trace: expected X,Y with X in 0..3 and Y in 0..3, found '4,4'"},
        BadCase{{"--trace", "1"}, "--trace:"},
        BadCase{{"-o", "out.jpg"},
                "-o: expected a file name ending in .png, .tif, .tiff or .exr"}));

}  // namespace
}  // namespace ps1x::run
