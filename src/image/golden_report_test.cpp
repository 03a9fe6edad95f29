#include "image/golden_report.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "image/test_util.h"

namespace ps1x {
namespace {

ReportCase FailingCase() {
  ReportCase c;
  c.name = "phong<sphere>";
  c.expected_image = "phong/expected.png";
  c.actual_image = "phong/actual.png";
  c.diff_image = "phong/diff.png";
  c.heatmap_image = "phong/heat map.png";
  c.result.verdict = Verdict::kFail;
  c.result.reasons = {"1 of 4 pixels (25%) over fail 0, more than failpercent 0%"};
  c.result.width = 2;
  c.result.height = 2;
  c.result.channels = 3;
  c.result.pixels = 4;
  c.result.max_error = 0.25;
  c.result.max_x = 1;
  c.result.max_y = 0;
  c.result.max_channel = 1;
  c.result.pixels_over_fail = 1;
  c.notes = {"first divergent stage: 2"};
  return c;
}

TEST(RenderGoldenReportHtml, HasImagesNumbersAndEscapedText) {
  ReportCase pass;
  pass.name = "power_nv2x";
  ReportInfo info;
  info.properties = {{"ps1x", "0.1.0"}, {"backend", "osmesa"}};
  std::string html = RenderGoldenReportHtml(info, {FailingCase(), pass});
  EXPECT_NE(html.find("1 pass"), std::string::npos);
  EXPECT_NE(html.find("1 fail"), std::string::npos);
  EXPECT_NE(html.find("phong&lt;sphere&gt;"), std::string::npos);  // escaped, never raw
  EXPECT_EQ(html.find("phong<sphere>"), std::string::npos);
  EXPECT_NE(html.find("src=\"phong/expected.png\""), std::string::npos);
  EXPECT_NE(html.find("src=\"phong/heat%20map.png\""), std::string::npos);
  EXPECT_NE(html.find("0.25 at (1, 0)"), std::string::npos);
  EXPECT_NE(html.find("first divergent stage: 2"), std::string::npos);
  EXPECT_NE(html.find("osmesa"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

TEST(WriteGoldenReport, AbsoluteLinksBecomeRelative) {
  TempDir dir;
  ReportCase c = FailingCase();
  c.expected_image = dir.Path("cases/phong/expected.png");
  const std::string page = dir.Path("report.html");
  ASSERT_EQ(WriteGoldenReport(page, ReportInfo{}, {c}), "");
  std::ifstream f(page);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_NE(ss.str().find("src=\"cases/phong/expected.png\""), std::string::npos);
  EXPECT_EQ(ss.str().find(dir.path().string()), std::string::npos);
}

TEST(WriteGoldenReport, MissingFolder_FailsWithReason) {
  TempDir dir;
  EXPECT_NE(WriteGoldenReport(dir.Path("no/such/report.html"), ReportInfo{}, {}), "");
}

}  // namespace
}  // namespace ps1x
