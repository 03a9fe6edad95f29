// The golden runner on cases built in a temporary folder, with the CPU reference engine.
// Expected values come from hand derivations of the ps.1.x rules (docs/hardware.md sections 4-6:
// one rounding per instruction, nearest with ties up on nv2x, range [-256, 255] counts), or from
// values the test itself planted in a reference - never from the runner's output.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "common/atomic_file.h"
#include "golden/case.h"
#include "golden/check.h"
#include "golden/references.h"
#include "golden/render.h"
#include "golden/run_args.h"

namespace ps1x::golden {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string SourceDir() {
  const char* env = std::getenv("PS1X_SOURCE_DIR");
  return env ? env : PS1X_SOURCE_DIR;
}

// pow_m8.psh (x^64 ~ max(A'x + B', 0)^8, three mul_x4 squarings) with one modifier swappable.
std::string PowShader(const char* second_squaring_modifier = "_x4") {
  return std::string(
             "ps.1.1\n"
             "def c0, 0.552707, 0.552707, 0.552707, 0.552707\n"
             "def c1, -0.478382, -0.478382, -0.478382, -0.478382\n"
             "tex t0\n"
             "mad_x4_sat r0, t0, c0, c1\n"
             "mul_x4 r0, r0, r0\n"
             "mul") +
         second_squaring_modifier +
         " r0, r0, r0\n"
         "mul_x4 r0, r0, r0\n";
}

void WriteText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

class GoldenTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    m_root = fs::temp_directory_path() / ("ps1x_golden_test_" + std::to_string(rd()));
    fs::create_directories(m_root);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(m_root, ec);
  }

  // A run case "pow" over the 256x1 ramp: pixel x reads red = x/255.
  void MakePowCase(const std::string& name, const std::string& shader_text,
                   const std::string& extra_json = "") {
    WriteText(m_root / name / "pow.psh", shader_text);
    WriteText(m_root / name / kCaseFile,
              "{\"run\": {\"shader\": \"pow.psh\", \"args\": [\"--profile\", \"nv2x\", "
              "\"--size\", \"256x1\", \"--texture\", \"0=ramp\"]}, \"engine\": \"reference\"" +
                  extra_json + "}");
  }

  GoldenCase Load(const std::string& name) {
    std::string why;
    std::optional<GoldenCase> c = LoadCase(m_root.string(), name, &why);
    EXPECT_TRUE(c) << why;
    return c ? *c : GoldenCase{};
  }

  CaseRender Render(const GoldenCase& c) {
    std::string why;
    bool input_error = false;
    std::optional<CaseRender> r =
        RenderCase(c, Engine::kReference, m_session, ParseRunArgs, &why, &input_error);
    EXPECT_TRUE(r) << why;
    return r ? *r : CaseRender{};
  }

  UpdateResult Update(const GoldenCase& c, const std::string& variant = "") {
    Provenance p;
    p.ps1x_version = "test";
    p.command = "ps1x golden update " + c.name + " --engine reference";
    p.backend = "osmesa";
    std::string why;
    std::optional<UpdateResult> u =
        UpdateReferences(c, variant, Render(c), Engine::kReference, p, &why);
    EXPECT_TRUE(u) << why;
    return u ? *u : UpdateResult{};
  }

  CaseOutcome Check(const GoldenCase& c, Engine kind = Engine::kReference) {
    CheckOptions o;
    o.artifacts_dir = (m_root / "artifacts" / c.name).string();
    return CheckCase(c, kind, m_session, ParseRunArgs, o);
  }

  fs::path m_root;
  engine::Session m_session{Backend::kOsMesa};
};

