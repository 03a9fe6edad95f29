#include "bench/measure.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ps1x::bench {
namespace {

TEST(Measure, TinyExample_ByHand) {
  // Errors 0.1, 0, 0.1: max 0.1, RMS sqrt(0.02 / 3).
  std::vector<Sample> s = {{0.1, 0.0, 26, 0}, {0.5, 0.5, 128, 0}, {1.0, 0.9, 255, 0}};
  ErrorStats e = MeasureError(s);
  EXPECT_EQ(e.samples, 3u);
  EXPECT_DOUBLE_EQ(e.max_error, 0.1);
  EXPECT_NEAR(e.rms_error, std::sqrt(0.02 / 3), 1e-15);
  EXPECT_NEAR(e.max_steps(), 25.5, 1e-12);
  // Outputs 26, 128, 255: three levels, largest jump 255 - 128 = 127.
  EXPECT_EQ(e.levels, 3);
  EXPECT_EQ(e.largest_step, 127);
  // Ideal: round(0) = 0, round(127.5) = 128 (ties up), round(229.5) = 230: jump 128.
  EXPECT_EQ(e.ideal_levels, 3);
  EXPECT_EQ(e.ideal_largest_step, 128);
}

TEST(Measure, ImageError_MaxAndRmsOverPixels_ByHand) {
  // Errors 0.2, 0.1 (order free): max 0.2, RMS sqrt((0.04 + 0.01) / 2) = sqrt(0.025).
  ImageError e = MeasureImageError({{0.3, 0.1, 0, 0}, {0.5, 0.6, 0, 0}});
  EXPECT_EQ(e.pixels, 2u);
  EXPECT_NEAR(e.max_error, 0.2, 1e-15);
  EXPECT_NEAR(e.rms_error, std::sqrt(0.025), 1e-15);
  EXPECT_NEAR(e.max_steps(), 51.0, 1e-12);
  EXPECT_EQ(MeasureImageError({}).rms_error, 0.0) << "no pixels: zero, not NaN";
}

TEST(Measure, Groups_LevelsAveragedJumpsWithinGroupsOnly) {
  // Group 0 outputs 0, 0, 10 (2 levels); group 1 outputs 200, 201, 202 (3 levels). The jump
  // from 10 to 200 crosses groups and must not count.
  std::vector<Sample> s = {{0, 0, 0, 0},   {0, 0, 0, 0},   {0, 0, 10, 0},
                           {0, 0, 200, 1}, {0, 0, 201, 1}, {0, 0, 202, 1}};
  ErrorStats e = MeasureError(s);
  EXPECT_DOUBLE_EQ(e.levels, 2.5);
  EXPECT_EQ(e.min_levels, 2);
  EXPECT_EQ(e.largest_step, 10);
}

TEST(Measure, Unorm8_RoundsTiesUpAndClamps) {
  EXPECT_EQ(Unorm8(0.5), 128);  // 127.5 -> 128
  EXPECT_EQ(Unorm8(-0.2), 0);
  EXPECT_EQ(Unorm8(1.7), 255);
  EXPECT_EQ(Unorm8(1.0 / 255.0), 1);
}

TEST(Measure, Median_OddEvenEmpty) {
  EXPECT_DOUBLE_EQ(Median({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(Median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(Median({}), 0);
}

TEST(Pareto, HandMadePoints) {
  // (time, error): A(1,10) fastest; B(2,5); C(3,6) is worse than B in both; D(4,1);
  // E(2,5) equals B (both kept); F(5,1) as accurate as D but slower; G(0.5, 20) faster than all.
  std::vector<Point> p = {{1, 10}, {2, 5}, {3, 6}, {4, 1}, {2, 5}, {5, 1}, {0.5, 20}};
  EXPECT_EQ(ParetoFront(p), (std::vector<size_t>{6, 0, 1, 4, 3}));
}

TEST(Pareto, SinglePointAndEmpty) {
  EXPECT_EQ(ParetoFront({{1, 1}}), (std::vector<size_t>{0}));
  EXPECT_TRUE(ParetoFront({}).empty());
}

}  // namespace
}  // namespace ps1x::bench
