#include "power/table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "power/chain.h"
#include "power/quantize.h"

namespace ps1x::power {

namespace {

void Error(Diagnostics* d, const char* code, std::string message) {
  if (d) d->push_back({Severity::kError, code, "", {}, std::move(message)});
}

bool Fail(Diagnostics* diags, const Diagnostics& from) {
  if (diags) diags->insert(diags->end(), from.begin(), from.end());
  return false;
}

// The uniform form's two columns for one row.
bool AddUniform(TableRow* row, const ModifierChain& chain, const TableRequest& r,
                Diagnostics* diags) {
  auto q =
      OptimizeUniform(row->fit, chain, *r.profile, diags, r.optimize ? kDefaultConstantWindow : 0);
  if (!q) return false;
  row->float_fit_error = q->float_fit.error;
  row->a_prime = q->float_fit.a_prime;
  row->b_prime = q->float_fit.b_prime;
  row->optimized_error = q->optimized.error;
  row->optimized_a_prime = q->optimized.a_prime;
  row->optimized_b_prime = q->optimized.b_prime;
  return true;
}

// The per-pixel search of one m over its rows [first, end) that fit the chain.
bool AddPerPixel(PowerTable* t, size_t first, int m, const ModifierChain& chain,
                 const TableRequest& r, Diagnostics* diags) {
  std::vector<double> ns;
  for (size_t i = first; i < t->rows.size(); ++i)
    if (!t->rows[i].above_max_n) ns.push_back(t->rows[i].fit.n);
  if (ns.empty()) return true;
  auto q = r.optimize ? OptimizePerPixel(ns, chain, *r.profile, diags)
                      : OptimizePerPixel(ns, chain, *r.profile, diags, 0, 0);
  if (!q) return false;
  for (const auto& e : q->entries)
    for (size_t i = first; i < t->rows.size(); ++i) {
      TableRow& row = t->rows[i];
      if (row.fit.n != e.n || row.above_max_n) continue;
      row.float_fit_error = e.fit_error;
      row.fit_texel = e.fit_texel;
      row.c = q->c_fit;
      row.optimized_error = e.best_error;
      row.optimized_texel = e.best_texel;
      row.optimized_c = q->c_best;
    }
  t->worst.push_back({m, ns.front(), ns.back(), q->c_fit, q->worst_fit, q->c_best, q->worst_best});
  return true;
}

}  // namespace

std::optional<PowerTable> BuildPowerTable(const TableRequest& r, Diagnostics* diags) {
  if (!r.profile && (r.optimize || r.per_pixel)) {
    Error(diags, "T053", "expected --profile P with --optimize or --per-pixel, found none");
    return std::nullopt;
  }
  PowerTable t;
  if (r.profile && r.per_pixel && !r.profile->IsFloat()) {
    std::vector<double> integer_ns;
    for (double n : r.ns)
      if (n == std::floor(n) && n >= 1) integer_ns.push_back(n);
    if (!integer_ns.empty())
      for (const auto& design : NamedDesigns()) {
        auto d = SearchDesign(design, integer_ns, *r.profile, diags);
        if (!d) return std::nullopt;
        t.designs.push_back(*d);
      }
  }
  for (int m : r.ms) {
    std::optional<ModifierChain> chain;
    std::optional<MaxNResult> maxn;
    if (r.profile) {
      if (!ChainLevels(m)) {
        Error(diags, "T052",
              fmt::format("expected m a power of two in [1, 64] with --profile, found {}", m));
        return std::nullopt;
      }
      chain = UniformChain(m, 2);
      maxn = MaxN(*chain, diags);
      if (!maxn) return std::nullopt;
    }
    const size_t first = t.rows.size();
    for (double n : r.ns) {
      // In a list, m bounds the smallest usable n (the default lists pair n = 8 with m = 16); a
      // value no m of the list can use is rejected, as `pow fit` rejects it.
      if (n < m && n >= *std::min_element(r.ms.begin(), r.ms.end())) continue;
      FitOutcome f = Fit(n, m);
      if (!f.fit) {
        Fail(diags, f.diagnostics);
        return std::nullopt;
      }
      TableRow row;
      row.fit = *f.fit;
      row.quantized = r.profile.has_value();
      row.above_max_n = r.profile && n > maxn->max_n;
      if (row.quantized && !row.above_max_n && !r.per_pixel && !AddUniform(&row, *chain, r, diags))
        return std::nullopt;
      t.rows.push_back(row);
    }
    if (r.profile && r.per_pixel && !AddPerPixel(&t, first, m, *chain, r, diags))
      return std::nullopt;
  }
  return t;
}

}  // namespace ps1x::power