TEST_F(GoldenTest, Update_NewCase_WritesReferencesWithHandDerivedValuesAndProvenance) {
  MakePowCase("pow", PowShader());
  GoldenCase c = Load("pow");
  UpdateResult u = Update(c);
  EXPECT_TRUE(u.changed);  // `golden update` exits 1: new references must be reviewed
  const fs::path ref = m_root / "pow" / kRefDir;
  for (const char* f : {kFinalExr, kFinalPng, kProvenanceFile})
    EXPECT_TRUE(fs::exists(ref / f)) << f;
  EXPECT_TRUE(fs::exists(ref / kStagesDir / kStageIndexFile));

  // x = 240/255: c0 = round(0.552707*255) = 141, c1 = round(-0.478382*255) = -122 counts;
  // mad_x4_sat: 4 (240*141/255 - 122) = 42.82 -> 43; squarings x4: 4*43^2/255 = 29.004 -> 29,
  // 4*29^2/255 = 13.19 -> 13, 4*13^2/255 = 2.65 -> 3. x = 1: 4 (141 - 122) = 76, 4*76^2/255 =
  // 90.6 -> 91, 129.9 -> 130, 265.1 -> clamped to the range maximum 255 (= 1.0).
  std::string why;
  std::optional<FloatImage> exr = ReadImage((ref / kFinalExr).string(), &why);
  ASSERT_TRUE(exr) << why;
  ASSERT_EQ(exr->width, 256);
  ASSERT_EQ(exr->height, 1);
  ASSERT_EQ(exr->channels, 4);
  EXPECT_EQ(exr->pixels[4 * 240], 3.0f / 255.0f);
  EXPECT_EQ(exr->pixels[4 * 255], 1.0f);
  EXPECT_EQ(exr->pixels[0], 0.0f);  // 4 (0 - 122) saturates to 0
  std::optional<FloatImage> png = ReadImage((ref / kFinalPng).string(), &why);
  ASSERT_TRUE(png) << why;
  EXPECT_EQ(std::lround(png->pixels[4 * 240] * 255.0f), 3);

  std::string text;
  ASSERT_TRUE(ReadFileLimited((ref / kProvenanceFile).string(), 1 << 20, &text, &why));
  json p = json::parse(text);
  EXPECT_EQ(p["engine"], "reference");
  EXPECT_TRUE(p["backend"].is_null());  // the CPU oracle has no GL backend
  EXPECT_EQ(p["profile"], json::array({"nv2x"}));
  EXPECT_EQ(p["ps1x_version"], "test");
  EXPECT_EQ(p["shader_version"], "ps.1.1");
  EXPECT_FALSE(p["date"].get<std::string>().empty());
  EXPECT_NE(p["command"].get<std::string>().find("golden update pow"), std::string::npos);

  // tex t0 + mad + 3 muls: 5 live stages, each writing one register.
  std::optional<std::vector<StageEntry>> index = ReadStageIndex(ref.string(), &why);
  ASSERT_TRUE(index) << why;
  ASSERT_EQ(index->size(), 5u);
  EXPECT_EQ((*index)[3].file, "stage03_r0.exr");
  EXPECT_EQ((*index)[0].reg, "t0");
}

TEST_F(GoldenTest, Update_NothingChanged_ReportsNoChangeAndLeavesFilesAlone) {
  MakePowCase("pow", PowShader());
  GoldenCase c = Load("pow");
  Update(c);
  const auto stamp = fs::last_write_time(m_root / "pow" / kRefDir / kProvenanceFile);
  UpdateResult again = Update(c);
  EXPECT_FALSE(again.changed);  // exit 0
  EXPECT_TRUE(again.changes.empty());
  EXPECT_EQ(fs::last_write_time(m_root / "pow" / kRefDir / kProvenanceFile), stamp);
}

TEST_F(GoldenTest, Check_MatchingCase_Passes) {
  MakePowCase("pow", PowShader());
  GoldenCase c = Load("pow");
  Update(c);
  CaseOutcome o = Check(c);
  EXPECT_EQ(o.verdict, Verdict::kPass) << (o.reasons.empty() ? "" : o.reasons[0]);
  EXPECT_FALSE(o.input_error);
  EXPECT_EQ(o.exact.max_error, 0.0);
  EXPECT_FALSE(o.divergence);
  EXPECT_TRUE(o.artifacts_dir.empty());  // nothing written for a pass without --report
}

