#include "power/design.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "power/chain_eval.h"
#include "power/fit.h"

namespace ps1x::power {

namespace {

void Error(Diagnostics* d, const char* code, std::string message) {
  if (d) d->push_back({Severity::kError, code, "", {}, std::move(message)});
}

Design Make(const char* name, const char* summary, Prescale pre, std::vector<int> shifts,
            bool texel_c = false, bool float_fit = false,
            std::optional<Prescale> low = std::nullopt) {
  Design d;
  d.low_prescale = low;
  d.name = name;
  d.summary = summary;
  d.prescale = pre;
  d.chain.shifts = std::move(shifts);
  d.texel_c = texel_c;
  d.float_fit = float_fit;
  return d;
}

// One row per prescale: its name and its exact factor.
struct PrescaleRow {
  Prescale p;
  const char* name;
  int factor;
};
constexpr PrescaleRow kPrescales[] = {
    {Prescale::kNone, "none", 1}, {Prescale::kBias2, "bias2", 2}, {Prescale::kInv4, "inv4", 4}};

const PrescaleRow& RowOf(Prescale p) {
  for (const auto& r : kPrescales)
    if (r.p == p) return r;
  return kPrescales[0];
}

// x^n at the 256 inputs.
std::vector<double> Targets(double n) {
  std::vector<double> t(256);
  for (int k = 0; k < 256; ++k) t[k] = std::pow(k / 255.0, n);
  return t;
}

// The squarings as a table over every saturated z count in [0, D].
std::vector<double> SquaringTable(const Design& d, const Profile& p) {
  std::vector<double> out(p.grid_denominator + 1);
  for (int64_t z = 0; z <= p.grid_denominator; ++z) {
    int64_t k = z;
    for (size_t i = 1; i < d.chain.shifts.size(); ++i)
      k = FinishProduct((2 * k) * (2 * k), d.chain.shifts[i], false, p);
    out[z] = RealValue(static_cast<double>(k), p);
  }
  return out;
}

// The mad's second operand in half-steps: 1 - x, 1 - w or v.
int64_t MadOperand(Prescale pre, int64_t x, const Profile& p) {
  const int64_t two_d = 2 * int64_t{p.grid_denominator};
  switch (pre) {
    case Prescale::kNone: return InvertHalfSteps(2 * x, p);
    case Prescale::kBias2:
      return InvertHalfSteps(2 * FinishProduct(two_d * BiasHalfSteps(2 * x, p), 1, true, p), p);
    case Prescale::kInv4: return 2 * FinishProduct(two_d * InvertHalfSteps(2 * x, p), 2, true, p);
  }
  return 0;
}

int64_t Mad(const Design& d, int64_t h1, int64_t a, int64_t c, const Profile& p) {
  const int64_t two_d = 2 * int64_t{p.grid_denominator};
  return FinishProduct(-(2 * a) * h1 + two_d * (2 * c), d.chain.shifts[0], true, p);
}

// Per n: the best texel(s) for the table of one (c, q), keeping ties on the earlier candidate.
struct NState {
  std::vector<double> targets;
  DesignEntry best;
};

// Improves one n's best with the 256 A' texels of `table` (row a = 256 outputs over x); the
// inputs are scanned from x = 1 down, where the chain's errors are largest, so a bad texel is
// dropped after a few.
void Improve(const std::vector<double>& table, int c_texel, NState* s) {
  for (int a = 0; a < 256; ++a) {
    const double* row = &table[a * 256];
    double worst = 0;
    for (int k = 255; k >= 0 && worst < s->best.error; --k)
      worst = std::max(worst, std::fabs(row[k] - s->targets[k]));
    if (worst < s->best.error) {
      s->best.error = worst;
      s->best.a_texel = a;
      s->best.c_texel = c_texel;
    }
  }
}

}  // namespace

const std::vector<Design>& NamedDesigns() {
  static const std::vector<Design> kDesigns = {
      Make("article", "the article's chain and constants: mad_x4_sat, 3 mul_x4, c = K^(-1/m)",
           Prescale::kNone, {2, 2, 2, 2}, false, true),
      Make("article-opt", "the article's chain, c and A' texels by exhaustive search",
           Prescale::kNone, {2, 2, 2, 2}),
      Make("pre2",
           "m = 16: x prescaled exactly by 2 (mov_x2_sat x_bias), mad_x4_sat, 3 mul, mul_x2",
           Prescale::kBias2, {2, 0, 0, 0, 1}),
      Make("pre2-r200",
           "m = 16, the r200 search's best: mov_x2_sat x_bias, mad_x2_sat, 3 mul_x2, mul",
           Prescale::kBias2, {1, 1, 1, 1, 0}),
      Make("split",
           "cnd split on a flag texel: 1-x (low n) or 4(1-x) exact (high n), then mad_x4_sat, "
           "mul, mul_x2, mul_x4",
           Prescale::kInv4, {2, 0, 1, 2}, false, false, Prescale::kNone),
  };
  return kDesigns;
}

const Design* FindDesign(const std::string& name) {
  const std::string want = name == "best" ? kBestDesign : name;
  for (const auto& d : NamedDesigns())
    if (d.name == want) return &d;
  return nullptr;
}

DesignEntry BestTexelFor(const Design& d, int64_t c, double n, const Profile& p) {
  const std::vector<double> targets = Targets(n);
  DesignEntry best{n, 0, -1, HUGE_VAL, 1};
  for (int f = d.low_prescale ? 0 : 1; f <= 1; ++f)
    for (int a = 0; a < 256; ++a) {
      double worst = 0;
      for (int k = 255; k >= 0 && worst < best.error; --k)
        worst = std::max(worst,
                         std::fabs(RealValue(static_cast<double>(EvalDesign(
                                                 d, static_cast<int64_t>(TexelValue(k, p)),
                                                 static_cast<int64_t>(TexelValue(a, p)), c, p, f)),
                                             p) -
                                   targets[k]));
      if (worst < best.error) best = {n, a, -1, worst, f};
    }
  return best;
}

const char* PrescaleName(Prescale p) {
  return RowOf(p).name;
}

std::optional<Prescale> ParsePrescale(const std::string& name) {
  for (const auto& r : kPrescales)
    if (name == r.name) return r.p;
  return std::nullopt;
}

double IdealZAtOne(const Design& d) {
  const int levels = d.chain.Length() - 1;
  double e = 0;
  for (int i = 1; i <= levels; ++i) e += std::ldexp(d.chain.shifts[i], levels - i);
  return std::exp2(-e / d.m());
}

double IdealAPrime(const Design& d, double a) {
  return a * IdealZAtOne(d) / (std::ldexp(1.0, d.chain.shifts[0]) * RowOf(d.prescale).factor);
}

double IdealC(const Design& d) {
  return IdealZAtOne(d) / std::ldexp(1.0, d.chain.shifts[0]);
}

int64_t EvalDesign(const Design& d, int64_t x, int64_t a, int64_t c, const Profile& p, int flag) {
  Prescale pre = d.low_prescale && flag == 0 ? *d.low_prescale : d.prescale;
  int64_t k = Mad(d, MadOperand(pre, x, p), a, c, p);
  for (size_t i = 1; i < d.chain.shifts.size(); ++i)
    k = FinishProduct((2 * k) * (2 * k), d.chain.shifts[i], false, p);
  return k;
}

std::optional<DesignResult> SearchDesign(const Design& d, const std::vector<double>& ns,
                                         const Profile& p, Diagnostics* diags,
                                         const DesignSearchOptions& o) {
  if (p.IsFloat() || ns.empty()) {
    Error(diags, "T050",
          fmt::format("expected a quantized profile and at least one n for a design search, "
                      "found profile '{}' and {} n",
                      p.name, ns.size()));
    return std::nullopt;
  }
  for (int s : d.chain.shifts)
    if (s < -1 || s > 3 || d.chain.Length() > 7 || d.chain.Length() < 1) {
      Error(diags, "T051",
            fmt::format("expected 1 to 7 shifts in [-1, 3] for design '{}', found chain {}", d.name,
                        ChainText(d.chain)));
      return std::nullopt;
    }
  const int64_t grid = p.grid_denominator;
  DesignResult r;
  r.design = d;
  std::vector<NState> states(ns.size());
  for (size_t i = 0; i < ns.size(); ++i) {
    states[i].targets = Targets(ns[i]);
    states[i].best.n = ns[i];
  }
  const std::vector<double> squares = SquaringTable(d, p);
  std::vector<int64_t> xs(256);
  for (int k = 0; k < 256; ++k) xs[k] = static_cast<int64_t>(TexelValue(k, p));
  std::vector<std::vector<double>> tables(d.low_prescale ? 2 : 1, std::vector<double>(256 * 256));
  // The mad operand per x for each regime (a split has two; index = flag).
  std::vector<std::vector<int64_t>> h1(d.low_prescale ? 2 : 1, std::vector<int64_t>(256));
  for (size_t f = 0; f < h1.size(); ++f)
    for (int k = 0; k < 256; ++k)
      h1[f][k] =
          MadOperand(d.low_prescale && f + 1 < h1.size() ? *d.low_prescale : d.prescale, xs[k], p);
  // The outputs over (A' texel, x) for one c (a count), one table per regime.
  auto fill = [&](int64_t c) {
    for (size_t f = 0; f < tables.size(); ++f)
      for (int a = 0; a < 256; ++a) {
        const int64_t av = static_cast<int64_t>(TexelValue(a, p));
        for (int k = 0; k < 256; ++k) tables[f][a * 256 + k] = squares[Mad(d, h1[f][k], av, c, p)];
      }
  };
  // Improves one n over every regime of the filled tables.
  auto improve = [&](int c_texel, NState* s) {
    for (size_t f = 0; f < tables.size(); ++f) {
      double before = s->best.error;
      Improve(tables[f], c_texel, s);
      if (s->best.error < before) s->best.flag = d.low_prescale ? static_cast<int>(f) : 1;
    }
  };
  auto reset = [&](double bound) {
    for (auto& s : states) s.best = {s.best.n, 0, -1, bound, 1};
  };
  auto worst_of = [&] {
    double worst = 0;
    for (const auto& s : states) worst = std::max(worst, s.best.error);
    return worst;
  };
  if (d.float_fit) {  // the article: c = K^(-1/m), A' = round(255 A K^(-1/m)), no search
    r.c = static_cast<int64_t>(ConstantValue(IdealC(d), p));
    fill(r.c);
    const std::vector<double>& table = tables.back();
    for (auto& s : states) {
      FitOutcome f = Fit(s.best.n, d.m());
      int a = f.fit ? static_cast<int>(std::lround(255 * IdealAPrime(d, f.fit->a))) : 255;
      s.best.a_texel = std::clamp(a, 0, 255);
      double worst = 0;
      for (int k = 0; k < 256; ++k)
        worst = std::max(worst, std::fabs(table[s.best.a_texel * 256 + k] - s.targets[k]));
      s.best.error = worst;
    }
    r.c_candidates = 1;
  } else if (d.texel_c) {
    reset(o.give_up);
    for (int ct = 0; ct < 256; ++ct) {
      fill(static_cast<int64_t>(TexelValue(ct, p)));
      for (auto& s : states) improve(ct, &s);
      ++r.c_candidates;
    }
  } else {
    // Shared c: every count on a 1/255 grid, else a window around the ideal; a c whose worst
    // case cannot beat the best so far is abandoned at the first n that shows it.
    int64_t lo = 0, hi = grid;
    if (grid > 255) {
      const int64_t c0 = static_cast<int64_t>(ConstantValue(IdealC(d), p));
      lo = std::max<int64_t>(0, c0 - o.c_window);
      hi = std::min<int64_t>(grid, c0 + o.c_window);
    }
    double best = o.give_up;
    std::vector<DesignEntry> best_entries;
    for (int64_t c = lo; c <= hi; ++c) {
      fill(c);
      ++r.c_candidates;
      double worst = 0;
      for (auto& s : states) {
        s.best = {s.best.n, 0, -1, best, 1};
        improve(-1, &s);
        worst = std::max(worst, s.best.error);
        if (worst >= best) break;
      }
      if (worst < best) {
        best = worst;
        r.c = c;
        best_entries.clear();
        for (const auto& s : states) best_entries.push_back(s.best);
      }
    }
    if (best_entries.empty()) {  // nothing beat give_up
      r.worst = o.give_up;
      return r;
    }
    for (size_t i = 0; i < states.size(); ++i) states[i].best = best_entries[i];
  }
  for (const auto& s : states) r.entries.push_back(s.best);
  r.worst = worst_of();
  return r;
}

namespace {
// One texel of TranslateForDesign: the article's own rounding for its float-fit design (as
// SearchDesign evaluates it), else the exhaustive best texel under c.
DesignEntry TexelFor(const Design& d, int64_t c, double n, const Profile& p) {
  if (!d.float_fit) return BestTexelFor(d, c, n, p);
  DesignEntry e;
  e.n = n;
  FitOutcome f = Fit(n, d.m());
  e.a_texel = std::clamp(
      f.fit ? static_cast<int>(std::lround(255 * IdealAPrime(d, f.fit->a))) : 255, 0, 255);
  return e;
}
}  // namespace

std::optional<DesignTexture> TranslateForDesign(const std::vector<float>& n, int width, int height,
                                                const Design& d, double n_lo, double n_hi,
                                                const Profile& p, Diagnostics* diags) {
  std::vector<double> ns;
  for (double v = std::ceil(n_lo); v <= n_hi; v += 1) ns.push_back(v);
  auto r = SearchDesign(d, ns, p, diags);
  if (!r) return std::nullopt;
  DesignTexture t;
  t.width = width;
  t.height = height;
  t.c = r->c;
  t.alpha.assign(n.size(), 0);
  if (d.low_prescale) t.flag.assign(n.size(), 0);
  std::map<float, DesignEntry> cache;
  for (size_t i = 0; i < n.size(); ++i) {
    if (!std::isfinite(n[i]) || n[i] < n_lo || n[i] > n_hi) {
      if (t.out_of_range++ == 0)
        t.first_out_of_range = {static_cast<int>(i % static_cast<size_t>(std::max(width, 1))),
                                static_cast<int>(i / static_cast<size_t>(std::max(width, 1)))};
      continue;
    }
    auto it = cache.find(n[i]);
    if (it == cache.end()) it = cache.emplace(n[i], TexelFor(d, r->c, n[i], p)).first;
    t.alpha[i] = static_cast<uint8_t>(it->second.a_texel);
    if (d.low_prescale) t.flag[i] = it->second.flag ? 255 : 0;
  }
  t.distinct_n = static_cast<int>(cache.size());
  return t;
}

std::vector<Design> EnumerateDesigns(const std::vector<int>& ms,
                                     const std::vector<Prescale>& prescales, bool texel_c,
                                     int max_shift, double n_max) {
  std::vector<Design> out;
  for (int m : ms) {
    auto levels = ChainLevels(m);
    if (!levels) continue;
    FitOutcome f = Fit(n_max, m);
    if (!f.fit) continue;
    const int count = *levels + 1;
    int combos = 1;
    for (int i = 0; i < count; ++i) combos *= max_shift + 1;
    for (Prescale pre : prescales)
      for (int code = 0; code < combos; ++code) {
        Design d;
        d.prescale = pre;
        d.texel_c = texel_c;
        for (int i = 0, v = code; i < count; ++i, v /= max_shift + 1)
          d.chain.shifts.push_back(v % (max_shift + 1));
        if (IdealAPrime(d, f.fit->a) > 1 || IdealC(d) > 1) continue;
        d.name = fmt::format("{}{}-{}", PrescaleName(pre), texel_c ? "-c" : "", ChainText(d.chain));
        d.summary = "enumerated";
        out.push_back(d);
      }
  }
  return out;
}

}  // namespace ps1x::power
