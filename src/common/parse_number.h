// Strict number parsing for flag and spec values: the whole text must be the number.
#pragma once

#include <string_view>

namespace ps1x {

// One finite number within float range that fills all of `text` (no spaces); false otherwise.
[[nodiscard]] bool ParseNumber(std::string_view text, float* out);

// Decimal digits only (no sign, at most 9 digits), value in [lo, hi]; false otherwise.
[[nodiscard]] bool ParseInt(std::string_view text, int lo, int hi, int* out);

// A frame size "WxH": two ParseInt values in [1, max_side] joined by one lower-case 'x', nothing
// before, between or after; false otherwise ("64x64junk", "64x", " 64x64" are rejected).
[[nodiscard]] bool ParseSize(std::string_view text, int max_side, int* width, int* height);

}  // namespace ps1x