TEST_F(GoldenTest, Check_BrokenModifier_FailsNamingFirstDivergentStageThenUpdateRestores) {
  MakePowCase("pow", PowShader("_x4"));
  GoldenCase c = Load("pow");
  Update(c);
  // Break the second squaring's modifier (_x4 -> _x2): stages 0-2 still agree, stage 3 differs.
  WriteText(m_root / "pow" / "pow.psh", PowShader("_x2"));
  CaseOutcome o = Check(c);
  ASSERT_EQ(o.verdict, Verdict::kFail);
  EXPECT_FALSE(o.input_error);
  ASSERT_TRUE(o.divergence);
  const StageDivergence& d = *o.divergence;
  EXPECT_EQ(d.stage, 3);
  EXPECT_EQ(d.reg, "r0");
  ASSERT_TRUE(d.has_pixel);
  EXPECT_EQ(d.y, 0);
  EXPECT_EQ(d.denominator, 255);
  // The ramp's alpha is 255 at every texel (image/procedural.h), so r0.a differs from the
  // first pixel on: alpha 4 (141 - 122) = 76, first squaring 4*76^2/255 = 90.6 -> 91, then the
  // broken one: x4 4*91^2/255 = 129.9 -> 130, x2 64.95 -> 65.
  EXPECT_EQ(d.x, 0);
  EXPECT_EQ(d.expected[3], 130);
  EXPECT_EQ(d.actual[3], 65);
  // Per channel, from the stage's stored input k (stage 2's r0): expected = min(255,
  // round(4k^2/255)), actual = round(2k^2/255), nearest with ties up.
  std::string why;
  std::optional<RegisterPlane> in = ReadRegisterExr(
      (m_root / "pow" / kRefDir / kStagesDir / "stage02_r0.exr").string(), "r0", 15, &why);
  ASSERT_TRUE(in) << why;
  for (size_t ch = 0; ch < 4; ++ch) {
    const double k = in->values[4 * static_cast<size_t>(d.x) + ch];
    EXPECT_EQ(d.expected[ch], std::min(255.0, std::floor(4 * k * k / 255 + 0.5))) << ch;
    EXPECT_EQ(d.actual[ch], std::floor(2 * k * k / 255 + 0.5)) << ch;
  }
  EXPECT_NE(DescribeDivergence(d).find("stage 3"), std::string::npos);
  for (const std::string* f :
       {&o.actual_exr, &o.actual_png, &o.diff_png, &o.heatmap_png, &o.expected_png}) {
    ASSERT_FALSE(f->empty());
    EXPECT_TRUE(fs::exists(*f)) << *f;
  }

  UpdateResult u = Update(c);  // the reviewed fix of the reference
  EXPECT_TRUE(u.changed);
  bool final_changed = false;
  for (const std::string& line : u.changes)
    final_changed |= line.rfind("changed final.exr", 0) == 0;
  EXPECT_TRUE(final_changed);
  EXPECT_EQ(Check(c).verdict, Verdict::kPass);
}

