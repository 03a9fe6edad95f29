#include "common/parse_number.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace ps1x {

bool ParseNumber(std::string_view text, float* out) {
  std::string s(text);
  if (s.empty() || s.find_first_of(" \t\n") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  if (std::fabs(v) > 3.0e38) return false;  // beyond float
  *out = static_cast<float>(v);
  return true;
}

bool ParseInt(std::string_view text, int lo, int hi, int* out) {
  if (text.empty() || text.size() > 9) return false;
  int v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  if (v < lo || v > hi) return false;
  *out = v;
  return true;
}

bool ParseSize(std::string_view text, int max_side, int* width, int* height) {
  const size_t x = text.find('x');
  if (x == std::string_view::npos) return false;
  int w = 0, h = 0;
  if (!ParseInt(text.substr(0, x), 1, max_side, &w) ||
      !ParseInt(text.substr(x + 1), 1, max_side, &h))
    return false;
  *width = w;
  *height = h;
  return true;
}

}  // namespace ps1x
