#include "common/parse_number.h"

#include <gtest/gtest.h>

namespace ps1x {
namespace {

TEST(ParseSize, AcceptsWxHWithinTheBound) {
  int w = 0, h = 0;
  ASSERT_TRUE(ParseSize("64x32", 8192, &w, &h));
  EXPECT_EQ(w, 64);
  EXPECT_EQ(h, 32);
  ASSERT_TRUE(ParseSize("1x8192", 8192, &w, &h));
  EXPECT_EQ(w, 1);
  EXPECT_EQ(h, 8192);
}

TEST(ParseSize, RejectsJunkAndOutOfRange) {
  for (const char* bad : {"64x64junk", "64x64 ", " 64x64", "64x", "x64", "64", "64X64", "64x6x4",
                          "+64x64", "-4x4", "0x4", "4x0", "8193x1", "64x64.5", "", "x"}) {
    int w = -1, h = -1;
    EXPECT_FALSE(ParseSize(bad, 8192, &w, &h)) << "'" << bad << "'";
    EXPECT_EQ(w, -1) << "'" << bad << "' must leave the outputs alone";
  }
}

}  // namespace
}  // namespace ps1x
