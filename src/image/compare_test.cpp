#include "image/compare.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "image/image_io.h"
#include "image/test_util.h"

namespace ps1x {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// A 4x1 RGB image of zeros, with channel values set by the caller.
FloatImage Zeros(int w = 4, int h = 1, int ch = 3) {
  return FloatImage{w, h, ch, std::vector<float>(static_cast<size_t>(w) * h * ch, 0.0f)};
}

FloatImage With(FloatImage img, size_t k, float v) {
  img.pixels[k] = v;
  return img;
}

TEST(CompareImages, Identical_Passes) {
  FloatImage a = Zeros();
  a.pixels = {0.1f, 0.2f, 0.3f, 1, 0, 0.5f, 0.25f, 0.75f, 1, 0, 0, 0};
  CompareResult r = CompareImages(a, a, {});
  EXPECT_EQ(r.verdict, Verdict::kPass);
  EXPECT_TRUE(r.reasons.empty());
  EXPECT_EQ(r.max_error, 0);
  EXPECT_EQ(r.max_x, -1);
  EXPECT_EQ(r.pixels_over_fail, 0);
  EXPECT_TRUE(std::isinf(r.psnr));
}

TEST(CompareImages, OneLsbOff_FailsByDefaultWithStatistics) {
  FloatImage a = Zeros();
  FloatImage b = With(a, 4, 1.0f / 255);  // pixel 1, channel G
  CompareResult r = CompareImages(a, b, {});
  EXPECT_EQ(r.verdict, Verdict::kFail);
  EXPECT_EQ(r.pixels_over_fail, 1);
  EXPECT_EQ(r.max_x, 1);
  EXPECT_EQ(r.max_y, 0);
  EXPECT_EQ(r.max_channel, 1);
  EXPECT_DOUBLE_EQ(r.max_error, static_cast<double>(1.0f / 255));
  // One of 12 channel values differs by e: mean = e/12, rms = e/sqrt(12), PSNR = 20 log10(1/rms).
  const double e = 1.0f / 255;
  EXPECT_NEAR(r.mean_error, e / 12, 1e-9);
  EXPECT_NEAR(r.rms_error, e / std::sqrt(12.0), 1e-9);
  EXPECT_NEAR(r.psnr, 20 * std::log10(std::sqrt(12.0) / e), 1e-4);
  ASSERT_EQ(r.reasons.size(), 1u);
  EXPECT_NE(r.reasons[0].find("1 of 4 pixels"), std::string::npos) << r.reasons[0];
}

TEST(CompareImages, NanAgainstFinite_Fails) {
  FloatImage a = Zeros();
  CompareResult r = CompareImages(a, With(a, 7, kNan), {});
  EXPECT_EQ(r.verdict, Verdict::kFail);
  EXPECT_EQ(r.nonfinite_mismatches, 1);
  EXPECT_EQ(r.nonfinite_x, 2);
  EXPECT_EQ(r.nonfinite_channel, 1);
  EXPECT_EQ(r.max_error, 0);  // statistics leave the NaN out, the rule catches it
  ASSERT_FALSE(r.reasons.empty());
  EXPECT_NE(r.reasons[0].find("NaN/Inf"), std::string::npos) << r.reasons[0];
}

TEST(CompareImages, NanAgainstFinite_FailsEvenWithLooseThresholds) {
  FloatImage a = Zeros();
  CompareThresholds loose{1e9, 100, kInf, 1e9, 100};
  EXPECT_EQ(CompareImages(With(a, 0, kNan), a, loose).verdict, Verdict::kFail);
}

TEST(CompareImages, MatchingNanAndInf_Pass) {
  FloatImage a = With(With(Zeros(), 0, kNan), 5, kInf);
  CompareResult r = CompareImages(a, a, {});
  EXPECT_EQ(r.verdict, Verdict::kPass) << (r.reasons.empty() ? "" : r.reasons[0]);
  EXPECT_EQ(r.mean_error, 0);
}

TEST(CompareImages, InfAgainstOppositeInf_Fails) {
  FloatImage a = With(Zeros(), 5, kInf);
  EXPECT_EQ(CompareImages(a, With(Zeros(), 5, -kInf), {}).verdict, Verdict::kFail);
}

TEST(CompareImages, SizeMismatch_FailsEvenIfOverlapAgrees) {
  CompareResult r = CompareImages(Zeros(4, 1), Zeros(5, 2), {});
  EXPECT_EQ(r.verdict, Verdict::kFail);
  EXPECT_TRUE(r.structural_mismatch);
  ASSERT_EQ(r.reasons.size(), 1u);
  EXPECT_NE(r.reasons[0].find("size differs: expected 4x1, actual 5x2"), std::string::npos);
}

TEST(CompareImages, MissingChannel_Fails) {
  CompareResult r = CompareImages(Zeros(4, 1, 4), Zeros(4, 1, 3), {});
  EXPECT_EQ(r.verdict, Verdict::kFail);
  EXPECT_TRUE(r.structural_mismatch);
  EXPECT_NE(r.reasons[0].find("channel count differs: expected 4, actual 3"), std::string::npos);
}

// Threshold semantics, each just below and just above its limit. One pixel (of 4) differs by
// `d` in channel G. `idiff` is what OIIO 2.4's idiff says on the same files with the same
// options; `why` documents each case where ps1x is deliberately stricter.
struct ThresholdCase {
  const char* name;
  CompareThresholds t;       // fail, failpercent, hardfail, warn, warnpercent
  std::vector<float> diffs;  // per pixel, channel G
  Verdict want;
  Verdict idiff;
  const char* why;
};

constexpr const char* kIdiffNoWarnWithoutFail =
    "idiff 2.4 never warns unless some pixel is over fail";
constexpr const char* kIdiffTolerated =
    "idiff 2.4 passes failures tolerated by failpercent when warnpercent allows the pixels";

// clang-format off
const ThresholdCase kThresholdCases[] = {
    // name, {fail, failpercent, hardfail, warn, warnpercent}, G diff per pixel, ps1x, idiff, why
    // fail: a pixel is over fail when a channel differs by MORE than fail.
    {"fail_below", {0.1, 0, kInf, 0.1, 0}, {0.05f, 0, 0, 0}, Verdict::kPass, Verdict::kPass, nullptr},
    {"fail_above", {0.1, 0, kInf, 0.1, 0}, {0.15f, 0, 0, 0}, Verdict::kFail, Verdict::kFail, nullptr},
    // failpercent: 1 of 4 pixels = 25% over fail is allowed while 25 <= failpercent, as a warning.
    {"failpercent_within", {0.1, 30, kInf, 0.1, 0}, {0.15f, 0, 0, 0}, Verdict::kWarn, Verdict::kWarn, nullptr},
    {"failpercent_at_limit", {0.1, 25, kInf, 0.1, 0}, {0.15f, 0, 0, 0}, Verdict::kWarn, Verdict::kWarn, nullptr},
    {"failpercent_over", {0.1, 20, kInf, 0.1, 0}, {0.15f, 0, 0, 0}, Verdict::kFail, Verdict::kFail, nullptr},
    {"failpercent_within_warnpercent_100", {0.1, 30, kInf, 0.1, 100}, {0.15f, 0, 0, 0}, Verdict::kWarn, Verdict::kPass, kIdiffTolerated},
    // hardfail: no single difference beyond it, whatever failpercent allows.
    {"hardfail_below", {0.1, 50, 0.2, 0.1, 0}, {0.15f, 0, 0, 0}, Verdict::kWarn, Verdict::kWarn, nullptr},
    {"hardfail_above", {0.1, 50, 0.2, 0.1, 0}, {0.25f, 0, 0, 0}, Verdict::kFail, Verdict::kFail, nullptr},
    // warn: pixels over warn beyond warnpercent warn even when none is over fail.
    {"warn_below", {0.3, 0, kInf, 0.1, 0}, {0.05f, 0, 0, 0}, Verdict::kPass, Verdict::kPass, nullptr},
    {"warn_above", {0.3, 0, kInf, 0.1, 0}, {0.2f, 0, 0, 0}, Verdict::kWarn, Verdict::kPass, kIdiffNoWarnWithoutFail},
    {"warnpercent_within", {0.3, 0, kInf, 0.1, 30}, {0.2f, 0, 0, 0}, Verdict::kPass, Verdict::kPass, nullptr},
    {"warnpercent_over", {0.3, 0, kInf, 0.1, 20}, {0.2f, 0, 0, 0}, Verdict::kWarn, Verdict::kPass, kIdiffNoWarnWithoutFail},
};
// clang-format on

FloatImage WithDiffs(const std::vector<float>& diffs) {
  FloatImage b = Zeros();
  for (size_t p = 0; p < diffs.size(); ++p) b.pixels[p * 3 + 1] = diffs[p];
  return b;
}

TEST(CompareImages, Thresholds_BelowAndAbove) {
  for (const ThresholdCase& c : kThresholdCases) {
    CompareResult r = CompareImages(Zeros(), WithDiffs(c.diffs), c.t);
    EXPECT_EQ(r.verdict, c.want) << c.name << ": got " << VerdictName(r.verdict)
                                 << (r.reasons.empty() ? "" : " (" + r.reasons[0] + ")");
  }
}

TEST(CompareFiles, FormatMismatch_FailsThoughValuesAgree) {
  TempDir dir;
  FloatImage a{2, 1, 3, {0, 128.0f / 255, 1, 1, 0, 64.0f / 255}};
  ASSERT_EQ(WriteImage(dir.Path("a.png"), a, PixelType::kUint8), "");
  ASSERT_EQ(WriteImage(dir.Path("a.exr"), a, PixelType::kFloat), "");
  std::string reason;
  auto same = CompareFiles(dir.Path("a.png"), dir.Path("a.png"), {}, &reason);
  ASSERT_TRUE(same) << reason;
  EXPECT_EQ(same->verdict, Verdict::kPass);
  auto r = CompareFiles(dir.Path("a.png"), dir.Path("a.exr"), {}, &reason);
  ASSERT_TRUE(r) << reason;
  EXPECT_EQ(r->verdict, Verdict::kFail);
  EXPECT_TRUE(r->structural_mismatch);
  EXPECT_NE(r->reasons[0].find("pixel format differs: expected uint8, actual float"),
            std::string::npos)
      << r->reasons[0];
}

TEST(CompareFiles, MissingFile_IsAnInputErrorNotAVerdict) {
  TempDir dir;
  std::string reason;
  EXPECT_FALSE(CompareFiles(dir.Path("a.png"), dir.Path("b.png"), {}, &reason));
  EXPECT_NE(reason.find("no such file"), std::string::npos) << reason;
}

TEST(MakeDiffImages, ScalesLargestDifferenceToWhiteAndMarksNan) {
  FloatImage a = Zeros();
  FloatImage b = With(With(a, 1, 0.5f), 3, 0.25f);  // px0 G = 0.5, px1 R = 0.25
  b = With(b, 8, kNan);                             // px2 B
  std::string reason;
  auto d = MakeDiffImages(a, b, &reason);
  ASSERT_TRUE(d) << reason;
  EXPECT_DOUBLE_EQ(d->max_error, 0.5);
  EXPECT_DOUBLE_EQ(d->gain, 2.0);
  EXPECT_FLOAT_EQ(d->abs_diff.pixels[1], 1.0f);  // 0.5 * 2
  EXPECT_FLOAT_EQ(d->abs_diff.pixels[3], 0.5f);  // 0.25 * 2
  EXPECT_FLOAT_EQ(d->abs_diff.pixels[8], 1.0f);  // NaN mismatch: full
  EXPECT_FLOAT_EQ(d->abs_diff.pixels[9], 0.0f);  // px3 untouched
  // Heatmap: px0 at t = 1 is red; px1 at t = 0.5 is cyan (ramp stop); px2 magenta; px3 black.
  const std::vector<float> want = {1, 0, 0, 0, 1, 1, 1, 0, 1, 0, 0, 0};
  EXPECT_EQ(d->heatmap.pixels, want);
}

TEST(MakeDiffImages, TinyDifferenceIsStillVisibleInHeatmap) {
  FloatImage a = Zeros();
  FloatImage b = With(With(a, 1, 1.0f), 4, 1.0f / 255);
  auto d = MakeDiffImages(a, b, nullptr);
  ASSERT_TRUE(d);
  const float* px1 = &d->heatmap.pixels[3];
  EXPECT_GT(px1[0] + px1[1] + px1[2], 0.3f);  // dark blue or brighter, never black
}

TEST(MakeDiffImages, SizeMismatch_Refused) {
  std::string reason;
  EXPECT_FALSE(MakeDiffImages(Zeros(4, 1), Zeros(2, 2), &reason));
  EXPECT_FALSE(reason.empty());
}

TEST(Thresholds, JsonRoundTripAndTypoRejected) {
  CompareThresholds t;
  std::string reason;
  ASSERT_TRUE(ThresholdsFromJson(
      nlohmann::json{{"fail", 0.004}, {"failpercent", 1}, {"hardfail", "inf"}, {"reason", "x"}}, &t,
      &reason))
      << reason;
  EXPECT_EQ(t.fail, 0.004);
  EXPECT_EQ(t.failpercent, 1);
  EXPECT_TRUE(std::isinf(t.hardfail));
  EXPECT_EQ(t.warn, 0);
  EXPECT_FALSE(ThresholdsFromJson(nlohmann::json{{"fial", 1}}, &t, &reason));
  EXPECT_NE(reason.find("fial"), std::string::npos);
  EXPECT_FALSE(ThresholdsFromJson(nlohmann::json{{"fail", -1}}, &t, &reason));
  EXPECT_EQ(ThresholdsJson(CompareThresholds{})["hardfail"], "inf");
}

// ---- Cross-check against OpenImageIO's own idiff (openimageio-tools) on the same files. ----

// idiff's exit status: 0 PASS, 1 WARNING, 2 FAILURE (OIIO idiff docs); anything else: an error.
// Looks for an executable idiff on PATH without starting it (each start is slow).
bool IdiffAvailable() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string dirs = path;
  size_t pos = 0;
  while (pos <= dirs.size()) {
    size_t end = dirs.find(':', pos);
    if (end == std::string::npos) end = dirs.size();
    std::filesystem::path candidate = std::filesystem::path(dirs.substr(pos, end - pos)) / "idiff";
    if (access(candidate.c_str(), X_OK) == 0) return true;
    pos = end + 1;
  }
  return false;
}

