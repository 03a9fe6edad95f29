// Generated shaders for the designs of design.h: the constants from the exhaustive search, the
// alpha-pipe program of the design, and the layout (plain, or the article's Phong with the
// ambient folded into the diffuse mad so that a six-instruction chain fits ps.1.1's 8 slots).
#include <fmt/format.h>

#include <cmath>

#include "power/chain_eval.h"
#include "power/design.h"
#include "power/shader_gen.h"
#include "power/shader_text.h"

namespace ps1x::power {

namespace {

void Error(Diagnostics* d, const char* code, std::string message) {
  if (d) d->push_back({Severity::kError, code, "", {}, std::move(message)});
}

// Where the design's inputs live in a layout.
struct DesignRegs {
  std::string x;      // N.H or x, replicated in rgb: read as .b by the alpha pipe
  std::string a_tex;  // register whose alpha holds A'
  std::string flag;   // split: register whose alpha holds the regime flag
  std::string c;      // "c0.a"
};

// The alpha-pipe program after x is known, and the flag move that co-issues with x's dp3.
struct DesignLines {
  std::optional<Line> flag;
  std::vector<Line> alpha;
};

DesignLines AlphaProgram(const Design& d, const DesignRegs& r) {
  DesignLines out;
  const std::string one_minus_x = "1-" + r.x + ".b";
  std::string operand;  // the mad's second operand
  if (d.low_prescale) {
    out.flag = Line{fmt::format("mov r0.a, {}.a", r.flag), "regime flag (cnd reads r0.a)"};
    // The flag's register is free once copied: it holds the prescaled operand.
    out.alpha.push_back(
        {fmt::format("mov_x4_sat {}.a, {}", r.flag, one_minus_x), "v = sat(4 (1 - x)), exact"});
    out.alpha.push_back({fmt::format("cnd r1.a, r0.a, {}.a, {}", r.flag, one_minus_x),
                         "flag: 4 (1 - x) for high n, else 1 - x"});
    operand = "r1.a";
  } else if (d.prescale == Prescale::kBias2) {
    out.alpha.push_back(
        {fmt::format("mov_x2_sat r1.a, {}_bias.b", r.x), "w = sat(2 (x - 1/2)), exact"});
    operand = "1-r1.a";
  } else if (d.prescale == Prescale::kInv4) {
    out.alpha.push_back({fmt::format("mov_x4_sat r1.a, {}", one_minus_x), "v = sat(4 (1 - x))"});
    operand = "r1.a";
  } else {
    operand = one_minus_x;
  }
  out.alpha.push_back({fmt::format("mad{}_sat r1.a, -{}.a, {}, {}", ShiftSuffix(d.chain.shifts[0]),
                                   r.a_tex, operand, r.c),
                       "z = c - A' v, saturated"});
  for (size_t i = 1; i < d.chain.shifts.size(); ++i)
    out.alpha.push_back(
        {fmt::format("mul{} r1.a, r1.a, r1.a", ShiftSuffix(d.chain.shifts[i])),
         fmt::format("z^{}{}", 1 << i, i + 1 == d.chain.shifts.size() ? " scaled: ~ x^n" : "")});
  return out;
}

}  // namespace

std::optional<GeneratedShader> GenerateDesignShader(const ShaderOptions& o, Diagnostics* diags) {
  const Design* d = FindDesign(o.design);
  if (!d || d->texel_c || o.n || (o.use != ShaderUse::kPlain && o.use != ShaderUse::kPhong)) {
    Error(diags, "T043",
          fmt::format("expected --per-pixel --use plain or phong with a design named in `ps1x "
                      "pow table --per-pixel` (or best), found design '{}' with --use {}",
                      o.design, ShaderUseName(o.use)));
    return std::nullopt;
  }
  const Profile& p = o.profile;
  if (!p.Runs(11)) {
    Error(diags, "T042", fmt::format("expected a profile that runs ps.1.1, found '{}'", p.name));
    return std::nullopt;
  }
  // Constants: the exhaustive search over the integer n of the range.
  const double lo = o.n_min > 0 ? o.n_min : 8, hi = o.n_max > 0 ? o.n_max : 116;
  std::vector<double> ns;
  for (double n = std::ceil(lo); n <= hi; n += 1) ns.push_back(n);
  auto r = SearchDesign(*d, ns, p, diags);
  if (!r) return std::nullopt;
  GeneratedShader g;
  g.version = 11;
  g.design = d->name;
  g.c_count = r->c;
  g.c = DefValueForCount(r->c, p);
  g.quantized_error = r->worst;
  g.float_fit_quantized_error = r->worst;
  g.max_n = hi;

  std::vector<Def> defs = {{0, {0, 0, 0, g.c}, "a = c, from the exhaustive search"}};
  std::vector<Line> tex;
  std::vector<Slot> slots;
  DesignRegs regs{"r1", "", "", "c0.a"};
  if (o.use == ShaderUse::kPlain) {
    tex = {{"tex t0", "x in red"},
           {"tex t1", "A' in alpha (ps1x pow texture --design)"},
           {"tex t2", d->low_prescale ? "regime flag in alpha" : "unused by this design"}};
    if (!d->low_prescale) tex.pop_back();
    regs.a_tex = "t1";
    regs.flag = "t2";
    defs.push_back({2, {1, 0, 0, 0}, "selects red"});
    DesignLines dl = AlphaProgram(*d, regs);
    slots.push_back({Line{"dp3 r1.rgb, t0, c2", "x in rgb (ps.1.1 has no .r selector)"}, dl.flag});
    Alone(&slots, dl.alpha);
    slots.push_back({Line{"mov r0, r1.a", "x^n in every channel"}, std::nullopt});
  } else {
    tex = {{"tex t0", "normal map (rgb, 0.5(N+1)) and A' (alpha)"},
           {"tex t1", d->low_prescale ? "diffuse colour KDiff (rgb), regime flag (alpha)"
                                      : "diffuse colour KDiff"},
           {"tex t2", "specular colour KSpec"}};
    regs.a_tex = "t0";
    regs.flag = "t1";
    defs[0].v = {o.ambient[0], o.ambient[1], o.ambient[2], g.c};
    defs[0].comment = "rgb = KAmb LAmb, " + defs[0].comment;
    defs.push_back({1, {o.diffuse[0], o.diffuse[1], o.diffuse[2], 0}, "LDiff"});
    defs.push_back({2, {o.specular[0], o.specular[1], o.specular[2], 0}, "LSpec"});
    DesignLines dl = AlphaProgram(*d, regs);
    slots.push_back(
        {Line{"dp3_sat r1.rgb, t0_bx2, v1_bx2", "N.H in rgb (v1 = 0.5(H+1)); .b feeds the chain"},
         dl.flag});
    // r1.rgb is rewritten by the fourth vector line, after the chain's last read of x.
    std::vector<Line> vec = {{"dp3_sat r0.rgb, t0_bx2, v0_bx2", "N.L (v0 = 0.5(L+1))"},
                             {"mul r0.rgb, r0, t1", "KDiff (N.L)"},
                             {"mad r0.rgb, r0, c1, c0", "LDiff KDiff (N.L) + KAmb LAmb"},
                             {"mul r1.rgb, t2, c2", "KSpec LSpec"}};
    auto block = Pair(vec, dl.alpha);
    slots.insert(slots.end(), block.begin(), block.end());
    slots.push_back({Line{"mad r0.rgb, r1, r1.a, r0", "+ KSpec LSpec (N.H)^n"},
                     Line{"mov r0.a, r1.a", "(N.H)^n, for inspection"}});
  }
  g.arithmetic_slots = static_cast<int>(slots.size());
  g.texture_stages = static_cast<int>(tex.size());
  if (g.arithmetic_slots > 8) {
    Error(diags, "T041",
          fmt::format("expected at most 8 arithmetic slots (docs/hardware.md 1), found {} for "
                      "design {} with --use {}",
                      g.arithmetic_slots, d->name, ShaderUseName(o.use)));
    return std::nullopt;
  }
  std::vector<std::string> header = {
      fmt::format("Generated by `ps1x pow shader --design {}`: {}", d->name,
                  ShaderUseSummary(o.use)),
      fmt::format("design {}: {}", d->name, d->summary),
      fmt::format("x^n ~= max(A x + B, 0)^m with m = {}; per-pixel n in [{:g}, {:g}]", d->m(), lo,
                  hi),
      fmt::format("profile {}: worst max error over n on the 256 8-bit inputs x {:.6f} "
                  "(exhaustive search: c = {}/{})",
                  p.name, r->worst, r->c, p.grid_denominator),
      "A' texels (and the flag) must come from `ps1x pow texture --design` with the same "
      "--profile"};
  g.text = PrintShader(header, g.version, defs, tex, slots);
  return g;
}

}  // namespace ps1x::power