TEST_F(GoldenTest, Check_TamperedReference_FailsWithDiffImagesAndPlantedStageValue) {
  MakePowCase("pow", PowShader());
  GoldenCase c = Load("pow");
  Update(c);
  const fs::path ref = m_root / "pow" / kRefDir;
  std::string why;
  // Flip one texel of the final image and of stage 1's r0 at pixel (200, 0).
  std::optional<FloatImage> exr = ReadImage((ref / kFinalExr).string(), &why);
  ASSERT_TRUE(exr) << why;
  const float original = exr->pixels[4 * 200];
  exr->pixels[4 * 200] = original + 1.0f / 255.0f;
  ASSERT_EQ(WriteImage((ref / kFinalExr).string(), *exr, PixelType::kFloat), "");
  const std::string stage1 = (ref / kStagesDir / "stage01_r0.exr").string();
  std::optional<RegisterPlane> plane = ReadRegisterExr(stage1, "r0", 15, &why);
  ASSERT_TRUE(plane) << why;
  const float count = plane->values[4 * 200 + 1];  // green
  plane->values[4 * 200 + 1] = count + 7;
  ASSERT_EQ(WriteRegisterExr(stage1, *plane, true), "");

  CaseOutcome o = Check(c);
  ASSERT_EQ(o.verdict, Verdict::kFail);
  EXPECT_EQ(o.exact.pixels_over_fail, 1);
  EXPECT_EQ(o.exact.max_x, 200);
  EXPECT_EQ(o.exact.max_y, 0);
  EXPECT_FLOAT_EQ(static_cast<float>(o.exact.max_error), 1.0f / 255.0f);
  EXPECT_TRUE(fs::exists(o.diff_png));
  EXPECT_TRUE(fs::exists(o.heatmap_png));
  EXPECT_TRUE(fs::exists(o.actual_exr));
  ASSERT_TRUE(o.divergence);
  EXPECT_EQ(o.divergence->stage, 1);
  EXPECT_EQ(o.divergence->x, 200);
  EXPECT_EQ(o.divergence->y, 0);
  EXPECT_EQ(o.divergence->expected[1], count + 7);
  EXPECT_EQ(o.divergence->actual[1], count);
  EXPECT_EQ(o.divergence->pixels_differing, 1);
}

TEST_F(GoldenTest, Check_OnlyAStageDiffers_WarnsNamingIt) {
  MakePowCase("pow", PowShader());
  GoldenCase c = Load("pow");
  Update(c);
  // An intermediate value a later stage hides (here: planted) is a warning, never a silent pass.
  const std::string stage2 = (m_root / "pow" / kRefDir / kStagesDir / "stage02_r0.exr").string();
  std::string why;
  std::optional<RegisterPlane> plane = ReadRegisterExr(stage2, "r0", 15, &why);
  ASSERT_TRUE(plane) << why;
  plane->values[4 * 17 + 0] += 1;
  ASSERT_EQ(WriteRegisterExr(stage2, *plane, true), "");
  CaseOutcome o = Check(c);
  EXPECT_EQ(o.verdict, Verdict::kWarn);
  EXPECT_EQ(o.exact.max_error, 0.0);
  ASSERT_TRUE(o.divergence);
  EXPECT_EQ(o.divergence->stage, 2);
  EXPECT_EQ(o.divergence->x, 17);
  EXPECT_EQ(o.divergence->expected[0], o.divergence->actual[0] + 1);
}

TEST_F(GoldenTest, Check_VariantMatches_PassesAndNamesIt) {
  MakePowCase("pow", PowShader());
  GoldenCase c = Load("pow");
  Update(c);
  Update(c, "egl-gpu");  // a variant identical to the render
  const fs::path ref = m_root / "pow" / kRefDir;
  std::string why;
  std::optional<FloatImage> exr = ReadImage((ref / kFinalExr).string(), &why);
  ASSERT_TRUE(exr) << why;
  exr->pixels[4 * 10 + 2] += 0.5f;
  ASSERT_EQ(WriteImage((ref / kFinalExr).string(), *exr, PixelType::kFloat), "");
  CaseOutcome o = Check(c);
  EXPECT_EQ(o.verdict, Verdict::kPass);
  EXPECT_EQ(o.variant, "egl-gpu");
}

TEST_F(GoldenTest, Check_Tolerance_WarnsWithinFailPercent) {
  MakePowCase("pow", PowShader(),
              ", \"thresholds\": {\"fail\": 0, \"failpercent\": 1, \"reason\": \"test\"}");
  GoldenCase c = Load("pow");
  Update(c);
  const fs::path ref = m_root / "pow" / kRefDir;
  std::string why;
  std::optional<FloatImage> exr = ReadImage((ref / kFinalExr).string(), &why);
  ASSERT_TRUE(exr) << why;
  exr->pixels[4 * 100] += 1.0f / 255.0f;  // 1 of 256 pixels = 0.39% <= 1%
  ASSERT_EQ(WriteImage((ref / kFinalExr).string(), *exr, PixelType::kFloat), "");
  EXPECT_EQ(Check(c).verdict, Verdict::kWarn);  // tolerated, never silently passed
}

