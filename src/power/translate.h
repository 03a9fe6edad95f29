// The article's TranslateTexture (Listing 10; docs/technique.md section 4): a per-texel exponent
// map becomes A' = A(n) K^(-1/m) in an 8-bit alpha channel, for the per-pixel shader
//   mad_x4_sat r.a, -t.a, 1-r.a, c.a      (c.a = K^(-1/m))
// A' lies in [K^(-1/m), 1] for n in [m, MaxN]; outside that range n cannot be encoded, and the
// texels are reported, never clamped.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "common/diagnostic.h"
#include "power/chain.h"

namespace ps1x::power {

struct ExponentMap {
  int width = 0, height = 0;
  std::vector<float> n;  // row-major from the top row
};

struct TranslateResult {
  int width = 0, height = 0;
  std::vector<uint8_t> alpha;  // round(255 A'); 0 where the texel is out of range
  double c = 0;                // K^(-1/m): what c#.a must hold
  double max_n = 0;            // MaxN of the chain
  int64_t out_of_range = 0;    // texels with n < m, n > MaxN or n not finite
  std::vector<std::pair<int, int>> first_out_of_range;  // (x, y), up to kReportedTexels
  int distinct_n = 0;  // distinct exponents fitted (the fit is cached per value)
};
constexpr int kReportedTexels = 8;

// A' as an 8-bit code for one n: round(255 A(n) K^(-1/m)); nullopt when n is out of range.
std::optional<int> EncodeExponent(double n, const ModifierChain& chain, double max_n);

// The n a code stands for: A(n) K^(-1/m) = code / 255, by bisection on n in [m, MaxN]
// (nullopt when the code is below 255 K^(-1/m) or above 255).
std::optional<double> DecodeTexel(int code, const ModifierChain& chain, double max_n);

// T030 empty or inconsistent map, plus MaxN's diagnostics. Out-of-range texels are not an
// error here: the caller decides (the CLI refuses to write the texture).
std::optional<TranslateResult> TranslateTexture(const ExponentMap& map, const ModifierChain& chain,
                                                Diagnostics* diags);

}  // namespace ps1x::power