std::string IdiffArgs(const CompareThresholds& t) {
  std::string args = fmt::format("-fail {} -failpercent {} -warn {} -warnpercent {}", t.fail,
                                 t.failpercent, t.warn, t.warnpercent);
  if (std::isfinite(t.hardfail)) args += fmt::format(" -hardfail {}", t.hardfail);
  return args;
}

// Runs every comparison through idiff in one shell, two at a time (each idiff start costs about
// half a CPU second), and returns the exit statuses in order; -1 where none was recorded.
std::vector<int> RunIdiffBatch(const TempDir& dir,
                               const std::vector<std::array<std::string, 3>>& runs) {
  std::string script;
  for (size_t i = 0; i < runs.size(); ++i) {
    script += fmt::format("idiff {} '{}' '{}' > /dev/null 2>&1; echo $? > '{}' &\n", runs[i][0],
                          runs[i][1], runs[i][2], dir.Path(fmt::format("rc{}", i)));
    if (i % 2 == 1) script += "wait\n";
  }
  script += "wait\n";
  const std::string script_path = dir.Path("idiff.sh");
  std::ofstream(script_path) << script;
  std::system(("sh '" + script_path + "'").c_str());
  std::vector<int> status;
  for (size_t i = 0; i < runs.size(); ++i) {
    std::ifstream f(dir.Path(fmt::format("rc{}", i)));
    int v = -1;
    if (!(f >> v)) v = -1;
    status.push_back(v);
  }
  return status;
}

