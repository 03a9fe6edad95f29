// Quantization-aware constants (docs/technique.md section 6): the chain's inputs x, A' and the
// constants are themselves grid values, so the chain as a profile computes it is a function of a
// few hundred inputs, and a search over representable constants near the float fit finds the
// ones with the smallest max error over all 256 8-bit inputs x. The float-fit constants (rounded
// the way the profile rounds def constants and 8-bit texels) are always among the candidates,
// so the optimized error is never worse.
#pragma once

#include <optional>
#include <vector>

#include "common/diagnostic.h"
#include "power/chain.h"
#include "power/fit.h"
#include "profile/profile.h"

namespace ps1x::power {

// Max over the 256 inputs x = k/255 of |chain(x) - x^n|, the chain evaluated by the profile.
double UniformChainError(double n, double a_prime, double b_prime, const ModifierChain& chain,
                         const Profile& profile);
double PerPixelChainError(double n, int a_texel, double c, const ModifierChain& chain,
                          const Profile& profile);

// Uniform n: def constants A' (c#.a) and B' (c#.a), searched over +-window grid steps each
// around the float fit's rounded constants (all of them on a 1/255 grid: the window spans 0.19
// in A', far beyond where the optimum can be).
struct UniformConstants {
  double a_prime = 0;  // the real value written in `def`
  double b_prime = 0;
  double error = 0;  // max error over the 256 inputs, as the profile computes
};
struct UniformQuantization {
  double n = 0;
  int m = 0;
  double exact_error = 0;      // the float fit's own (exact-arithmetic) error
  UniformConstants float_fit;  // A K^(-1/m), B K^(-1/m)
  UniformConstants optimized;
  int window = 0;
};
constexpr int kDefaultConstantWindow = 48;
// T020 when the float-fit A' or B' does not fit [-1,1] (n above MaxN of the chain).
std::optional<UniformQuantization> OptimizeUniform(const PowerFit& fit, const ModifierChain& chain,
                                                   const Profile& profile, Diagnostics* diags,
                                                   int window = kDefaultConstantWindow);

// Per-pixel n: A' is an 8-bit texel per n, the constant c shared. c is searched over +-c_window
// grid steps around Round(K^(-1/m) D) (the float profile keeps c exact), and for each c and n
// the texel over +-texel_window codes around the float fit; c minimizes the worst case over ns.
struct PerPixelEntry {
  double n = 0;
  int fit_texel = 0;     // round(255 A K^(-1/m))
  double fit_error = 0;  // with the float-fit c and texel
  int best_texel = 0;    // the best texel under the optimized c
  double best_error = 0;
  double exact_error = 0;  // the float fit's own error
};
struct PerPixelQuantization {
  int m = 0;
  double c_fit = 0;       // K^(-1/m)
  double c_best = 0;      // the optimized shared constant (a real value on the grid)
  double worst_fit = 0;   // worst over ns with float-fit c and texels
  double worst_best = 0;  // worst over ns with the optimized c and best texels
  std::vector<PerPixelEntry> entries;
};
constexpr int kDefaultCWindow = 24;
constexpr int kDefaultTexelWindow = 24;
// T021 when ns is empty or an n is outside [m, MaxN] (reported with the first such n).
std::optional<PerPixelQuantization> OptimizePerPixel(const std::vector<double>& ns,
                                                     const ModifierChain& chain,
                                                     const Profile& profile, Diagnostics* diags,
                                                     int c_window = kDefaultCWindow,
                                                     int texel_window = kDefaultTexelWindow);

}  // namespace ps1x::power
