#include "power/translate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "power/fit.h"

namespace ps1x::power {

std::optional<int> EncodeExponent(double n, const ModifierChain& chain, double max_n) {
  if (!std::isfinite(n) || n < chain.m() || n > max_n) return std::nullopt;
  FitOutcome f = Fit(n, chain.m());
  if (!f.fit) return std::nullopt;
  double a_prime = f.fit->a * KInvRoot(chain);
  return static_cast<int>(std::clamp(std::lround(255.0 * a_prime), 0L, 255L));
}

std::optional<double> DecodeTexel(int code, const ModifierChain& chain, double max_n) {
  const double target = code / 255.0, c = KInvRoot(chain);
  auto a_prime = [&](double n) {
    FitOutcome f = Fit(n, chain.m());
    return f.fit ? f.fit->a * c : HUGE_VAL;
  };
  double lo = chain.m(), hi = max_n;
  if (target < a_prime(lo) || target > a_prime(hi) * (1 + 1e-12)) return std::nullopt;
  for (int i = 0; i < 100 && hi - lo > 1e-9 * lo; ++i) {
    double mid = lo + (hi - lo) / 2;
    (a_prime(mid) < target ? lo : hi) = mid;
  }
  return lo + (hi - lo) / 2;
}

std::optional<TranslateResult> TranslateTexture(const ExponentMap& map, const ModifierChain& chain,
                                                Diagnostics* diags) {
  if (map.width <= 0 || map.height <= 0 ||
      map.n.size() != static_cast<size_t>(map.width) * map.height) {
    if (diags)
      diags->push_back(
          {Severity::kError,
           "T030",
           "",
           {},
           fmt::format("expected a {}x{} exponent map with {} values, found {}", map.width,
                       map.height, static_cast<int64_t>(map.width) * map.height, map.n.size())});
    return std::nullopt;
  }
  auto maxn = MaxN(chain, diags);
  if (!maxn) return std::nullopt;
  TranslateResult r;
  r.width = map.width;
  r.height = map.height;
  r.c = maxn->k_inv_root;
  r.max_n = maxn->max_n;
  r.alpha.assign(map.n.size(), 0);
  // A fit costs milliseconds; maps hold few distinct exponents (facets, painted masks).
  std::map<float, std::optional<int>> cache;
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      float n = map.n[static_cast<size_t>(y) * map.width + x];
      std::optional<int> code;
      if (std::isfinite(n)) {
        auto it = cache.find(n);
        if (it == cache.end()) it = cache.emplace(n, EncodeExponent(n, chain, r.max_n)).first;
        code = it->second;
      }
      if (!code) {
        if (r.out_of_range < kReportedTexels) r.first_out_of_range.emplace_back(x, y);
        ++r.out_of_range;
        continue;
      }
      r.alpha[static_cast<size_t>(y) * map.width + x] = static_cast<uint8_t>(*code);
    }
  r.distinct_n = static_cast<int>(cache.size());
  return r;
}

}  // namespace ps1x::power
