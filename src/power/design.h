// Designs of the per-pixel exponent chain beyond the article's (docs/technique.md sections 4, 6):
// one table row per design, each a short alpha-pipe program
//
//   [prescale]   w = x                        (none)
//                w = sat(2 (x - 1/2))         mov_x2_sat w, x_bias       (exact)
//                v = sat(4 (1 - x))           mov_x4_sat v, 1-x          (exact)
//   mad_s0_sat   z = sat(2^s0 (c - A' (1 - w)))   (or c - A' v)  A' an 8-bit texel, c shared
//                                                 or a second texel
//   mul_si       y = 2^s_i y^2                    i = 1..L, m = 2^L
//
// A prescale multiplies the slope of z exactly (a shift of an integer count), so z can use
// more of the register's range at x = 1 and keeps more significant bits; below the prescale's
// clamp point (x = 1/2 or 3/4) the chain holds about y(1/2) or y(3/4), an error of at most about
// (1/2)^n or (3/4)^n. (4 (x - 3/4) is not exact on a 1/255 grid; 4 (1 - x) is.)
//
// The search is exhaustive on the exact chain: every shared constant c (every grid value on a
// 1/255 grid, a window around the ideal on finer grids), and for every n
// every A' texel (and every c texel for a per-pixel c). The chain is evaluated with chain_eval's
// integer steps, which tests prove equal to the reference interpreter (design_test.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/diagnostic.h"
#include "power/chain.h"
#include "profile/profile.h"

namespace ps1x::power {

enum class Prescale {
  kNone,   // w = x
  kBias2,  // w = sat(2 (x - 1/2)): mov_x2_sat w, x_bias
  kInv4,   // v = sat(4 (1 - x)):   mov_x4_sat v, 1-x; the mad reads v for 1 - w
};

struct Design {
  std::string name;     // "article", "pre2", ...
  std::string summary;  // one line
  Prescale prescale = Prescale::kNone;
  ModifierChain chain;   // shifts[0]: the mad; then one per squaring
  bool texel_c = false;  // c from a second texel channel (the diffuse map's alpha)
  // A cnd split of the range: a flag texel (the diffuse map's alpha, > 1/2 or not) picks
  // `prescale` (flag 1) or `low_prescale` (flag 0) for the mad's operand, per n.
  std::optional<Prescale> low_prescale;
  bool float_fit = false;  // the article's own constants: c = K^(-1/m), A' = round(255 A K^(-1/m))
  // Alpha instructions after x is known (the split's flag mov co-issues with the N.H dp3).
  int AlphaOps() const {
    return (prescale == Prescale::kNone ? 0 : 1) + (low_prescale ? 1 : 0) + chain.Length();
  }
  int m() const { return chain.m(); }
};

// The named designs, in the order `ps1x pow table --per-pixel` prints them.
const std::vector<Design>& NamedDesigns();
// A named design; "best" is the one with the smallest worst error over n in [8, 116] on nv2x
// within ps.1.1's Phong budget (README, power section).
constexpr const char* kBestDesign = "split";
const Design* FindDesign(const std::string& name);
// "none", "bias2", "inv4".
const char* PrescaleName(Prescale p);
std::optional<Prescale> ParsePrescale(const std::string& name);

// z at x = 1 of the ideal chain: 2^(-E/m), E = sum_i 2^(L-i) s_i over the squarings.
double IdealZAtOne(const Design& d);
// The ideal A' for slope A: A z(1) / (2^s0 P), P = 1, 2 or 4 (the prescale factor).
double IdealAPrime(const Design& d, double a);
// The ideal shared c: z(1) / 2^s0.
double IdealC(const Design& d);

// One evaluation in grid counts: x, a (A') and c are register values (counts), the result the
// count the last instruction writes.
// flag: for a split design, 1 selects `prescale`, 0 `low_prescale`.
int64_t EvalDesign(const Design& d, int64_t x, int64_t a, int64_t c, const Profile& p,
                   int flag = 1);

struct DesignEntry {
  double n = 0;
  int a_texel = 0;
  int c_texel = -1;  // texel_c only
  double error = 0;  // max over the 256 inputs x = k/255 of |chain - x^n|
  int flag = 1;      // split only: 1 high regime (prescale), 0 low regime
};
// The best texel (and regime) for one n under a fixed shared c, exhaustively (pow texture).
DesignEntry BestTexelFor(const Design& d, int64_t c, double n, const Profile& p);

struct DesignTexture {
  int width = 0, height = 0;
  std::vector<uint8_t> alpha;  // A' per texel (0 where n is out of range)
  std::vector<uint8_t> flag;   // split: 255 high regime, 0 low (empty for other designs)
  int64_t c = 0;               // the shared c (counts) the texels were chosen for
  int64_t out_of_range = 0;    // texels with n outside [n_lo, n_hi] or not finite
  std::pair<int, int> first_out_of_range{-1, -1};
  int distinct_n = 0;
};

struct DesignResult;
// The design's texels for a per-texel exponent map: c from the search over the integer n of
// [n_lo, n_hi], then for each distinct n the best A' (and regime) under that c. T050 as
// SearchDesign; n outside the range is counted, never clamped.
std::optional<DesignTexture> TranslateForDesign(const std::vector<float>& n, int width, int height,
                                                const Design& d, double n_lo, double n_hi,
                                                const Profile& p, Diagnostics* diags);

struct DesignResult {
  Design design;
  int64_t c = 0;  // the shared c, in counts (unused with texel_c)
  double worst = 0;
  std::vector<DesignEntry> entries;
  int c_candidates = 0;  // how many shared c were searched
};

struct DesignSearchOptions {
  int c_window = 64;  // on grids finer than 1/255: +- this many counts around the ideal c
  // Abandon a design once its worst case exceeds this (search pruning; HUGE_VAL: never).
  double give_up = 1e300;
};

// T050 when the profile is float (no grid to search) or ns is empty, T051 for a chain
// longer than 7 or with a shift outside [-1, 3].
std::optional<DesignResult> SearchDesign(const Design& d, const std::vector<double>& ns,
                                         const Profile& p, Diagnostics* diags,
                                         const DesignSearchOptions& o = {});

// Every schedule of a family: shifts s_i in [0, max_shift] for the mad and each squaring,
// m in ms, each prescale, kept only when A' for the largest n fits one texel (<= 1).
std::vector<Design> EnumerateDesigns(const std::vector<int>& ms,
                                     const std::vector<Prescale>& prescales, bool texel_c,
                                     int max_shift, double n_max);

}  // namespace ps1x::power
