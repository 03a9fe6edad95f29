#include "power/quantize.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "power/chain_eval.h"

namespace ps1x::power {

namespace {

void Error(Diagnostics* d, const char* code, std::string message) {
  if (d) d->push_back({Severity::kError, code, "", {}, std::move(message)});
}

// x^n at the 256 texel values, in double (the reference the chain is judged against).
std::vector<double> Targets(double n) {
  std::vector<double> t(256);
  for (int k = 0; k < 256; ++k) t[k] = std::pow(k / 255.0, n);
  return t;
}

// Max error of one constant choice, giving up once it exceeds `bound` (search pruning).
template <class Eval>
double MaxError(const std::vector<double>& targets, const Profile& p, double bound,
                const Eval& eval) {
  double worst = 0;
  for (int k = 0; k < 256; ++k) {
    double e = std::fabs(RealValue(eval(TexelValue(k, p)), p) - targets[k]);
    if (e > worst) {
      worst = e;
      if (worst > bound) break;
    }
  }
  return worst;
}

int Grid(const Profile& p) {
  return p.IsFloat() ? 0 : p.grid_denominator;
}

}  // namespace

double UniformChainError(double n, double a_prime, double b_prime, const ModifierChain& chain,
                         const Profile& p) {
  const double a = ConstantValue(a_prime, p), b = ConstantValue(b_prime, p);
  return MaxError(Targets(n), p, HUGE_VAL,
                  [&](double x) { return EvalUniformChain(x, a, b, chain, p); });
}

double PerPixelChainError(double n, int a_texel, double c, const ModifierChain& chain,
                          const Profile& p) {
  const double a = TexelValue(a_texel, p), cv = ConstantValue(c, p);
  return MaxError(Targets(n), p, HUGE_VAL,
                  [&](double x) { return EvalPerPixelChain(x, a, cv, chain, p); });
}

std::optional<UniformQuantization> OptimizeUniform(const PowerFit& fit, const ModifierChain& chain,
                                                   const Profile& p, Diagnostics* diags,
                                                   int window) {
  const double s = KInvRoot(chain);
  UniformQuantization q;
  q.n = fit.n;
  q.m = fit.m;
  q.exact_error = fit.max_error;
  q.window = p.IsFloat() ? 0 : window;
  const double a_prime = fit.a * s, b_prime = fit.b * s;
  if (chain.m() != fit.m || a_prime > 1 || b_prime < -1) {
    Error(diags, "T020",
          fmt::format("expected A' = A K^(-1/m) in [0,1] and B' in [-1,1] for chain {} "
                      "(m = {}), found A' = {:.6g}, B' = {:.6g} for n = {}",
                      ChainText(chain), chain.m(), a_prime, b_prime, fit.n));
    return std::nullopt;
  }
  const std::vector<double> targets = Targets(fit.n);
  auto error_of = [&](double a_value, double b_value, double bound) {
    return MaxError(targets, p, bound,
                    [&](double x) { return EvalUniformChain(x, a_value, b_value, chain, p); });
  };
  q.float_fit.a_prime = a_prime;
  q.float_fit.b_prime = b_prime;
  const double a_fit = ConstantValue(a_prime, p), b_fit = ConstantValue(b_prime, p);
  q.float_fit.error = error_of(a_fit, b_fit, HUGE_VAL);
  q.optimized = q.float_fit;
  if (p.IsFloat()) return q;  // def constants are floats: nothing to round, nothing to search
  const int d = Grid(p);
  for (int da = -window; da <= window; ++da) {
    double a_value = a_fit + da;
    if (a_value < -d || a_value > d) continue;
    for (int db = -window; db <= window; ++db) {
      double b_value = b_fit + db;
      if (b_value < -d || b_value > d) continue;
      double e = error_of(a_value, b_value, q.optimized.error);
      if (e < q.optimized.error) {
        q.optimized.error = e;
        q.optimized.a_prime = a_value / d;
        q.optimized.b_prime = b_value / d;
      }
    }
  }
  return q;
}

std::optional<PerPixelQuantization> OptimizePerPixel(const std::vector<double>& ns,
                                                     const ModifierChain& chain, const Profile& p,
                                                     Diagnostics* diags, int c_window,
                                                     int texel_window) {
  if (ns.empty()) {
    Error(diags, "T021", "expected at least one exponent n for the per-pixel search, found none");
    return std::nullopt;
  }
  auto maxn = MaxN(chain, diags);
  if (!maxn) return std::nullopt;
  PerPixelQuantization q;
  q.m = chain.m();
  q.c_fit = KInvRoot(chain);
  struct NInfo {
    double n;
    int fit_texel;
    double exact_error;
    std::vector<double> targets;
  };
  std::vector<NInfo> info;
  for (double n : ns) {
    FitOutcome f = Fit(n, q.m);
    if (!f.fit || n > maxn->max_n) {
      Error(diags, "T021",
            fmt::format("expected every n in [{}, {:.4f}] (m = {}, chain {}), found n = {}", q.m,
                        maxn->max_n, q.m, ChainText(chain), n));
      return std::nullopt;
    }
    int texel = static_cast<int>(std::lround(255.0 * f.fit->a * q.c_fit));
    info.push_back({n, std::clamp(texel, 0, 255), f.fit->max_error, Targets(n)});
  }
  // chain(x, a) for one c over all texels a and inputs x: the chain does not depend on n.
  std::vector<double> table(256 * 256);
  auto fill = [&](double c_value) {
    for (int a = 0; a < 256; ++a) {
      double av = TexelValue(a, p);
      for (int k = 0; k < 256; ++k)
        table[a * 256 + k] =
            RealValue(EvalPerPixelChain(TexelValue(k, p), av, c_value, chain, p), p);
    }
  };
  auto error_at = [&](const NInfo& ni, int a, double bound) {
    double worst = 0;
    for (int k = 0; k < 256 && worst <= bound; ++k)
      worst = std::max(worst, std::fabs(table[a * 256 + k] - ni.targets[k]));
    return worst;
  };
  // For one c: the best texel per n (float-fit texel first, so ties keep it) and the worst case.
  auto best_for_c = [&](std::vector<int>* texels, std::vector<double>* errors, double give_up) {
    double worst = 0;
    for (size_t i = 0; i < info.size(); ++i) {
      int best = info[i].fit_texel;
      double best_e = error_at(info[i], best, HUGE_VAL);
      for (int a = std::max(0, info[i].fit_texel - texel_window);
           a <= std::min(255, info[i].fit_texel + texel_window); ++a) {
        double e = error_at(info[i], a, best_e);
        if (e < best_e) {
          best_e = e;
          best = a;
        }
      }
      (*texels)[i] = best;
      (*errors)[i] = best_e;
      worst = std::max(worst, best_e);
      if (worst >= give_up) return worst;
    }
    return worst;
  };
  const double c_fit_value = ConstantValue(q.c_fit, p);
  fill(c_fit_value);
  q.entries.resize(info.size());
  for (size_t i = 0; i < info.size(); ++i) {
    auto& e = q.entries[i];
    e.n = info[i].n;
    e.exact_error = info[i].exact_error;
    e.fit_texel = info[i].fit_texel;
    e.fit_error = error_at(info[i], e.fit_texel, HUGE_VAL);
    q.worst_fit = std::max(q.worst_fit, e.fit_error);
  }
  std::vector<int> texels(info.size()), best_texels(info.size());
  std::vector<double> errors(info.size()), best_errors(info.size());
  double best_c_value = c_fit_value;
  q.worst_best = best_for_c(&best_texels, &best_errors, HUGE_VAL);
  const int window = p.IsFloat() ? 0 : c_window;
  for (int dc = -window; dc <= window; ++dc) {
    double c_value = c_fit_value + dc;
    if (dc == 0 || c_value < 1 || c_value > Grid(p)) continue;
    fill(c_value);
    double worst = best_for_c(&texels, &errors, q.worst_best);
    if (worst < q.worst_best) {
      q.worst_best = worst;
      best_c_value = c_value;
      best_texels = texels;
      best_errors = errors;
    }
  }
  q.c_best = p.IsFloat() ? best_c_value : best_c_value / Grid(p);
  for (size_t i = 0; i < info.size(); ++i) {
    q.entries[i].best_texel = best_texels[i];
    q.entries[i].best_error = best_errors[i];
  }
  return q;
}

}  // namespace ps1x::power