TEST_F(GoldenTest, Check_MissingReference_IsAnInputErrorNamingUpdate) {
  MakePowCase("pow", PowShader());
  CaseOutcome o = Check(Load("pow"));
  EXPECT_TRUE(o.input_error);
  EXPECT_EQ(o.verdict, Verdict::kFail);
  EXPECT_NE(o.error.find("ps1x golden update pow"), std::string::npos) << o.error;
}

TEST_F(GoldenTest, Check_UnavailableEngine_FailsWithReasonNeverFallsBack) {
  MakePowCase("pow", PowShader());
  GoldenCase c = Load("pow");
  Update(c);
  CaseOutcome o = Check(c, Engine::kMultipass);
  if (!o.error.empty()) {
    EXPECT_FALSE(o.input_error);  // exit 1, not 2: the case failed
    EXPECT_EQ(o.verdict, Verdict::kFail);
    EXPECT_NE(o.error.find("multipass"), std::string::npos) << o.error;
  } else {
    // The GL engine is in the build: it must agree with the reference bit for bit.
    EXPECT_EQ(o.verdict, Verdict::kPass);
  }
  EXPECT_EQ(o.engine, "multipass");
}

TEST_F(GoldenTest, LoadCase_Errors_AreClearOneLiners) {
  std::string why;
  EXPECT_FALSE(LoadCase(m_root.string(), "absent", &why));
  EXPECT_NE(why.find("no golden case 'absent'"), std::string::npos) << why;

  WriteText(m_root / "corrupt" / kCaseFile, "{\"run\": ");
  EXPECT_FALSE(LoadCase(m_root.string(), "corrupt", &why));
  EXPECT_NE(why.find("expected valid JSON"), std::string::npos) << why;

  WriteText(m_root / "typo" / kCaseFile, "{\"scene\": \"s.json\", \"treshold\": {}}");
  EXPECT_FALSE(LoadCase(m_root.string(), "typo", &why));
  EXPECT_NE(why.find("unknown key 'treshold'"), std::string::npos) << why;

  WriteText(m_root / "noreason" / kCaseFile,
            "{\"scene\": \"s.json\", \"thresholds\": {\"fail\": 0.01}}");
  EXPECT_FALSE(LoadCase(m_root.string(), "noreason", &why));
  EXPECT_NE(why.find("reason"), std::string::npos) << why;

  WriteText(m_root / "both" / kCaseFile,
            "{\"scene\": \"s.json\", \"run\": {\"shader\": \"a.psh\"}}");
  EXPECT_FALSE(LoadCase(m_root.string(), "both", &why));
  EXPECT_NE(why.find("exactly one of"), std::string::npos) << why;

  WriteText(m_root / "engine" / kCaseFile, "{\"scene\": \"s.json\", \"engine\": \"gl\"}");
  EXPECT_FALSE(LoadCase(m_root.string(), "engine", &why));
  EXPECT_NE(why.find("engine: expected reference, multipass or fused"), std::string::npos) << why;
}

TEST_F(GoldenTest, LoadCase_Defaults_MultipassExactWithStages) {
  WriteText(m_root / "d" / kCaseFile, "{\"scene\": \"s.json\"}");
  GoldenCase c = Load("d");
  EXPECT_EQ(c.engine, Engine::kMultipass);
  EXPECT_TRUE(c.exact());
  EXPECT_TRUE(c.stages);
  EXPECT_EQ(c.scene, (m_root / "d" / "s.json").string());
}

