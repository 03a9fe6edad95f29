// Strict number parsing for flag and spec values: the whole text must be the number.
#pragma once

#include <string_view>

namespace ps1x {

// One finite number within float range that fills all of `text` (no spaces); false otherwise.
bool ParseNumber(std::string_view text, float* out);

// Decimal digits only (no sign, at most 9 digits), value in [lo, hi]; false otherwise.
bool ParseInt(std::string_view text, int lo, int hi, int* out);

}  // namespace ps1x
