#include "power/table.h"

#include <gtest/gtest.h>

namespace ps1x::power {
namespace {

TEST(PowerTable, FitsOnlySkipsNBelowM) {
  TableRequest r;
  r.ms = {8, 16};
  r.ns = {8, 12, 100};
  auto t = BuildPowerTable(r, nullptr);
  ASSERT_TRUE(t);
  // m = 8: 8, 12, 100; m = 16: 100 only (m bounds the smallest n, docs/technique.md 2).
  ASSERT_EQ(t->rows.size(), 4u);
  EXPECT_EQ(t->rows[3].fit.m, 16);
  EXPECT_EQ(t->rows[3].fit.n, 100);
  for (const auto& row : t->rows) EXPECT_FALSE(row.quantized);
  EXPECT_TRUE(t->worst.empty());
  EXPECT_TRUE(t->designs.empty());
}

TEST(PowerTable, Refusals) {
  TableRequest r;
  r.ms = {8};
  r.ns = {16};
  r.optimize = true;
  Diagnostics d;
  EXPECT_FALSE(BuildPowerTable(r, &d));
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d.back().code, "T053");
  r.profile = *FindBuiltinProfile("nv2x");
  r.ms = {6};
  Diagnostics d2;
  EXPECT_FALSE(BuildPowerTable(r, &d2));
  ASSERT_FALSE(d2.empty());
  EXPECT_EQ(d2.back().code, "T052");
}

TEST(PowerTable, PerPixelRowsWorstAndDesigns) {
  TableRequest r;
  r.ms = {8};
  r.ns = {16, 100, 200};  // MaxN of the all-_x4 m = 8 chain is 116.34 (docs/technique.md 3)
  r.profile = *FindBuiltinProfile("nv2x");
  r.per_pixel = true;
  r.optimize = true;
  auto t = BuildPowerTable(r, nullptr);
  ASSERT_TRUE(t);
  ASSERT_EQ(t->rows.size(), 3u);
  EXPECT_FALSE(t->rows[0].above_max_n);
  EXPECT_TRUE(t->rows[2].above_max_n);
  ASSERT_EQ(t->worst.size(), 1u);
  EXPECT_EQ(t->worst[0].n_min, 16);
  EXPECT_EQ(t->worst[0].n_max, 100);  // 200 cannot be encoded
  // The worst case is the larger of the two rows, and optimizing never makes it worse.
  EXPECT_DOUBLE_EQ(t->worst[0].worst_fit,
                   std::max(t->rows[0].float_fit_error, t->rows[1].float_fit_error));
  EXPECT_LE(t->worst[0].worst_optimized, t->worst[0].worst_fit);
  // Every named design, searched over the same integer n.
  ASSERT_EQ(t->designs.size(), NamedDesigns().size());
  for (const auto& d : t->designs) EXPECT_EQ(d.entries.size(), 3u) << d.design.name;
}

}  // namespace
}  // namespace ps1x::power
