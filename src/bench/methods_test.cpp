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
std::vector<Method> SmallCatalog(std::vector<Family> families = {}, std::vector<int> ms = {},
                                 std::vector<std::string> designs = {}) {
  CatalogOptions o;
  o.per_pixel_rows = 3;  // keep the per-pixel constant search short
  o.lut2d_step = 64;
  o.designs = designs;  // each design runs two exhaustive searches per profile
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
  EXPECT_EQ(m->ns.back(), 116);  // floor(MaxN = 116.34), docs/technique.md 3
  EXPECT_EQ(m->texture_stages, 2);
}

// The split design on nv2x: the target is a worst max error of 0.03 over n in [8, 116];
// its sweep on the reference, read as 8-bit outputs, must stay within it (plus half an 8-bit
// step for the render target's rounding) against x^n in double at every row and level.
TEST(Catalog, DesignSplit_SweepWithinTheTarget_FlagTableAtStageTwo) {
  const auto catalog = SmallCatalog({Family::kApprox}, {8}, {"split"});
  const Method* m = Find(catalog, "approx-design-split@nv2x");
  ASSERT_TRUE(m && m->fits) << (m ? m->reason : "");
  EXPECT_EQ(m->ns.front(), 8);
  EXPECT_EQ(m->ns.back(), 116);
  EXPECT_EQ(m->texture_stages, 3);  // x, A', the regime flag
  ASSERT_EQ(m->tables.size(), 1u);
  EXPECT_EQ(m->tables[0].stage, 2);
  std::vector<int> got = Sweep8(*m);
  ASSERT_EQ(got.size(), 256u * m->ns.size());
  double worst = 0;
  for (size_t row = 0; row < m->ns.size(); ++row)
    for (int k = 0; k < 256; ++k)
      worst = std::max(worst, std::fabs(got[row * 256 + static_cast<size_t>(k)] / 255.0 -
                                        std::pow(k / 255.0, m->ns[row])));
  EXPECT_LE(worst, 0.03 + 0.5 / 255);
  // A float profile has no grid to search: the design is listed as not fitting, with a reason.
  const Method* f = Find(catalog, "approx-design-split@float");
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->fits);
  EXPECT_FALSE(f->reason.empty());
}

TEST(Sphere, LevelsAndRows_ByHand) {
  // L = normalize(-0.4, 0.5, 1) = (-0.33686, 0.42107, 0.84215); L + V = (-0.33686, 0.42107,
  // 1.84215), |L + V| = 1.91945, H = (-0.17550, 0.21937, 0.95973).
  const int side = 128;  // radius 64; pixel (x, y) has N.xy = ((x + 0.5 - 64), (63.5 - y)) / 64
  const auto px = SpherePixels(side, 4);
  auto at = [&](int x, int y) { return px[static_cast<size_t>(y * side + x)]; };
  // (64, 64): N = (0.0078125, -0.0078125, 0.99994); N.H = -0.00137 - 0.00171 + 0.95967 =
  // 0.95658, 255 x = 243.93 -> 244.
  EXPECT_TRUE(at(64, 64).covered);
  EXPECT_EQ(at(64, 64).level, 244);
  // N = H at x = 64 - 0.5 - 0.1755 * 64 = 52.3, y = 64 - 0.5 - 0.2194 * 64 = 49.5: (52, 49) is
  // within 0.6 degrees of H, x >= 254.5 / 255: level 255.
  EXPECT_EQ(at(52, 49).level, 255);
  // (108, 108): N = (0.69531, -0.69531, 0.18190), N.H = -0.12203 - 0.15253 + 0.17458 < 0: 0.
  EXPECT_TRUE(at(108, 108).covered);
  EXPECT_EQ(at(108, 108).level, 0);
  // Corners lie outside the disc; the disc holds about pi 64^2 = 12868 pixel centres.
  EXPECT_FALSE(at(0, 0).covered);
  EXPECT_FALSE(at(127, 127).covered);
  size_t covered = 0;
  for (const auto& p : px) covered += p.covered;
  EXPECT_NEAR(static_cast<double>(covered), 3.14159265 * 64 * 64, 0.005 * 12868);
  // Four rows over 128 pixel rows, top to bottom: y 0..31 row 0, ..., y 96..127 row 3.
  EXPECT_EQ(at(64, 31).row, 0);
  EXPECT_EQ(at(64, 32).row, 1);
  EXPECT_EQ(at(64, 127).row, 3);
}

TEST(Sphere, EachPixelRunsTheSweepPixelOfItsLevelAndRow) {
  // Differential: the sphere frame on the reference shows, at every covered pixel, exactly
  // what the sweep frame shows at (level, row), so the sphere error is the method's own.
  const auto catalog = SmallCatalog({Family::kApprox, Family::kLut2d}, {8});
  for (const char* id : {"approx-m8-perpixel-qa@nv2x", "lut2d@r200"}) {
    const Method* m = Find(catalog, id);
    ASSERT_TRUE(m && m->fits) << id;
    ParseResult parsed = Parse(m->shader, m->id);
    const Profile& p = *FindBuiltinProfile(m->profile);
    ValidationResult v = Validate(*parsed.program, &p);
    const int rows = static_cast<int>(m->ns.size());
    const auto sweep =
        RunReference(*parsed.program, *v.report.plan, p, MakeInputs(*m, kSweepLevels, rows));
    const int side = 48;
    const auto pixels = SpherePixels(side, rows);
    const auto sphere =
        RunReference(*parsed.program, *v.report.plan, p, MakeSphereInputs(*m, pixels, side));
    int checked = 0;
    for (size_t i = 0; i < pixels.size(); ++i) {
      if (!pixels[i].covered) continue;
      const size_t at = static_cast<size_t>(pixels[i].row * kSweepLevels + pixels[i].level);
      ASSERT_EQ(sphere.result.r0.values[i], sweep.result.r0.values[at])
          << id << " pixel " << i << " level " << pixels[i].level << " row " << pixels[i].row;
      ++checked;
    }
    EXPECT_GT(checked, 1500) << id;
  }
}

TEST(Schlick, ByHand) {
  // 0.5 / (20 - 10 + 0.5) = 1/21; exact at 0 and 1.
  EXPECT_DOUBLE_EQ(Schlick(0.5, 20), 0.5 / 10.5);
  EXPECT_DOUBLE_EQ(Schlick(0, 20), 0);
  EXPECT_DOUBLE_EQ(Schlick(1, 20), 1);
}

}  // namespace
}  // namespace ps1x::bench