Verdict IdiffVerdict(int status) {
  return status == 0 ? Verdict::kPass : status == 1 ? Verdict::kWarn : Verdict::kFail;
}

struct CrossCase {
  const char* name;
  FloatImage expected, actual;
  CompareThresholds t;
  Verdict ps1x;
  Verdict idiff;
  const char* why_different;  // nullptr where ps1x and idiff must agree
};

std::vector<CrossCase> CrossCases() {
  std::vector<CrossCase> cases;
  FloatImage z = Zeros();
  const CompareThresholds exact{};
  cases.push_back({"identical", z, z, exact, Verdict::kPass, Verdict::kPass, nullptr});
  cases.push_back(
      {"one_lsb", z, With(z, 4, 1.0f / 255), exact, Verdict::kFail, Verdict::kFail, nullptr});
  cases.push_back({"inf_vs_finite", z, With(z, 4, kInf), exact, Verdict::kFail, Verdict::kPass,
                   "idiff 2.4 passes an Inf against a finite value (measured here)"});
  for (const ThresholdCase& c : kThresholdCases) {
    cases.push_back({c.name, z, WithDiffs(c.diffs), c.t, c.want, c.idiff, c.why});
  }
  cases.push_back({"nan_vs_finite", z, With(z, 4, kNan), exact, Verdict::kFail, Verdict::kPass,
                   "idiff 2.4 ignores NaN differences (|NaN - x| > fail is false)"});
  cases.push_back({"size_mismatch", z, Zeros(5, 2), exact, Verdict::kFail, Verdict::kPass,
                   "idiff 2.4 compares over the union of the windows, padded with black"});
  cases.push_back({"missing_channel", Zeros(4, 1, 4), Zeros(4, 1, 3), exact, Verdict::kFail,
                   Verdict::kPass, "idiff 2.4 compares only the channels both images have"});
  return cases;
}

