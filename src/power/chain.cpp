#include "power/chain.h"

#include <fmt/format.h>

#include <cmath>

#include "power/fit.h"

namespace ps1x::power {

namespace {

void Error(Diagnostics* d, const char* code, std::string message) {
  if (d) d->push_back({Severity::kError, code, "", {}, std::move(message)});
}

// Shift spellings, one row per multiplier (docs/hardware.md 6.2; _x8 is ps.1.4 only).
struct ShiftName {
  const char* name;
  int shift;
};
constexpr ShiftName kShiftNames[] = {{"x1", 0}, {"x2", 1}, {"x4", 2}, {"x8", 3}};

std::optional<int> LookupShift(std::string s) {
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  while (!s.empty() && s.back() == ' ') s.pop_back();
  if (!s.empty() && s.front() == '_') s.erase(s.begin());
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const auto& row : kShiftNames)
    if (s == row.name) return row.shift;
  return std::nullopt;
}

}  // namespace

int ModifierChain::MaxShift() const {
  int best = 0;
  for (int s : shifts) best = std::max(best, s);
  return best;
}

std::optional<int> ChainLevels(int m) {
  for (int levels = 0; levels <= 6; ++levels)
    if (m == 1 << levels) return levels;
  return std::nullopt;
}

ModifierChain UniformChain(int m, int shift) {
  ModifierChain c;
  auto levels = ChainLevels(m);
  c.shifts.assign(levels ? *levels + 1 : 0, shift);
  return c;
}

std::optional<ModifierChain> ParseChain(const std::string& text, int m, Diagnostics* diags) {
  ModifierChain chain;
  size_t start = 0;
  while (start <= text.size()) {
    size_t comma = text.find(',', start);
    std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    auto s = LookupShift(item);
    if (!s) {
      Error(diags, "T010",
            fmt::format("expected a chain of x1, x2, x4 or x8 separated by commas, found '{}'",
                        item));
      return std::nullopt;
    }
    chain.shifts.push_back(*s);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (m > 0) {
    auto levels = ChainLevels(m);
    if (!levels) {
      Error(diags, "T011",
            fmt::format("expected m a power of two in [1, 64] for a modifier chain, found {}", m));
      return std::nullopt;
    }
    if (chain.shifts.size() == 1) chain.shifts.assign(*levels + 1, chain.shifts[0]);
    if (chain.Length() != *levels + 1) {
      Error(diags, "T011",
            fmt::format("expected {} shifts for m = {} (one mad and {} squarings), found {}",
                        *levels + 1, m, *levels, chain.Length()));
      return std::nullopt;
    }
  } else if (chain.Length() > 7) {
    Error(diags, "T011",
          fmt::format("expected at most 7 shifts (m <= 64), found {}", chain.Length()));
    return std::nullopt;
  }
  return chain;
}

std::string ChainText(const ModifierChain& chain) {
  std::string out;
  for (int s : chain.shifts) out += fmt::format("{}x{}", out.empty() ? "" : ",", 1 << s);
  return out;
}

long double Log2K(const ModifierChain& chain) {
  long double log2_k = 0;
  for (size_t i = 0; i < chain.shifts.size(); ++i)
    log2_k = chain.shifts[i] + (i == 0 ? 0 : 2 * log2_k);
  return log2_k;
}

double KInvRoot(const ModifierChain& chain) {
  if (chain.shifts.empty()) return 1;
  return static_cast<double>(std::exp2(-Log2K(chain) / chain.m()));
}

std::optional<MaxNResult> MaxN(const ModifierChain& chain, Diagnostics* diags) {
  if (chain.shifts.empty() || chain.Length() > 7) {
    Error(diags, "T012",
          fmt::format("expected a chain of 1 to 7 instructions, found {}", chain.Length()));
    return std::nullopt;
  }
  MaxNResult r;
  r.m = chain.m();
  r.log2_k = static_cast<double>(Log2K(chain));
  r.k_inv_root = KInvRoot(chain);
  const double limit = std::exp2(r.log2_k / r.m);  // K^(1/m): the largest A that fits
  auto slope = [&](double n) {
    FitOutcome f = Fit(n, r.m);
    return f.fit ? f.fit->a : HUGE_VAL;
  };
  double lo = r.m, hi = 2.0 * r.m;
  double a_lo = 1;
  while (slope(hi) <= limit) {  // bracket: A(lo) <= limit < A(hi)
    lo = hi;
    hi *= 2;
    if (hi > kMaxExponent) {
      r.max_n = kMaxExponent;
      r.a_at_max = slope(kMaxExponent);
      r.capped = true;
      return r;
    }
  }
  // A(n) is smooth and increasing: Illinois regula falsi on A(n) - K^(1/m), kept bracketed
  // (a step outside the bracket bisects), ~10 fits instead of ~40 for bisection.
  double g_lo = 1 - limit, g_hi = slope(hi) - limit;
  int side = 0;
  for (int i = 0; i < 200 && hi - lo > 1e-10 * lo; ++i) {
    double mid = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
    if (!(mid > lo && mid < hi)) mid = lo + (hi - lo) / 2;
    double a = slope(mid);
    double g = a - limit;
    if (g <= 0) {
      lo = mid;
      a_lo = a;
      g_lo = g;
      if (side == -1) g_hi /= 2;
      side = -1;
      if (g > -1e-13 * limit) break;
    } else {
      hi = mid;
      g_hi = g;
      if (side == 1) g_lo /= 2;
      side = 1;
    }
  }
  r.max_n = lo;
  r.a_at_max = a_lo;
  return r;
}

}  // namespace ps1x::power
