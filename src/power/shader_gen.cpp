#include "power/shader_gen.h"

#include <fmt/format.h>

#include <cmath>

#include "power/chain_eval.h"
#include "power/fit.h"
#include "power/quantize.h"
#include "power/shader_text.h"

namespace ps1x::power {

namespace {

void Error(Diagnostics* d, const char* code, std::string message) {
  if (d) d->push_back({Severity::kError, code, "", {}, std::move(message)});
}

// One row per use: its name and what the generated header says it computes.
struct UseInfo {
  ShaderUse use;
  const char* name;
  const char* summary;
};
constexpr UseInfo kUses[] = {
    {ShaderUse::kPlain, "plain", "x = stage 0 red, r0 = x^n in every channel"},
    {ShaderUse::kPhong, "phong",
     "per-pixel Phong, the article's Listing 14 layout: I = KAmb LAmb + KDiff LDiff (N.L) + "
     "KSpec LSpec (N.H)^n"},
    {ShaderUse::kStep, "step",
     "smooth conditional: y = sat(x + 1 - threshold)^n, r0.rgb = lerp(low, high, y), r0.a = y"},
    {ShaderUse::kSpot, "spot",
     "spotlight cone falloff: r0.rgb = light N.L (L.axis)^n, r0.a = (L.axis)^n"},
};

const UseInfo& InfoOf(ShaderUse use) {
  for (const auto& row : kUses)
    if (row.use == use) return row;
  return kUses[0];
}

struct ChainRegs {
  std::string t;           // register the chain writes (.a)
  std::string x;           // the x source, a scalar: "r0.a" or "r0.r"
  std::string a_tex;       // per-pixel: the register whose alpha holds A'
  std::string c_a;         // per-pixel: c (K^(-1/m)); uniform: A'
  std::string c_b;         // uniform: B'
  bool last_full = false;  // the last instruction writes every channel (r0 = x^n)
};

// The power chain (docs/technique.md 3-4): the mad with _sat (max(., 0), squaring a negative value
// would make it positive), then the squarings, each with its own shift.
std::vector<Line> ChainLines(const ModifierChain& chain, bool per_pixel, const ChainRegs& r) {
  std::vector<Line> lines;
  const int count = chain.Length();
  for (int i = 0; i < count; ++i) {
    bool last = i + 1 == count;
    std::string dst = r.t + (last && r.last_full ? "" : ".a");
    std::string op =
        (i == 0 ? "mad" : "mul") + ShiftSuffix(chain.shifts[i]) + (i == 0 ? "_sat" : "");
    if (i == 0 && per_pixel)
      lines.push_back({fmt::format("{} {}, -{}.a, 1-{}, {}.a", op, dst, r.a_tex, r.x, r.c_a),
                       "z = c - A'(1 - x), saturated (docs/technique.md 4)"});
    else if (i == 0)
      lines.push_back({fmt::format("{} {}, {}, {}.a, {}.a", op, dst, r.x, r.c_a, r.c_b),
                       "z = A' x + B', saturated"});
    else
      lines.push_back({fmt::format("{} {}, {}.a, {}.a", op, dst, r.t, r.t),
                       fmt::format("z^{}{}", 1 << i, last ? " scaled by K: ~ x^n" : "")});
  }
  return lines;
}

// Uniform n: the fit and the def constants A', B' (float fit or optimized), into g.
bool UniformConstantsInto(const ShaderOptions& o, const ModifierChain& chain,
                          const MaxNResult& maxn_r, GeneratedShader* gp,
                          std::optional<PowerFit>* fit_out, Diagnostics* diags) {
  const Profile& p = o.profile;
  const MaxNResult* maxn = &maxn_r;
  GeneratedShader& g = *gp;
  std::optional<PowerFit>& fit = *fit_out;
  double n = *o.n;
  if (!std::isfinite(n) || n < o.m || n > maxn->max_n) {
    Error(diags, "T040",
          fmt::format("expected n in [m, MaxN] = [{}, {:.4f}] for chain {}, found {}", o.m,
                      maxn->max_n, ChainText(chain), n));
    return false;
  }
  FitOutcome f = Fit(n, o.m);
  if (!f.fit) {
    if (diags) diags->insert(diags->end(), f.diagnostics.begin(), f.diagnostics.end());
    return false;
  }
  fit = f.fit;
  auto q = OptimizeUniform(*fit, chain, p, diags, o.optimize ? kDefaultConstantWindow : 0);
  if (!q) return false;
  g.fit_error = fit->max_error;
  g.float_fit_quantized_error = q->float_fit.error;
  const UniformConstants& chosen = o.optimize ? q->optimized : q->float_fit;
  g.quantized_error = chosen.error;
  g.a_prime = chosen.a_prime;
  g.b_prime = chosen.b_prime;
  if (o.optimize && !p.IsFloat()) {
    g.a_prime = DefValueForCount(static_cast<int64_t>(ConstantValue(chosen.a_prime, p)), p);
    g.b_prime = DefValueForCount(static_cast<int64_t>(ConstantValue(chosen.b_prime, p)), p);
  }
  return true;
}

// Per-pixel n: the shared c (K^(-1/m) or optimized over the range) and its errors, into g.
bool PerPixelConstantsInto(const ShaderOptions& o, const ModifierChain& chain,
                           const MaxNResult& maxn_r, GeneratedShader* gp,
                           std::vector<std::string>* notes_out, Diagnostics* diags) {
  const Profile& p = o.profile;
  const MaxNResult* maxn = &maxn_r;
  GeneratedShader& g = *gp;
  std::vector<std::string>& notes = *notes_out;
  double lo = o.n_min > 0 ? o.n_min : o.m, hi = o.n_max > 0 ? o.n_max : maxn->max_n;
  if (!(lo >= o.m && hi <= maxn->max_n && lo <= hi)) {
    Error(diags, "T040",
          fmt::format("expected the per-pixel n range inside [m, MaxN] = [{}, {:.4f}], "
                      "found [{}, {}]",
                      o.m, maxn->max_n, lo, hi));
    return false;
  }
  const std::vector<double> ns = PerPixelExponents(lo, hi, o.n_step);
  PrefetchFits(ns, o.m);
  auto q = o.optimize ? OptimizePerPixel(ns, chain, p, diags)
                      : OptimizePerPixel(ns, chain, p, diags, 0, 0);
  if (!q) return false;
  g.c = o.optimize && !p.IsFloat()
            ? DefValueForCount(static_cast<int64_t>(ConstantValue(q->c_best, p)), p)
            : q->c_fit;
  g.float_fit_quantized_error = q->worst_fit;
  g.quantized_error = o.optimize ? q->worst_best : q->worst_fit;
  for (const auto& e : q->entries) g.fit_error = std::max(g.fit_error, e.exact_error);
  if (o.optimize)
    notes.push_back(
        "A' texels must come from the same search (`ps1x pow texture` with the "
        "same --profile and --optimize) for this c to pay off");
  return true;
}

// The registers, defs, texture lines and slots of one shader while its layout is built.
struct Layout {
  const ShaderOptions& o;
  const ModifierChain& chain;
  bool per_pixel;
  bool v14;
  std::vector<Line> tex_lines;
  std::vector<Def> defs;
  std::vector<Slot> slots;
  ChainRegs regs;
  // Register names: ps.1.1-1.3 sample into t#, ps.1.4 into r# with texld (docs/hardware.md 5).
  std::string Tex(int s) const { return fmt::format("{}{}", v14 ? "r" : "t", s); }
  void Sample(int s, const char* what) {
    tex_lines.push_back(
        {v14 ? fmt::format("texld r{}, t{}", s, s) : fmt::format("tex t{}", s), what});
  }
  // plain: x from stage 0 red, x^n in r0; step: lerp by sat(x + 1 - threshold)^n.
  bool PlainOrStep(Diagnostics* diags);
  // The article's Listing 14 layout (docs/technique.md 5).
  void Phong();
  // Spotlight cone falloff times the diffuse term.
  bool Spot(Diagnostics* diags);
};

bool Layout::PlainOrStep(Diagnostics* diags) {
  const std::string red_note = "x = t0.r in every channel (ps.1.1-1.3 have no .r selector, 6.4)";
  Sample(0, "x in red");
  if (per_pixel) Sample(1, "A' in alpha (ps1x pow texture)");
  regs.t = "r0";
  regs.a_tex = Tex(1);
  regs.x = v14 ? "r0.r" : "r0.a";
  if (!v14) {
    defs.push_back({2, {1, 0, 0, 0}, "selects red"});
    Alone(&slots, {{"dp3 r0, t0, c2", red_note}});
  }
  if (o.use == ShaderUse::kPlain) {
    regs.last_full = true;
    Alone(&slots, ChainLines(chain, per_pixel, regs));
    return true;
  }
  if (!(o.threshold > 0 && o.threshold <= 1)) {
    Error(diags, "T042", fmt::format("expected a threshold in (0, 1], found {}", o.threshold));
    return false;
  }
  defs.push_back({3, {0, 0, 0, 1 - o.threshold}, "a = 1 - threshold"});
  defs.push_back({4, {o.high[0], o.high[1], o.high[2], 1}, "colour at and above the threshold"});
  defs.push_back({5, {o.low[0], o.low[1], o.low[2], 0}, "colour well below it"});
  Alone(&slots, {{fmt::format("add_sat r0.a, {}, c3.a", regs.x),
                  "u = sat(x + 1 - threshold): 1 from the threshold up"}});
  regs.x = "r0.a";
  Alone(&slots, ChainLines(chain, per_pixel, regs));
  Alone(&slots, {{"lrp r0.rgb, r0.a, c4, c5", "u^n selects between the colours"}});
  return true;
}

void Layout::Phong() {
  Sample(0, per_pixel ? "normal map (rgb, 0.5(N+1)) and A' (alpha)" : "normal map (rgb)");
  Sample(1, "diffuse colour KDiff");
  Sample(2, "specular colour KSpec");
  const std::string h = v14 ? "r4" : "r1", acc = v14 ? "r3" : "r0", spec = v14 ? "r2" : "r1",
                    n = Tex(0);
  defs[0].v = {o.ambient[0], o.ambient[1], o.ambient[2], defs[0].v[3]};
  defs[0].comment = std::string("rgb = KAmb LAmb, ") + defs[0].comment;
  if (!per_pixel) {  // B' moves to c3: c1 and c2 are the article's LDiff and LSpec
    defs[1].reg = 3;
    regs.c_b = "c3";
  }
  defs.push_back({1, {o.diffuse[0], o.diffuse[1], o.diffuse[2], 0}, "LDiff"});
  defs.push_back({2, {o.specular[0], o.specular[1], o.specular[2], 0}, "LSpec"});
  regs.t = h;
  regs.x = h + ".a";
  regs.a_tex = n;
  Alone(&slots, {{fmt::format("dp3_sat {}, {}_bx2, v1_bx2", h, n),
                  "N.H in every channel (v1 = 0.5(H+1)); its alpha feeds the chain"}});
  std::vector<Line> vec = {
      {fmt::format("dp3_sat {}.rgb, {}_bx2, v0_bx2", acc, n), "N.L (v0 = 0.5(L+1))"},
      {fmt::format("mul {}.rgb, {}, c1", acc, acc), "LDiff (N.L)"},
      {fmt::format("mul {}.rgb, {}, {}", acc, acc, Tex(1)), "KDiff LDiff (N.L)"},
      {fmt::format("mul {}.rgb, {}, c2", spec, Tex(2)), "KSpec LSpec"}};
  auto block = Pair(vec, ChainLines(chain, per_pixel, regs));
  slots.insert(slots.end(), block.begin(), block.end());
  Alone(&slots,
        {{fmt::format("mad {}.rgb, {}, {}.a, {}", acc, spec, h, acc), "+ KSpec LSpec (N.H)^n"}});
  slots.push_back({Line{fmt::format("add r0.rgb, {}, c0", acc), "+ KAmb LAmb"},
                   Line{fmt::format("mov r0.a, {}.a", h), "(N.H)^n, for inspection"}});
}

bool Layout::Spot(Diagnostics* diags) {
  Sample(0, per_pixel ? "normal map (rgb, 0.5(N+1)) and A' (alpha)" : "normal map (rgb)");
  double len = std::sqrt(o.spot_axis[0] * o.spot_axis[0] + o.spot_axis[1] * o.spot_axis[1] +
                         o.spot_axis[2] * o.spot_axis[2]);
  if (!(len > 0) || !std::isfinite(len)) {
    Error(diags, "T042", "expected a non-zero spot axis, found (0, 0, 0)");
    return false;
  }
  const std::string cone = v14 ? "r4" : "r0", diff = v14 ? "r5" : "r1";
  defs.push_back({2, {o.light[0], o.light[1], o.light[2], 0}, "light colour"});
  defs.push_back({3,
                  {o.spot_axis[0] / len, o.spot_axis[1] / len, o.spot_axis[2] / len, 0},
                  "spot axis, surface-to-light direction (normalized)"});
  regs.t = cone;
  regs.x = cone + ".a";
  regs.a_tex = Tex(0);
  Alone(&slots, {{fmt::format("dp3_sat {}, v0_bx2, c3", cone),
                  "cos(angle to the axis) in every channel (v0 = 0.5(L+1))"}});
  std::vector<Line> vec = {{fmt::format("dp3_sat {}.rgb, {}_bx2, v0_bx2", diff, Tex(0)), "N.L"},
                           {fmt::format("mul {}.rgb, {}, c2", diff, diff), "light N.L"}};
  auto block = Pair(vec, ChainLines(chain, per_pixel, regs));
  slots.insert(slots.end(), block.begin(), block.end());
  if (v14)
    slots.push_back({Line{fmt::format("mul r0.rgb, {}, {}.a", diff, cone), "times the falloff"},
                     Line{fmt::format("mov r0.a, {}.a", cone), "the falloff"}});
  else
    Alone(&slots, {{fmt::format("mul r0.rgb, {}, {}.a", diff, cone), "times the falloff"}});
  return true;
}

}  // namespace

std::optional<ShaderUse> ParseShaderUse(const std::string& name) {
  for (const auto& row : kUses)
    if (name == row.name) return row.use;
  return std::nullopt;
}

const char* ShaderUseName(ShaderUse use) {
  return InfoOf(use).name;
}

std::vector<double> PerPixelExponents(double lo, double hi, double step) {
  std::vector<double> ns;
  for (double n = std::ceil(lo); n <= hi; n += step > 0 ? step : 1) ns.push_back(n);
  if (ns.empty() || ns.front() != lo) ns.insert(ns.begin(), lo);
  if (ns.back() != hi) ns.push_back(hi);
  return ns;
}

const char* ShaderUseSummary(ShaderUse use) {
  return InfoOf(use).summary;
}

std::optional<GeneratedShader> GeneratePowerShader(const ShaderOptions& o, Diagnostics* diags) {
  if (!o.design.empty()) return GenerateDesignShader(o, diags);
  const Profile& p = o.profile;
  ModifierChain chain = o.chain.shifts.empty() ? UniformChain(o.m, 2) : o.chain;
  if (!ChainLevels(o.m) || chain.m() != o.m) {
    Error(diags, "T042",
          fmt::format("expected m a power of two in [1, 64] matching the chain ({} shifts), "
                      "found m = {}",
                      chain.Length(), o.m));
    return std::nullopt;
  }
  GeneratedShader g;
  // ps.1.4 where the profile runs it (the .r selector saves nv2x's dp3), else ps.1.1.
  g.version = o.version != 0 ? o.version : p.Runs(14) ? 14 : 11;
  if (!p.Runs(g.version)) {
    Error(diags, "T042",
          fmt::format("expected a version profile '{}' runs, found ps.{}.{}", p.name,
                      g.version / 10, g.version % 10));
    return std::nullopt;
  }
  if (chain.MaxShift() >= 3 && g.version < 14) {
    Error(diags, "T042",
          fmt::format("expected _x2/_x4 shifts for ps.{}.{} (_x8 is ps.1.4 only, "
                      "docs/hardware.md 6.2), found chain {}",
                      g.version / 10, g.version % 10, ChainText(chain)));
    return std::nullopt;
  }
  auto maxn = MaxN(chain, diags);
  if (!maxn) return std::nullopt;
  g.max_n = maxn->max_n;
  const bool per_pixel = !o.n.has_value();
  const bool v14 = g.version >= 14;

  // Constants and their quantized errors.
  std::optional<PowerFit> fit;
  std::vector<std::string> notes;
  if (per_pixel ? !PerPixelConstantsInto(o, chain, *maxn, &g, &notes, diags)
                : !UniformConstantsInto(o, chain, *maxn, &g, &fit, diags))
    return std::nullopt;

  Layout l{o, chain, per_pixel, v14, {}, {}, {}, {}};
  l.regs.c_a = "c0";
  l.regs.c_b = "c1";
  if (per_pixel)
    l.defs.push_back(
        {0, {0, 0, 0, g.c}, "a = K^(-1/m), shared by every pixel (docs/technique.md 4)"});
  else {
    l.defs.push_back({0, {0, 0, 0, g.a_prime}, "a = A' = A K^(-1/m)"});
    l.defs.push_back({1, {0, 0, 0, g.b_prime}, "a = B' = B K^(-1/m)"});
  }
  if (o.use == ShaderUse::kPhong)
    l.Phong();
  else if (!(o.use == ShaderUse::kSpot ? l.Spot(diags) : l.PlainOrStep(diags)))
    return std::nullopt;
  const std::vector<Slot>& slots = l.slots;
  const std::vector<Line>& tex_lines = l.tex_lines;
  const std::vector<Def>& defs = l.defs;

  g.arithmetic_slots = static_cast<int>(slots.size());
  g.texture_stages = static_cast<int>(tex_lines.size());
  const int stage_limit = v14 ? 6 : 4;
  if (g.arithmetic_slots > 8 || g.texture_stages > stage_limit) {
    Error(
        diags, "T041",
        fmt::format("expected at most 8 arithmetic slots and {} texture stages "
                    "(docs/hardware.md 1), found {} and {} for --use {} with m = {}",
                    stage_limit, g.arithmetic_slots, g.texture_stages, ShaderUseName(o.use), o.m));
    return std::nullopt;
  }

  // Text.
  std::vector<std::string> header = {
      fmt::format("Generated by `ps1x pow shader`: {}", InfoOf(o.use).summary),
      fmt::format("x^n ~= max(A x + B, 0)^m with m = {}, chain {} (K = 2^{:g}, K^(-1/m) = "
                  "{:.6f}), MaxN = {:.3f}",
                  o.m, ChainText(chain), maxn->log2_k, maxn->k_inv_root, maxn->max_n)};
  if (fit)
    header.push_back(fmt::format(
        "n = {:g}: A = {:.6f}, B = {:.6f}, k = {:.6f}, fit error {:.6f} (exact arithmetic)", fit->n,
        fit->a, fit->b, fit->k, fit->max_error));
  else
    header.push_back(
        fmt::format("per-pixel n in [{:g}, {:g}] (A' from a texture alpha); worst fit error {:.6f}",
                    o.n_min > 0 ? o.n_min : o.m, o.n_max > 0 ? o.n_max : maxn->max_n, g.fit_error));
  header.push_back(
      fmt::format("profile {}: max error on the 256 8-bit inputs x, float-fit constants {:.6f}{}{}",
                  p.name, g.float_fit_quantized_error,
                  o.optimize ? fmt::format(", optimized constants {:.6f}", g.quantized_error) : "",
                  per_pixel ? " (worst over n)" : ""));
  header.insert(header.end(), notes.begin(), notes.end());
  std::string t = PrintShader(header, g.version, defs, tex_lines, slots);
  g.text = t;
  return g;
}

}  // namespace ps1x::power
