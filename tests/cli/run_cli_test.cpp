// End-to-end `ps1x run`: tiny shaders written here, run through the built binary, and
// the -o image, --json summary and --trace checked against values derived by hand in each test
// from the contract (docs/arithmetic.md "Inputs", the 8-bit target rule in README "ps1x run").
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "image/image_io.h"

namespace ps1x {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Result {
  int rc = -1;
  std::string out, err;
};

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string Slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

class RunCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_dir = fs::temp_directory_path() /
            (std::string("ps1x_run_test_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(m_dir);
    fs::create_directories(m_dir);
  }
  void TearDown() override { fs::remove_all(m_dir); }

  std::string Shader(const std::string& name, const std::string& text) {
    fs::path p = m_dir / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string Path(const std::string& name) const { return (m_dir / name).string(); }

  Result Run(const std::vector<std::string>& args) const { return Command("run", args); }
  Result Command(const std::string& command, const std::vector<std::string>& args) const {
    std::string cmd = Quote(PS1X_BINARY) + " " + command;
    for (const std::string& a : args) cmd += " " + Quote(a);
    fs::path out = m_dir / "stdout.txt", err = m_dir / "stderr.txt";
    cmd += " >" + Quote(out.string()) + " 2>" + Quote(err.string());
    int status = std::system(cmd.c_str());
    Result r;
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Slurp(out);
    r.err = Slurp(err);
    return r;
  }

  // Every pixel of an 8-bit image as bytes (ReadImage gives byte / 255).
  std::vector<std::array<int, 4>> Bytes(const std::string& path) const {
    std::string reason;
    auto img = ReadImage(path, &reason);
    EXPECT_TRUE(img.has_value()) << reason;
    std::vector<std::array<int, 4>> px;
    if (!img) return px;
    EXPECT_EQ(img->channels, 4);
    for (size_t i = 0; i + 3 < img->pixels.size(); i += 4) {
      std::array<int, 4> b{};
      for (size_t c = 0; c < 4; ++c)
        b[c] = static_cast<int>(std::lround(img->pixels[i + c] * 255.0f));
      px.push_back(b);
    }
    return px;
  }

  fs::path m_dir;
};

using Px = std::array<int, 4>;

// nv2x (1/255 grid): c0 = (0.5, 0.25, 1, 0) -> counts Round(c * 255) with ties up:
// 127.5 -> 128, 63.75 -> 64, 255, 0. mov keeps them; on a 1/255 grid the 8-bit target byte is
// the count itself.
TEST_F(RunCli, MovConst_Nv2x_PngJsonAndTrace) {
  std::string shader = Shader("mov.psh", "ps.1.1\nmov r0, c0\n");
  std::string png = Path("out.png");
  Result r = Run({shader, "--const", "c0=0.5,0.25,1,0", "--size", "4x2", "-o", png, "--json",
                  "--trace", "3,1"});
  ASSERT_EQ(r.rc, 0) << r.err;
  auto px = Bytes(png);
  ASSERT_EQ(px.size(), 8u);
  for (const Px& p : px) EXPECT_EQ(p, (Px{128, 64, 255, 0}));

  json j = json::parse(r.out);
  EXPECT_EQ(j["profile"], "nv2x");
  EXPECT_EQ(j["engine"], "reference");
  EXPECT_EQ(j["width"], 4);
  EXPECT_EQ(j["height"], 2);
  EXPECT_EQ(j["stages_run"], 1);
  ASSERT_EQ(j["stages"].size(), 1u);
  EXPECT_EQ(j["stages"][0]["clipped_total"], 0);
  EXPECT_EQ(j["totals"]["clipped_total"], 0);
  EXPECT_EQ(j["totals"]["saturated_total"], 0);
  EXPECT_EQ(j["output"], png);

  const json& t = j["trace"];
  EXPECT_EQ(t["x"], 3);
  EXPECT_EQ(t["y"], 1);
  ASSERT_EQ(t["stages"].size(), 1u);
  const json& ins = t["stages"][0]["instructions"][0];
  EXPECT_EQ(ins["counts"], json::array({128, 64, 255, 0}));
  EXPECT_NEAR(ins["real"][0].get<double>(), 128.0 / 255.0, 1e-12);
  EXPECT_EQ(ins["written"], "rgba");
  EXPECT_EQ(ins["clipped"], "");
  EXPECT_EQ(ins["sources"][0]["counts"], json::array({128, 64, 255, 0}));
  EXPECT_EQ(t["final"]["counts"], json::array({128, 64, 255, 0}));
  EXPECT_EQ(t["final"]["8bit"], json::array({128, 64, 255, 0}));
}

// The same constant on d3d8-min (1/256 grid): counts 128, 64, 256, 0; the target byte is
// floor(k/256 * 255 + 0.5): 127.5 -> 128 (tie up), 63.75 -> 64, 255 -> 255, 0.
TEST_F(RunCli, MovConst_D3d8Min_EightBitRuleOnA256Grid) {
  std::string shader = Shader("mov.psh", "ps.1.1\nmov r0, c0\n");
  std::string png = Path("out.png"), exr = Path("out.exr");
  Result r = Run({shader, "--profile", "d3d8-min", "--const", "c0=0.5,0.25,1,0.004", "--size",
                  "2x2", "-o", png});
  ASSERT_EQ(r.rc, 0) << r.err;
  // alpha 0.004 * 256 = 1.024 -> count 1 -> 1/256 * 255 = 0.996 -> byte 1.
  for (const Px& p : Bytes(png)) EXPECT_EQ(p, (Px{128, 64, 255, 1}));

  // EXR holds the exact register values: count / 256.
  r = Run({shader, "--profile", "d3d8-min", "--const", "c0=0.5,0.25,1,0.004", "--size", "2x2", "-o",
           exr});
  ASSERT_EQ(r.rc, 0) << r.err;
  std::string reason;
  auto img = ReadImage(exr, &reason);
  ASSERT_TRUE(img.has_value()) << reason;
  ASSERT_EQ(img->channels, 4);
  const float expect[4] = {0.5f, 0.25f, 1.0f, 1.0f / 256.0f};
  for (size_t c = 0; c < 4; ++c) EXPECT_EQ(img->pixels[c], expect[c]) << c;
}

// ps.1.4 defaults to r200 (1/4096 grid): 0.5 -> 2048 counts -> byte floor(2048/4096*255 + 0.5)
// = 128; 1/3 -> Round(1365.33) = 1365 -> 1365/4096*255 = 84.98 -> 85.
TEST_F(RunCli, MovConst_R200Default) {
  std::string shader = Shader("mov14.psh", "ps.1.4\nmov r0, c0\n");
  std::string png = Path("out.png");
  Result r = Run({shader, "--const", "c0=0.5,0.3333333,0,1", "--size", "1x1", "-o", png, "--json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["profile"], "r200");
  auto px = Bytes(png);
  ASSERT_EQ(px.size(), 1u);
  EXPECT_EQ(px[0], (Px{128, 85, 0, 255}));
}

// def sets c0; --const overrides it (ShaderInputs::constant_set).
TEST_F(RunCli, ConstOverridesDef) {
  std::string shader = Shader("def.psh", "ps.1.1\ndef c0, 1, 0, 0, 1\nmov r0, c0\n");
  std::string png = Path("out.png");
  Result r = Run({shader, "--size", "1x1", "-o", png});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(Bytes(png).at(0), (Px{255, 0, 0, 255}));
  r = Run({shader, "--size", "1x1", "-o", png, "--const", "c0=0,1,0,1"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(Bytes(png).at(0), (Px{0, 255, 0, 255}));
}

// Default v0 is (1,1,1,1); unset constants are 0.
TEST_F(RunCli, Defaults_ColorOneConstantZero) {
  std::string shader = Shader("v0.psh", "ps.1.1\nadd r0, v0, c3\n");
  std::string png = Path("out.png");
  Result r = Run({shader, "--size", "2x1", "-o", png});
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const Px& p : Bytes(png)) EXPECT_EQ(p, (Px{255, 255, 255, 255}));
}

// v0 = (0,0,0,1) + u*(1,0,0,0) + v*(0,1,0,0) at 4x4: u = (x+0.5)/4, quantized to 8 bits as
// floor(u*255 + 0.5): x = 0..3 -> 31.875, 95.625, 159.375, 223.125 -> 32, 96, 159, 223.
TEST_F(RunCli, AffineColor_Gradient) {
  std::string shader = Shader("v0.psh", "ps.1.1\nmov r0, v0\n");
  std::string png = Path("out.png");
  Result r = Run({shader, "--size", "4x4", "--color", "v0=0,0,0,1:1,0,0,0:0,1,0,0", "-o", png});
  ASSERT_EQ(r.rc, 0) << r.err;
  auto px = Bytes(png);
  ASSERT_EQ(px.size(), 16u);
  const int level[4] = {32, 96, 159, 223};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      EXPECT_EQ(px[static_cast<size_t>(y * 4 + x)], (Px{level[x], level[y], 0, 255}))
          << x << "," << y;
}

// texcoord t0 stores TC(0) clamped to [0,1] with w = 1, quantized on write (1/255, ties up):
// origin (0.25, 1.5, -1, 0) + u*(0.5,0,0,0) at 2x1: u = 0.25 and 0.75 -> r = 0.375, 0.625 ->
// 95.625 -> 96 and 159.375 -> 159; g clamps to 1 -> 255; b clamps to 0; w = 1 -> 255.
TEST_F(RunCli, AffineTexcoord_ThroughTexcoordInstruction) {
  std::string shader = Shader("tc.psh", "ps.1.1\ntexcoord t0\nmov r0, t0\n");
  std::string png = Path("out.png");
  Result r = Run({shader, "--size", "2x1", "--texcoord", "t0=0.25,1.5,-1,0:0.5:0", "-o", png});
  ASSERT_EQ(r.rc, 0) << r.err;
  auto px = Bytes(png);
  ASSERT_EQ(px.size(), 2u);
  EXPECT_EQ(px[0], (Px{96, 255, 0, 255}));
  EXPECT_EQ(px[1], (Px{159, 255, 0, 255}));
}

// tex t0 from the ramp, nearest: pixel x of W samples texel floor((x+0.5)/W * 256). At 8x8 that
// is 32x + 16; the ramp texel (x, y) is (x, y, 0, 255), which on 1/255 is the count itself.
TEST_F(RunCli, RampTexture_NearestSampling) {
  std::string shader = Shader("tex.psh", "ps.1.1\ntex t0\nmov r0, t0\n");
  std::string png = Path("out.png");
  Result r = Run({shader, "--size", "8x8", "--texture", "0=ramp", "-o", png, "--json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  auto px = Bytes(png);
  ASSERT_EQ(px.size(), 64u);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      EXPECT_EQ(px[static_cast<size_t>(y * 8 + x)], (Px{32 * x + 16, 32 * y + 16, 0, 255}))
          << x << "," << y;
  EXPECT_EQ(json::parse(r.out)["stages_run"], 2);
}

// ps.1.4 texld r1, t2 reads t2's coordinates: the trace row is labelled t2 and holds the pixel
// centre of pixel (0,0) on 2x1, ((0 + 0.5) / 2, (0 + 0.5) / 1, 0, 1); a dependent read of r#
// reads no t# and has no such row.
TEST_F(RunCli, Trace14_CoordinatesRowNamesTheTRead) {
  std::string shader = Shader("t2.psh", "ps.1.4\ntexld r1, t2\nphase\ntexld r2, r1\nmov r0, r2\n");
  Result r = Run({shader, "--size", "2x1", "--json", "--trace", "0,0"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json j = json::parse(r.out);
  const json& first = j["trace"]["stages"][0]["instructions"][0]["address"][0];
  EXPECT_EQ(first["name"], "tc t2");
  EXPECT_EQ(first["value"], json::array({0.25, 0.5, 0, 1}));
  for (const json& a : j["trace"]["stages"][1]["instructions"][0]["address"])
    EXPECT_EQ(a["name"].get<std::string>().rfind("tc", 0), std::string::npos) << a;
}

// The fused engine runs both planned stages (tex, mov) in one pass: the summary says so rather
// than "0 of 2 stages run".
TEST_F(RunCli, FusedEngine_SaysOnePassRan) {
  std::string shader = Shader("tex.psh", "ps.1.1\ntex t0\nmov r0, t0\n");
  Result r = Run({shader, "--size", "2x2", "--engine", "fused", "--json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["fused_pass"], true);
  EXPECT_EQ(j["stages_planned"], 2);
  r = Run({shader, "--size", "2x2", "--engine", "fused"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("one fused pass of 2 stages"), std::string::npos) << r.out;
  r = Run({shader, "--size", "2x2", "--json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["fused_pass"], false);
}

// A PNG written by -o, read back as a texture through ReadTexture, samples the same bytes
// (1x1 texture: every coordinate lands on texel 0); an EXR (float pixels) is refused.
TEST_F(RunCli, FileTexture_RoundTripAndFloatRejected) {
  std::string mov = Shader("mov.psh", "ps.1.1\nmov r0, c0\n");
  std::string tex = Shader("tex.psh", "ps.1.1\ntex t0\nmov r0, t0\n");
  std::string png = Path("in.png"), exr = Path("in.exr"), out = Path("out.png");
  ASSERT_EQ(Run({mov, "--const", "c0=0.2,0.4,0.6,0.8", "--size", "1x1", "-o", png}).rc, 0);
  Result r = Run({tex, "--size", "2x2", "--texture", "0=" + png, "-o", out});
  ASSERT_EQ(r.rc, 0) << r.err;
  // 0.2*255 = 51, 0.4*255 = 102, 0.6*255 = 153, 0.8*255 = 204 (exact on 1/255).
  for (const Px& p : Bytes(out)) EXPECT_EQ(p, (Px{51, 102, 153, 204}));

  ASSERT_EQ(Run({mov, "--const", "c0=0.2,0.4,0.6,0.8", "--size", "1x1", "-o", exr}).rc, 0);
  fs::remove(out);
  r = Run({tex, "--size", "2x2", "--texture", "0=" + exr, "-o", out});
  EXPECT_EQ(r.rc, 2);
  EXPECT_EQ(r.err.rfind("ps1x: error: --texture:", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// On 1/255, c0 = (0.5, 0.25, 0, 1) -> counts (128, 64, 0, 255); c0 + c0 = (256, 128, 0, 510):
// red and alpha exceed range_max 255 and clip in every pixel. With _sat they are clamped to 255
// by _sat first (before the range clamp), so they count as saturated instead.
TEST_F(RunCli, ClipAndSaturateCounts) {
  std::string add = Shader("add.psh", "ps.1.1\nadd r0, c0, c0\n");
  Result r = Run({add, "--const", "c0=0.5,0.25,0,1", "--size", "3x2", "--json", "--trace", "0,0"});
  ASSERT_EQ(r.rc, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["stages"][0]["clipped"], json::array({6, 0, 0, 6}));
  EXPECT_EQ(j["totals"]["clipped_total"], 12);
  EXPECT_EQ(j["totals"]["saturated_total"], 0);
  const json& ins = j["trace"]["stages"][0]["instructions"][0];
  EXPECT_EQ(ins["clipped"], "ra");
  EXPECT_EQ(ins["saturated"], "");
  EXPECT_EQ(ins["counts"], json::array({255, 128, 0, 255}));
  EXPECT_EQ(ins["exact_counts"], json::array({256, 128, 0, 510}));

  std::string sat = Shader("sat.psh", "ps.1.1\nadd_sat r0, c0, c0\n");
  r = Run({sat, "--const", "c0=0.5,0.25,0,1", "--size", "3x2", "--json", "--trace", "2,1"});
  ASSERT_EQ(r.rc, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_EQ(j["totals"]["clipped_total"], 0);
  EXPECT_EQ(j["stages"][0]["saturated"], json::array({6, 0, 0, 6}));
  EXPECT_EQ(j["trace"]["stages"][0]["instructions"][0]["saturated"], "ra");
  EXPECT_EQ(j["trace"]["final"]["8bit"], json::array({255, 128, 0, 255}));
}

TEST_F(RunCli, TraceText_ShowsStagesAndFinal) {
  std::string shader = Shader("mov.psh", "ps.1.1\nmov r0, c0\n");
  Result r = Run({shader, "--const", "c0=0.5,0.25,1,0", "--size", "4x2", "--trace", "0,0"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("stage 0: mov r0, c0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final r0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8-bit target"), std::string::npos) << r.out;
}

// Errors: one line "ps1x: error: ...", exit 2, and no output file.
TEST_F(RunCli, BadFlag_OneLineExit2NoOutput) {
  std::string shader = Shader("mov.psh", "ps.1.1\nmov r0, c0\n");
  std::string png = Path("out.png");
  const std::vector<std::vector<std::string>> cases = {
      {"--const", "c9=1"},
      {"--size", "0x4"},
      {"--texture", "0=" + Path("missing.png")},
      {"--trace", "4,0", "--size", "4x4"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args{shader, "-o", png};
    args.insert(args.end(), c.begin(), c.end());
    Result r = Run(args);
    EXPECT_EQ(r.rc, 2) << c[0] << " " << r.err;
    EXPECT_EQ(r.err.rfind("ps1x: error: " + c[0] + ":", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(png)) << c[0];
  }
  Result r = Run({shader, "--const", "c9=1"});
  EXPECT_EQ(r.err, "ps1x: error: --const: expected cN=r,g,b,a with N in 0..7, found 'c9=1'\n");
}

// The GL engines through the CLI: the same hand-derived bytes as the reference
// (MovConst_Nv2x_PngJsonAndTrace: 0.5 -> 128, 0.25 -> 64 on the 1/255 grid), and a bad
// backend name is a usage error that writes nothing.
TEST_F(RunCli, GlEngines_SameBytesAsTheHandDerivation) {
  std::string shader = Shader("mov.psh", "ps.1.1\nmov r0, c0\n");
  for (const char* engine : {"multipass", "fused"}) {
    std::string png = Path(std::string(engine) + ".png");
    Result r =
        Run({shader, "--engine", engine, "--const", "c0=0.5,0.25,1,0", "--size", "5x3", "-o", png});
    ASSERT_EQ(r.rc, 0) << engine << ": " << r.err;
    auto px = Bytes(png);
    ASSERT_EQ(px.size(), 15u);
    for (const Px& p : px) EXPECT_EQ(p, (Px{128, 64, 255, 0})) << engine;
  }
  std::string png = Path("bad.png");
  Result r = Run({shader, "--engine", "multipass", "--backend", "vulkan", "-o", png});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_FALSE(fs::exists(png));
}

TEST_F(RunCli, InvalidShader_DiagnosticsExit1) {
  // ps.1.1 has r0..r1 only.
  std::string shader = Shader("bad.psh", "ps.1.1\nmov r2, c0\nmov r0, c0\n");
  std::string png = Path("out.png");
  Result r = Run({shader, "-o", png});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("bad.psh:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("error["), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(png));
}

TEST_F(RunCli, MissingShader_Exit2) {
  Result r = Run({Path("nope.psh")});
  EXPECT_EQ(r.rc, 2);
  EXPECT_EQ(r.err.rfind("ps1x: error:", 0), 0u) << r.err;
}

TEST_F(RunCli, Dump_WritesManifestAndRefusesExistingDir) {
  std::string shader = Shader("tex.psh", "ps.1.1\ntex t0\nmov r0, t0\n");
  std::string dir = Path("dump");
  Result r = Run({shader, "--size", "4x4", "--texture", "0=checker:64", "--dump", dir});
  ASSERT_EQ(r.rc, 0) << r.err;
  json m = json::parse(Slurp(fs::path(dir) / "manifest.json"));
  ASSERT_EQ(m["stages"].size(), 2u);
  EXPECT_EQ(m["stages"][0]["registers"][0]["register"], "t0");
  EXPECT_TRUE(fs::exists(fs::path(dir) / m["stages"][0]["registers"][0]["exr"].get<std::string>()));
  r = Run({shader, "--size", "4x4", "--dump", dir, "--texture", "0=ramp"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  r = Run({shader, "--size", "4x4", "--dump", dir, "--force", "--texture", "0=ramp"});
  EXPECT_EQ(r.rc, 0) << r.err;
}

// The README's first command dumps into out/figure12 on a fresh clone: the folders above a new
// --dump folder are made as `mkdir -p` would, for run and render alike (render also makes the
// folders above -o).
TEST_F(RunCli, Dump_MakesTheFoldersAboveIt) {
  std::string shader = Shader("tex.psh", "ps.1.1\ntex t0\nmov r0, t0\n");
  std::string dir = Path("a/b/dump");
  Result r = Run({shader, "--size", "4x4", "--texture", "0=checker:64", "--dump", dir, "-o",
                  Path("final.png")});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::exists(fs::path(dir) / "manifest.json"));
  EXPECT_TRUE(fs::exists(Path("final.png")));
  std::string scene = Path("one.json");
  std::ofstream(scene) << R"({"size": [16, 16], "lights": [{"direction": [0.4, 0.5, 1]}],
    "objects": [{"name": "s", "type": "sphere", "segments": 8, "rings": 4,
                 "material": {"n": 16}}]})";
  r = Command("render", {scene, "--dump", Path("e/f/dump"), "-o", Path("e/f/frame.png")});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::exists(fs::path(Path("e/f/dump")) / "render.json"));
  EXPECT_TRUE(fs::exists(Path("e/f/frame.png")));
}

// `ps1x render --dump`: each object's stage images cover its bounding rectangle, which its
// manifest places in the frame; the JSON summary reports the same rectangle and the time split.
TEST_F(RunCli, RenderDump_ObjectImagesCoverTheirFrameRect) {
  std::string scene = Path("two.json");
  std::ofstream(scene) << R"({"size": [40, 24], "lights": [{"direction": [0.4, 0.5, 1]}],
    "objects": [
      {"name": "left", "type": "sphere", "center": [-1.2, 0, 0], "segments": 16, "rings": 8,
       "material": {"n": 16}},
      {"name": "right", "type": "sphere", "center": [1.2, 0, 0], "segments": 16, "rings": 8,
       "material": {"n": 32}}]})";
  std::string dir = Path("dump");
  Result r = Command("render", {scene, "--engine", "multipass", "--dump", dir, "--json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  json summary = json::parse(r.out);
  ASSERT_EQ(summary["objects"].size(), 2u);
  for (const char* key : {"build", "inputs", "upload", "draw", "readback"})
    EXPECT_TRUE(summary["phases_milliseconds"].contains(key)) << key;
  EXPECT_TRUE(summary.contains("total_milliseconds"));
  int left_right_edge = -1;
  for (const auto& o : summary["objects"]) {
    std::string folder =
        fmt::format("{:02d}_{}", o["index"].get<int>(), o["name"].get<std::string>());
    json m = json::parse(Slurp(fs::path(dir) / folder / "manifest.json"));
    const auto rect = m["frame_rect"].get<std::vector<int>>();
    ASSERT_EQ(rect.size(), 4u);
    EXPECT_EQ(o["rect"].get<std::vector<int>>(), rect);
    EXPECT_EQ(m["frame_size"], json::array({40, 24}));
    // Inside the frame and smaller than it (two spheres side by side, neither spans it).
    EXPECT_GE(rect[0], 0);
    EXPECT_GE(rect[1], 0);
    EXPECT_LE(rect[0] + rect[2], 40);
    EXPECT_LE(rect[1] + rect[3], 24);
    EXPECT_LT(rect[2], 40);
    // The object owns at least its covered pixels, and they fit in the rectangle.
    EXPECT_LE(o["covered_pixels"].get<int64_t>(), int64_t{rect[2]} * rect[3]);
    if (o["name"] == "left") left_right_edge = rect[0] + rect[2];
    if (o["name"] == "right") {
      EXPECT_LE(left_right_edge, rect[0]);  // they do not overlap
    }
    std::string reason;
    auto img = ReadImage((fs::path(dir) / folder / "final_r0.exr").string(), &reason);
    ASSERT_TRUE(img) << reason;
    EXPECT_EQ(img->width, rect[2]);
    EXPECT_EQ(img->height, rect[3]);
  }
}

// `ps1x run --engine multipass|fused --dump DIR` on every fixture shader,
// on OSMesa and on EGL surfaceless (one test per backend). Every stage stays comparable with the
// reference's own dump: the same stages, registers, per-channel min/max and clip/saturate counts
// (multipass), and the same final 8-bit image bytes (both GL engines), with all four stages bound
// to ramps. One instance per backend, so that CTest runs them side by side.
class RunCliBackend : public RunCli, public ::testing::WithParamInterface<const char*> {};

TEST_P(RunCliBackend, EveryFixture_DumpOnBothGlEngines_MatchesTheReference) {
  const std::string backend = GetParam();
  const fs::path root = fs::path(std::getenv("PS1X_SOURCE_DIR")) / "fixtures" / "shaders";
  std::vector<fs::path> shaders;
  for (const auto& dir : {root, root / "generated"})
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".psh") shaders.push_back(e.path());
  std::sort(shaders.begin(), shaders.end());
  ASSERT_GT(shaders.size(), 30u);
  const std::vector<std::string> common = {"--size",    "11x7",   "--texture", "0=ramp",
                                           "--texture", "1=ramp", "--texture", "2=checker:3",
                                           "--texture", "3=ramp"};
  // What a stage of a manifest says, without its times and file names.
  auto stages = [](const json& m) {
    json out = json::array();
    for (const json& st : m["stages"]) {
      json regs = json::array();
      for (const json& r : st["registers"])
        regs.push_back({r["register"], r.value("min", json()), r.value("max", json())});
      out.push_back({st.value("stage", -1), st.value("text", json()), regs,
                     st.value("clipped", json()), st.value("saturated", json())});
    }
    return out;
  };
  int runs = 0;
  for (const fs::path& shader : shaders) {
    SCOPED_TRACE(shader.filename().string());
    std::vector<std::string> args = {shader.string()};
    args.insert(args.end(), common.begin(), common.end());
    const std::string ref_dir = Path("ref_" + shader.stem().string());
    auto with = [&](std::vector<std::string> extra) {
      std::vector<std::string> a = args;
      a.insert(a.end(), extra.begin(), extra.end());
      return a;
    };
    Result ref = Run(with({"--dump", ref_dir, "-o", ref_dir + ".png"}));
    ASSERT_EQ(ref.rc, 0) << ref.err;
    const json ref_manifest = json::parse(Slurp(fs::path(ref_dir) / "manifest.json"));
    const std::string ref_png = Slurp(ref_dir + ".png");
    for (const char* engine : {"multipass", "fused"}) {
      const std::string dir =
          Path(fmt::format("{}_{}_{}", shader.stem().string(), engine, backend));
      Result r =
          Run(with({"--engine", engine, "--backend", backend, "--dump", dir, "-o", dir + ".png"}));
      ASSERT_EQ(r.rc, 0) << engine << " on " << backend << ": " << r.err;
      ++runs;
      const json m = json::parse(Slurp(fs::path(dir) / "manifest.json"));
      EXPECT_TRUE(fs::exists(fs::path(dir) / "contact_sheet.png")) << dir;
      EXPECT_EQ(Slurp(dir + ".png"), ref_png) << engine << " on " << backend;
      if (std::string(engine) == "multipass")
        EXPECT_EQ(stages(m), stages(ref_manifest)) << engine << " on " << backend;
      else
        EXPECT_TRUE(fs::exists(fs::path(dir) / "fused.frag")) << dir;
      EXPECT_EQ(m["final"]["min"], ref_manifest["final"]["min"]) << engine << " on " << backend;
      EXPECT_EQ(m["final"]["max"], ref_manifest["final"]["max"]) << engine << " on " << backend;
    }
  }
  EXPECT_EQ(runs, static_cast<int>(shaders.size()) * 2);
}
INSTANTIATE_TEST_SUITE_P(Backends, RunCliBackend, ::testing::Values("osmesa", "egl"),
                         [](const auto& p) { return std::string(p.param); });

}  // namespace
}  // namespace ps1x