TEST(CompareImages, AgreesWithIdiffWhereIdiffIsRight) {
  if (!IdiffAvailable()) GTEST_SKIP() << "idiff (openimageio-tools) is not on PATH";
  TempDir dir;
  const std::vector<CrossCase> cases = CrossCases();
  std::vector<std::array<std::string, 3>> runs;
  for (const CrossCase& c : cases) {
    const std::string a = dir.Path(std::string(c.name) + "_expected.exr");
    const std::string b = dir.Path(std::string(c.name) + "_actual.exr");
    ASSERT_EQ(WriteImage(a, c.expected, PixelType::kFloat), "") << c.name;
    ASSERT_EQ(WriteImage(b, c.actual, PixelType::kFloat), "") << c.name;
    runs.push_back({IdiffArgs(c.t), a, b});
  }
  const std::vector<int> status = RunIdiffBatch(dir, runs);
  for (size_t i = 0; i < cases.size(); ++i) {
    const CrossCase& c = cases[i];
    std::string reason;
    auto ours = CompareFiles(runs[i][1], runs[i][2], c.t, &reason);
    ASSERT_TRUE(ours) << c.name << ": " << reason;
    EXPECT_EQ(ours->verdict, c.ps1x) << c.name << ": ps1x says " << VerdictName(ours->verdict);
    ASSERT_GE(status[i], 0) << c.name << ": idiff did not run";
    ASSERT_LE(status[i], 2) << c.name << ": idiff could not compare (exit " << status[i] << ")";
    EXPECT_EQ(IdiffVerdict(status[i]), c.idiff)
        << c.name << ": idiff exit " << status[i]
        << (c.why_different ? std::string(" (documented: ") + c.why_different + ")" : "");
    if (!c.why_different) {
      EXPECT_EQ(ours->verdict, IdiffVerdict(status[i])) << c.name;
    }
  }
}

