#include "bench/methods.h"

#include <gtest/gtest.h>

#include <cmath>

#include "asm/parser.h"
#include "reference/interpreter.h"
#include "validate/validate.h"

namespace ps1x::bench {
namespace {

// The fits and constant searches cost seconds for the whole catalogue (CTest runs each test in
// its own process), so each test builds only the families and m it looks at.
std::vector<Method> SmallCatalog(std::vector<Family> families = {}, std::vector<int> ms = {}) {
  CatalogOptions o;
  o.per_pixel_rows = 3;  // keep the per-pixel constant search short
  o.lut2d_step = 64;
  if (!families.empty()) o.families = families;
  if (!ms.empty()) o.ms = ms;
  return BuildCatalog(o);
}

const Method* Find(const std::vector<Method>& c, const std::string& id) {
  for (const auto& m : c)
    if (m.id == id) return &m;
  return nullptr;
}

// Runs a method's sweep on the reference: r0.r of every pixel, as 8-bit target values.
std::vector<int> Sweep8(const Method& m) {
  ParseResult parsed = Parse(m.shader, m.id);
  const Profile& p = *FindBuiltinProfile(m.profile);
  ValidationResult v = Validate(*parsed.program, &p);
  ShaderInputs in = MakeInputs(m, kSweepLevels, static_cast<int>(m.ns.size()));
  ReferenceOutput out = RunReference(*parsed.program, *v.report.plan, p, in);
  std::vector<int> b;
  for (const auto& px : out.result.r0.values) b.push_back(RegisterToUnorm8(px.r, p));
  return b;
}

TEST(Catalog, EveryFittingShader_Validates_WithinSlotAndStageLimits) {
  const auto catalog = SmallCatalog();
  int ps1x = 0;
  for (const Method& m : catalog) {
    if (m.IsGlsl()) continue;
    if (!m.fits) continue;
    ++ps1x;
    ParseResult parsed = Parse(m.shader, m.id);
    ASSERT_TRUE(parsed.program) << m.id << "\n" << m.shader;
    const Profile* p = FindBuiltinProfile(m.profile);
    ValidationResult v = Validate(*parsed.program, p);
    EXPECT_TRUE(v.valid()) << m.id << "\n"
                           << m.shader
                           << (v.diagnostics.empty() ? "" : FormatDiagnostic(v.diagnostics[0]));
    EXPECT_LE(m.arithmetic_slots, 8) << m.id;
    EXPECT_LE(m.texture_stages, m.version >= 14 ? 6 : 4) << m.id;
    EXPECT_GE(m.texture_stages, 1) << m.id;
  }
  // 3 profiles x (5 m x 2 forms x 2 constant sets minus the uniform m that cannot reach n = 20)
  // plus tables and successive multiplications: most of the catalogue must be runnable.
  EXPECT_GT(ps1x, 40);
}

TEST(Catalog, UniformNTwenty_MOneCannotReachIt) {
  // MaxN for m = 1 with _x4 is about 7.12 (docs/technique.md 3), far below 20.
  const auto catalog = SmallCatalog({Family::kApprox}, {1, 8});
  const Method* m1 = Find(catalog, "approx-m1-uniform-fit@nv2x");
  ASSERT_TRUE(m1);
  EXPECT_FALSE(m1->fits);
  EXPECT_NE(m1->reason.find("T040"), std::string::npos) << m1->reason;
  const Method* m8 = Find(catalog, "approx-m8-uniform-qa@nv2x");
  ASSERT_TRUE(m8);
  EXPECT_TRUE(m8->fits) << m8->reason;
  // ps.1.1 on nv2x: dp3 (red into every channel), mad, three mul: five slots, one stage.
  EXPECT_EQ(m8->arithmetic_slots, 5);
  EXPECT_EQ(m8->texture_stages, 1);
}

TEST(Catalog, Successive_Twenty_FiveSlotsOnEveryProfile) {
  const auto catalog = SmallCatalog({Family::kSuccessive});
  for (const char* id : {"successive@nv2x", "successive@r200", "successive@float"}) {
    const Method* m = Find(catalog, id);
    ASSERT_TRUE(m) << id;
    EXPECT_TRUE(m->fits) << m->reason;
    EXPECT_EQ(m->arithmetic_slots, 5) << id;  // 4 squarings + 1 product (20 = 16 + 4)
  }
}

// The tables are filled where each input lands, so the 1D look-up returns round(255 x^n)
// exactly for every 8-bit input, on every profile that runs it.
TEST(Catalog, Lut1d_ReturnsRoundedPowerForEveryLevel) {
  const auto catalog = SmallCatalog({Family::kLut1d});
  for (const char* id : {"lut1d-table@nv2x", "lut1d-table@r200", "lut1d-table@float"}) {
    const Method* m = Find(catalog, id);
    ASSERT_TRUE(m && m->fits) << id << (m ? m->reason : "");
    std::vector<int> got = Sweep8(*m);
    ASSERT_EQ(got.size(), 256u);
    for (int k = 0; k < 256; ++k)
      EXPECT_EQ(got[static_cast<size_t>(k)],
                static_cast<int>(std::floor(std::pow(k / 255.0, 20.0) * 255.0 + 0.5)))
          << id << " k=" << k;
  }
}

TEST(Catalog, Lut2d_EveryRowIsItsOwnExponent) {
  const auto catalog = SmallCatalog({Family::kLut2d});
  const Method* m = Find(catalog, "lut2d@r200");
  ASSERT_TRUE(m && m->fits) << (m ? m->reason : "");
  EXPECT_FALSE(Find(catalog, "lut2d@nv2x")->fits);  // needs ps.1.4
  std::vector<int> got = Sweep8(*m);
  ASSERT_EQ(got.size(), 256u * m->ns.size());
  for (size_t row = 0; row < m->ns.size(); ++row)
    for (int k = 0; k < 256; k += 5)
      EXPECT_EQ(got[row * 256 + static_cast<size_t>(k)],
                static_cast<int>(std::floor(std::pow(k / 255.0, m->ns[row]) * 255.0 + 0.5)))
          << "n=" << m->ns[row] << " k=" << k;
}

TEST(Catalog, PerPixel_OneCodePerRow_RangeFromMToMaxN) {
  const auto catalog = SmallCatalog({Family::kApprox}, {8});
  const Method* m = Find(catalog, "approx-m8-perpixel-fit@nv2x");
  ASSERT_TRUE(m && m->fits) << (m ? m->reason : "");
  EXPECT_EQ(m->n_codes.size(), m->ns.size());
  EXPECT_EQ(m->ns.front(), 8);
  EXPECT_EQ(m->ns.back(), 116);  // floor(MaxN = 116.34), technique.md 3
  EXPECT_EQ(m->texture_stages, 2);
}

TEST(Schlick, ByHand) {
  // 0.5 / (20 - 10 + 0.5) = 1/21; exact at 0 and 1.
  EXPECT_DOUBLE_EQ(Schlick(0.5, 20), 0.5 / 10.5);
  EXPECT_DOUBLE_EQ(Schlick(0, 20), 0);
  EXPECT_DOUBLE_EQ(Schlick(1, 20), 1);
}

}  // namespace
}  // namespace ps1x::bench