TEST_F(GoldenTest, RunArgs_ParsesSizeConstantsAndRejectsEngine) {
  RunSetup s;
  EXPECT_EQ(ParseRunArgs("a.psh", {"--size", "4x2", "--const", "c1=1,0,0,1", "--texture", "0=ramp"},
                         "/cases/x", &s),
            "");
  EXPECT_EQ(s.width, 4);
  EXPECT_EQ(s.height, 2);
  EXPECT_TRUE(s.inputs.constant_set[1]);
  EXPECT_TRUE(s.inputs.stages[0].bound);
  EXPECT_EQ(s.inputs.stages[0].texture.width, 256);
  PixelInputs px;
  s.fill_pixels(0, 1, &px);  // t0 only: (u, v) = ((x+0.5)/4, (y+0.5)/2)
  ASSERT_EQ(px.texcoord[0].size(), 8u);
  EXPECT_FLOAT_EQ(px.texcoord[0][5].x, 0.375f);
  EXPECT_FLOAT_EQ(px.texcoord[0][5].y, 0.75f);
  EXPECT_TRUE(px.color[0].empty());

  std::string why = ParseRunArgs("a.psh", {"--engine", "fused"}, "/cases/x", &s);
  EXPECT_NE(why.find("--engine is not allowed"), std::string::npos) << why;
  why = ParseRunArgs("a.psh", {"--sise", "4x4"}, "/cases/x", &s);
  EXPECT_FALSE(why.empty());
  why = ParseRunArgs("a.psh", {"--texture", "0=maps/n.png"}, "/cases/x", &s);
  EXPECT_NE(why.find("/cases/x/maps/n.png"), std::string::npos) << why;  // resolved to the case
}

TEST(GoldenFixtures, EveryStoredCaseLoads) {
  const std::string root = SourceDir() + "/fixtures/golden";
  std::string why;
  std::optional<std::vector<std::string>> names = ListCases(root, &why);
  ASSERT_TRUE(names) << why;
  EXPECT_GE(names->size(), 8u);
  for (const std::string& n : *names) {
    std::optional<GoldenCase> c = LoadCase(root, n, &why);
    EXPECT_TRUE(c) << why;
    if (c) {
      EXPECT_TRUE(fs::exists(fs::path(c->dir) / kRefDir / kFinalExr)) << n;
    }
  }
}

// FIPS 180-4's SHA-1 examples (appendix A: "abc"; the empty message is the standard's other
// well-known value), through a file as provenance.json hashes inputs.
TEST(GoldenProvenance, FileSha1_MatchesTheStandardsTestVectors) {
  const fs::path dir = fs::temp_directory_path() / ("ps1x_sha1_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::pair<const char*, const char*> vectors[] = {
      {"abc", "a9993e364706816aba3e25717850c26c9cd0d89d"},
      {"", "da39a3ee5e6b4b0d3255bfef95601890afd80709"},
      {"abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq",
       "84983e441c3bd26ebaae4aa1f95129e5e54670f1"}};
  for (const auto& [text, sha] : vectors) {
    const std::string path = (dir / "in.txt").string();
    std::ofstream(path, std::ios::binary) << text;
    std::string why;
    std::optional<std::string> got = FileSha1(path, &why);
    ASSERT_TRUE(got) << why;
    EXPECT_EQ(*got, sha) << "'" << text << "'";
  }
  std::string why;
  EXPECT_FALSE(FileSha1((dir / "missing").string(), &why));
  EXPECT_NE(why.find("missing"), std::string::npos);
  fs::remove_all(dir);
}

// POSIX shell quoting, derived by hand: plain words stay, anything else is single-quoted with
// each ' written as '\''.
TEST(GoldenProvenance, ShellJoin_QuotesWhatAShellWouldSplitOrExpand) {
  EXPECT_EQ(ShellJoin({"ps1x", "golden", "update", "pow", "--root", "a/b-c_d.e"}),
            "ps1x golden update pow --root a/b-c_d.e");
  EXPECT_EQ(ShellJoin({"ps1x", "my golden", "", "it's", "$HOME", "a*"}),
            "ps1x 'my golden' '' 'it'\\''s' '$HOME' 'a*'");
}

}  // namespace
}  // namespace ps1x::golden
