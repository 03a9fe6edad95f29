// One test per validation code (codes.h), driven by fixtures/diagnostics/Vnnn_*.psh: each file
// states in its header the expected code, line:col and a message substring (written by hand
// from docs/hardware.md section 12), optionally the profile and other codes it must also raise.
// Every valid fixture in fixtures/shaders/ must pass with the slot counts of its `; slots:` line.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "asm/parser.h"
#include "profile/profile.h"
#include "validate/codes.h"
#include "validate/validate.h"

namespace ps1x {
namespace {

namespace fs = std::filesystem;

fs::path SourceDir() {
  const char* env = std::getenv("PS1X_SOURCE_DIR");
  return env ? fs::path(env) : fs::path(PS1X_SOURCE_DIR);
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// "; key: value" header line, or "" when absent.
std::string Header(const std::string& text, const std::string& key) {
  std::regex re("^; " + key + ": (.*)$", std::regex::multiline);
  std::smatch m;
  return std::regex_search(text, m, re) ? std::string(m[1]) : std::string();
}

fs::path FixtureFor(std::string_view code) {
  for (const auto& e : fs::directory_iterator(SourceDir() / "fixtures" / "diagnostics"))
    if (e.path().filename().string().rfind(std::string(code) + "_", 0) == 0) return e.path();
  return {};
}

class RuleFixture : public ::testing::TestWithParam<validate::RuleInfo> {};

TEST_P(RuleFixture, ReportsCodeAtLineColWithMessage) {
  const validate::RuleInfo& rule = GetParam();
  fs::path path = FixtureFor(rule.code);
  ASSERT_FALSE(path.empty()) << "no fixture for " << rule.code;
  std::string text = ReadAll(path);
  std::smatch m;
  std::string expect = Header(text, "expect");
  ASSERT_TRUE(std::regex_match(expect, m, std::regex(R"((V\d{3}) at (\d+):(\d+))")))
      << path << ": bad expect header '" << expect << "'";
  ASSERT_EQ(m[1], std::string(rule.code));
  SourceLoc want{std::stoi(m[2]), std::stoi(m[3])};
  std::string message = Header(text, "message");
  std::string also = Header(text, "also");
  std::optional<Profile> profile;
  if (std::string name = Header(text, "profile"); !name.empty()) {
    Diagnostics pd;
    profile = ResolveProfile(name, &pd);
    ASSERT_TRUE(profile) << name;
  }
  ParseResult parsed = Parse(text, path.filename().string());
  ASSERT_TRUE(parsed.program) << path << " does not parse: "
                              << (parsed.diagnostics.empty()
                                      ? ""
                                      : FormatDiagnostic(parsed.diagnostics[0]));
  ValidationResult result = Validate(*parsed.program, profile ? &*profile : nullptr);
  bool found = false;
  for (const auto& d : result.diagnostics) {
    if (d.code == rule.code && d.loc == want) {
      found = true;
      EXPECT_EQ(d.severity, rule.severity);
      EXPECT_NE(d.message.find(message), std::string::npos)
          << "message '" << d.message << "' lacks '" << message << "'";
      EXPECT_EQ(d.message.rfind("expected ", 0), 0u) << d.message;
    } else if (d.severity == Severity::kError) {
      EXPECT_TRUE(d.code == rule.code || also.find(d.code) != std::string::npos)
          << "unexpected " << FormatDiagnostic(d);
    }
  }
  std::string all;
  for (const auto& d : result.diagnostics) all += FormatDiagnostic(d) + "\n";
  EXPECT_TRUE(found) << "expected " << rule.code << " at " << want.line << ":" << want.col
                     << ", got:\n"
                     << all;
  EXPECT_EQ(result.valid(), rule.severity != Severity::kError);
}

INSTANTIATE_TEST_SUITE_P(AllCodes, RuleFixture, ::testing::ValuesIn(validate::kRules),
                         [](const auto& rule_info) { return std::string(rule_info.param.code); });

TEST(RuleTable, CodesAreUniqueAndSequential) {
  int n = 0;
  for (const auto& r : validate::kRules) {
    ++n;
    EXPECT_EQ(r.code, fmt::format("V{:03}", n));
    EXPECT_FALSE(r.description.empty());
  }
}

// Valid fixtures: no errors, and the slot counts their authors counted by hand.
TEST(ValidFixtures, PassWithHandCountedSlots) {
  int checked = 0;
  for (const auto& e : fs::directory_iterator(SourceDir() / "fixtures" / "shaders")) {
    if (e.path().extension() != ".psh") continue;
    std::string text = ReadAll(e.path());
    SCOPED_TRACE(e.path().filename().string());
    ParseResult parsed = Parse(text, e.path().filename().string());
    ASSERT_TRUE(parsed.program);
    ValidationResult r = Validate(*parsed.program, nullptr);
    for (const auto& d : r.diagnostics) ADD_FAILURE() << FormatDiagnostic(d);
    std::string slots = Header(text, "slots");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(slots, m, std::regex(R"(arith (\d+), tex (\d+))"))) << slots;
    EXPECT_EQ(r.report.arith.used, std::stoi(m[1]));
    EXPECT_EQ(r.report.texture.used, std::stoi(m[2]));
    std::regex phase_re(R"(phase (\d): arith (\d+), tex (\d+))");
    for (auto it = std::sregex_iterator(slots.begin(), slots.end(), phase_re);
         it != std::sregex_iterator(); ++it) {
      int ph = std::stoi((*it)[1]);
      bool seen = false;
      for (const auto& row : r.report.phases)
        if (row.phase == ph) {
          seen = true;
          EXPECT_EQ(row.arith.used, std::stoi((*it)[2])) << "phase " << ph;
          EXPECT_EQ(row.texture.used, std::stoi((*it)[3])) << "phase " << ph;
        }
      EXPECT_TRUE(seen) << "phase " << ph;
    }
    EXPECT_TRUE(r.report.plan.has_value());
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

}  // namespace
}  // namespace ps1x