TEST(CompareFiles, OneLsbOffIn8BitPng_AgreesWithIdiff) {
  if (!IdiffAvailable()) GTEST_SKIP() << "idiff (openimageio-tools) is not on PATH";
  TempDir dir;
  FloatImage a{2, 2, 3, std::vector<float>(12, 100.0f / 255)};
  FloatImage b = With(a, 5, 101.0f / 255);
  ASSERT_EQ(WriteImage(dir.Path("a.png"), a, PixelType::kUint8), "");
  ASSERT_EQ(WriteImage(dir.Path("b.png"), b, PixelType::kUint8), "");
  auto ours = CompareFiles(dir.Path("a.png"), dir.Path("b.png"), {}, nullptr);
  ASSERT_TRUE(ours);
  EXPECT_EQ(ours->verdict, Verdict::kFail);
  EXPECT_NEAR(ours->max_error, 1.0 / 255, 1e-7);
  // Tolerating one LSB: fail just above 1/255 passes in both.
  CompareThresholds one_lsb{1.5 / 255, 0, kInf, 1.5 / 255, 0};
  auto tolerant = CompareFiles(dir.Path("a.png"), dir.Path("b.png"), one_lsb, nullptr);
  ASSERT_TRUE(tolerant);
  EXPECT_EQ(tolerant->verdict, Verdict::kPass);
  const std::vector<int> status =
      RunIdiffBatch(dir, {{IdiffArgs({}), dir.Path("a.png"), dir.Path("b.png")},
                          {IdiffArgs(one_lsb), dir.Path("a.png"), dir.Path("b.png")}});
  EXPECT_EQ(status[0], 2);  // FAILURE
  EXPECT_EQ(status[1], 0);  // PASS
}

}  // namespace
}  // namespace ps1x
