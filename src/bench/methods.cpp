#include "bench/methods.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <optional>

#include "asm/parser.h"
#include "bench/measure.h"
#include "bench/successive.h"
#include "power/chain.h"
#include "power/design.h"
#include "power/quantize.h"
#include "power/shader_gen.h"
#include "power/translate.h"
#include "reference/interpreter.h"
#include "validate/validate.h"

namespace ps1x::bench {

namespace {

struct FamilyRow {
  Family family;
  const char* name;
};
constexpr FamilyRow kFamilies[] = {
    {Family::kExact, "exact"},            // native float pow
    {Family::kApprox, "approx"},          // the article's technique
    {Family::kLut1d, "lut1d"},            // 1D table, dependent read
    {Family::kLut2d, "lut2d"},            // 2D table (x, n), dependent read
    {Family::kSuccessive, "successive"},  // squarings and products
    {Family::kSchlick, "schlick"},        // Schlick 1994 rational form
};

constexpr char kSchlickSource[] =
    "C. Schlick, \"A Fast Alternative to Phong's Specular Model\", Graphics Gems IV (1994), "
    "pp. 385-387: x^n ~= x / (n - n x + x)";
constexpr char kSeedSource[] =
    "Beaudoin & Guardado, \"A Non-Integer Power Function on the Pixel Shader\", ShaderX (2002)";

Texture MakeRgba(int width, int height, std::string label) {
  Texture t;
  t.width = width;
  t.height = height;
  t.texels.assign(static_cast<size_t>(4 * width * height), 0);
  t.label = std::move(label);
  return t;
}

void SetTexel(Texture* t, int x, int y, std::array<int, 4> v) {
  size_t at = 4 * (static_cast<size_t>(y) * t->width + x);
  for (size_t c = 0; c < 4; ++c) t->texels[at + c] = static_cast<uint8_t>(v[c]);
}

// Stage 0 of every sweep: texel k = (k, k, k, k).
Texture SweepTexture() {
  Texture t = MakeRgba(kSweepLevels, 1, "sweep");
  for (int k = 0; k < kSweepLevels; ++k) SetTexel(&t, k, 0, {k, k, k, k});
  return t;
}

// Stage 1 of a per-pixel sweep: row i has the n code of row i in every channel.
Texture CodeTexture(const std::vector<int>& codes) {
  Texture t = MakeRgba(1, static_cast<int>(codes.size()), "n codes");
  for (size_t i = 0; i < codes.size(); ++i)
    SetTexel(&t, 0, static_cast<int>(i), {codes[i], codes[i], codes[i], codes[i]});
  return t;
}

// Parses and validates; fills the slot counts or marks the method as not fitting.
void Check(Method* m) {
  const Profile* profile = FindBuiltinProfile(m->profile);
  ParseResult parsed = Parse(m->shader, m->id);
  if (!parsed.program || HasErrors(parsed.diagnostics) || !profile) {
    m->fits = false;
    m->reason = parsed.diagnostics.empty() ? "does not parse"
                                           : FormatDiagnostic(parsed.diagnostics.front());
    return;
  }
  ValidationResult v = Validate(*parsed.program, profile);
  m->arithmetic_slots = v.report.arith.used;
  m->texture_stages = v.report.texture.used;
  m->version = v.report.version;
  if (!v.valid()) {
    m->fits = false;
    for (const auto& d : v.diagnostics)
      if (d.severity == Severity::kError) {
        m->reason = FormatDiagnostic(d);
        break;
      }
  }
}

std::string FirstError(const Diagnostics& d, const std::string& fallback) {
  for (const auto& x : d)
    if (x.severity == Severity::kError) return fmt::format("[{}] {}", x.code, x.message);
  return fallback;
}

// Runs a validated lookup shader on the reference with an identity table (texel (i, j) holds
// (i, j, 0, 255)) bound at `stage`, so the table can be filled where each input actually lands:
// the dependent read addresses the table with the register value of the 8-bit input, which
// under a 1/4096 grid is not exactly k/255 (docs/hardware.md 5.2, reference/sampling.h).
// Returns, per sweep pixel, the (column, row) of the table texel it read; empty on failure.
std::vector<std::pair<int, int>> LandingTexels(const Method& m, int stage, int table_w,
                                               int table_h) {
  std::vector<std::pair<int, int>> out;
  const Profile* profile = FindBuiltinProfile(m.profile);
  ParseResult parsed = Parse(m.shader, m.id);
  if (!parsed.program || !profile) return out;
  ValidationResult v = Validate(*parsed.program, profile);
  if (!v.valid() || !v.report.plan) return out;
  Method probe = m;
  probe.tables.clear();
  Texture id = MakeRgba(table_w, table_h, "identity");
  for (int j = 0; j < table_h; ++j)
    for (int i = 0; i < table_w; ++i) SetTexel(&id, i, j, {i, j, 0, 255});
  probe.tables.push_back({stage, id});
  ShaderInputs in = MakeInputs(probe, kSweepLevels, static_cast<int>(m.ns.size()));
  ReferenceOptions opts;
  opts.keep_stage_images = false;
  ReferenceOutput r = RunReference(*parsed.program, *v.report.plan, *profile, in, opts);
  for (const auto& px : r.result.r0.values)
    out.push_back({RegisterToUnorm8(px.r, *profile), RegisterToUnorm8(px.g, *profile)});
  return out;
}

// The per-pixel sweep's exponents, sampled exactly as power::GeneratePowerShader samples its
// range, so the quantization-aware c and texels come from the same search.
std::vector<double> SampleRange(double lo, double hi, double step) {
  std::vector<double> ns;
  for (double n = std::ceil(lo); n <= hi; n += step) ns.push_back(n);
  if (ns.empty() || ns.front() != lo) ns.insert(ns.begin(), lo);
  if (ns.back() != hi) ns.push_back(hi);
  return ns;
}

void AddApprox(const CatalogOptions& o, const std::string& profile_name, int m, bool per_pixel,
               bool optimize, std::vector<Method>* out) {
  Method x;
  x.family = Family::kApprox;
  x.profile = profile_name;
  x.per_pixel = per_pixel;
  x.m = m;
  x.constants = optimize ? "quant-aware" : "float-fit";
  x.source = kSeedSource;
  x.id = fmt::format("approx-m{}-{}-{}@{}", m, per_pixel ? "perpixel" : "uniform",
                     optimize ? "qa" : "fit", profile_name);
  x.label = fmt::format("m{}{} {}", m, per_pixel ? " pp" : "", optimize ? "qa" : "fit");
  const Profile& profile = *FindBuiltinProfile(profile_name);
  power::ShaderOptions so;
  so.use = power::ShaderUse::kPlain;
  so.m = m;
  so.profile = profile;
  so.optimize = optimize;
  power::ModifierChain chain = power::UniformChain(m, 2);
  Diagnostics d;
  auto maxn = power::MaxN(chain, &d);
  if (!maxn) {
    x.fits = false;
    x.reason = FirstError(d, "no MaxN");
    out->push_back(x);
    return;
  }
  if (per_pixel) {
    // Each m over its own range [m, MaxN] (m bounds the smallest usable n, docs/technique.md 2).
    double lo = m, hi = std::floor(maxn->max_n);
    double step = std::max(1.0, std::ceil((hi - lo) / std::max(1, o.per_pixel_rows - 1)));
    so.n_min = lo;
    so.n_max = hi;
    so.n_step = step;
    x.ns = SampleRange(lo, hi, step);
  } else {
    so.n = o.n;
    x.ns = {o.n};
  }
  auto g = power::GeneratePowerShader(so, &d);
  if (!g) {
    x.fits = false;
    x.reason = FirstError(d, "the generator refused");
    out->push_back(x);
    return;
  }
  x.shader = g->text;
  x.realisation = fmt::format("ps.1.{} mad_x4_sat + {} mul_x4 (all _x4 chain)", g->version % 10,
                              chain.Length() - 1);
  if (per_pixel) {
    if (optimize) {
      auto q = power::OptimizePerPixel(x.ns, chain, profile, &d);
      if (!q) {
        x.fits = false;
        x.reason = FirstError(d, "the per-pixel search failed");
        out->push_back(x);
        return;
      }
      for (const auto& e : q->entries) x.n_codes.push_back(e.best_texel);
    } else {
      for (double n : x.ns)
        x.n_codes.push_back(power::EncodeExponent(n, chain, maxn->max_n).value_or(0));
    }
  }
  Check(&x);
  out->push_back(x);
}

// A per-pixel design (power/design.h) as `ps1x pow shader --use plain --design` writes it: x in
// stage 0, A' in stage 1 alpha (the row's code), a split's regime flag in stage 2 alpha (a
// 1 x rows table). The rows sample n in [8, 116], the range the designs were searched over;
// each row's A' and flag come from the same search as the shader's c (TranslateForDesign).
void AddDesign(const CatalogOptions& o, const std::string& profile_name, const std::string& name,
               std::vector<Method>* out) {
  const power::Design* design = power::FindDesign(name);
  if (!design) return;
  Method x;
  x.family = Family::kApprox;
  x.profile = profile_name;
  x.per_pixel = true;
  x.m = design->m();
  x.constants = "design " + design->name;
  x.source = kSeedSource;
  x.id = fmt::format("approx-design-{}@{}", design->name, profile_name);
  x.label = fmt::format("{} pp", design->name);
  x.realisation = "ps.1.1 design " + design->summary;
  const double lo = 8, hi = 116;
  x.ns =
      SampleRange(lo, hi, std::max(1.0, std::ceil((hi - lo) / std::max(1, o.per_pixel_rows - 1))));
  const Profile& profile = *FindBuiltinProfile(profile_name);
  power::ShaderOptions so;
  so.use = power::ShaderUse::kPlain;
  so.profile = profile;
  so.design = design->name;
  so.n_min = lo;
  so.n_max = hi;
  Diagnostics d;
  auto g = power::GeneratePowerShader(so, &d);
  const std::vector<float> nf(x.ns.begin(), x.ns.end());
  auto t = g ? power::TranslateForDesign(nf, 1, static_cast<int>(nf.size()), *design, lo, hi,
                                         profile, &d)
             : std::nullopt;
  if (!g || !t) {
    x.fits = false;
    x.reason = FirstError(d, "the design search failed");
    out->push_back(x);
    return;
  }
  x.shader = g->text;
  for (uint8_t a : t->alpha) x.n_codes.push_back(a);
  if (!t->flag.empty())
    x.tables.push_back({2, CodeTexture(std::vector<int>(t->flag.begin(), t->flag.end()))});
  Check(&x);
  out->push_back(x);
}

// True when two sweep pixels read the same table texel: under a 1/4096 grid the register value
// of texel 254 is 4080/4096, which nearest sampling of a 256-texel table puts on texel 255.
bool Collides(const std::vector<std::pair<int, int>>& landing) {
  std::vector<std::pair<int, int>> sorted = landing;
  std::sort(sorted.begin(), sorted.end());
  return std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
}

// The table shaders. ps.1.4: `texld r1, r0` reads table[x] in phase 2 (docs/hardware.md 5.2);
// ps.1.1: `texreg2ar t1, t0` reads the table at (t0.a, t0.r) (5.1), both x here. `remap` adds a
// phase-1 mad x * 255/256 + 0.5/256 that moves each level to its texel centre, where the grid
// error cannot push it across a texel edge (one more slot, only used when the plain read
// collides).
std::string LutText(bool v14, bool two_d, bool remap, const std::string& what) {
  std::string t = "; " + what + "\n";
  t += v14 ? "ps.1.4\n" : "ps.1.1\n";
  if (!v14) return t + "tex t0\ntexreg2ar t1, t0\nmov r0, t1\n";
  if (remap)
    t += "def c0, 0.99609375, 0.99609375, 0.99609375, 0.99609375  ; 255/256\n"
         "def c1, 0.001953125, 0.001953125, 0.001953125, 0.001953125  ; 0.5/256\n";
  t += "texld r0, t0\n";
  if (two_d) t += "texld r1, t1\nmov r0.g, r1.a\n";
  if (remap) t += "mad r0, r0, c0, c1  ; level k -> texel centre (k + 0.5)/256\n";
  t += "phase\n";
  t += two_d ? "texld r2, r0\nmov r0, r2\n" : "texld r1, r0\nmov r0, r1\n";
  return t;
}

// Builds the plain table read, and the remapped one when the plain one collides; returns the
// landing texels of the version kept (empty when it does not validate).
std::vector<std::pair<int, int>> BuildLut(Method* x, bool v14, bool two_d,
                                          const std::string& what) {
  std::vector<std::pair<int, int>> landing;
  for (bool remap : {false, true}) {
    if (remap && !v14) break;
    x->shader = LutText(v14, two_d, remap, what);
    x->fits = true;
    x->reason.clear();
    Check(x);
    if (!x->fits) return {};
    landing = LandingTexels(*x, two_d ? 2 : 1, kSweepLevels, two_d ? kSweepLevels : 1);
    if (!Collides(landing)) {
      if (remap) x->realisation += ", addresses moved to texel centres (1 mad)";
      break;
    }
  }
  return landing;
}

void AddLut1d(const CatalogOptions& o, const std::string& profile_name, bool schlick,
              std::vector<Method>* out) {
  Method x;
  x.family = schlick ? Family::kSchlick : Family::kLut1d;
  x.profile = profile_name;
  x.ns = {o.n};
  const Profile& profile = *FindBuiltinProfile(profile_name);
  const bool v14 = profile.Runs(14);
  x.id = fmt::format("{}-table@{}", schlick ? "schlick" : "lut1d", profile_name);
  x.label = schlick ? "schlick tex" : v14 ? "lut1d" : "lut1d reg2ar";
  x.source = schlick ? kSchlickSource : "";
  x.realisation = v14 ? "ps.1.4 two-phase dependent read of a 256x1 8-bit table"
                      : "ps.1.1 texreg2ar dependent read of a 256x1 8-bit table";
  if (schlick) x.realisation += " of Schlick's form (ps.1.x has no divide)";
  if (schlick && !v14) {
    x.fits = false;
    x.reason = "the Schlick table is realised with ps.1.4 only (see lut1d for ps.1.1)";
    out->push_back(x);
    return;
  }
  auto landing = BuildLut(
      &x, v14, false,
      fmt::format("1D table of {}, n = {:g}", schlick ? "Schlick's x/(n - n x + x)" : "x^n", o.n));
  if (!x.fits) {
    out->push_back(x);
    return;
  }
  Texture table = MakeRgba(kSweepLevels, 1, "x^n table");
  for (int i = 0; i < kSweepLevels; ++i) {  // texels no input reaches
    int b = Unorm8(std::pow(i / 255.0, o.n));
    SetTexel(&table, i, 0, {b, b, b, b});
  }
  for (size_t k = 0; k < landing.size(); ++k) {
    double xv = static_cast<double>(k) / 255.0;
    int b = Unorm8(schlick ? Schlick(xv, o.n) : std::pow(xv, o.n));
    SetTexel(&table, landing[k].first, 0, {b, b, b, b});
  }
  x.tables.push_back({1, table});
  out->push_back(x);
}

// ps.1.4 only: x from stage 0, the n code from stage 1 alpha, (x, n) the address of a 256x256
// table at stage 2. Code j stands for n = j (integer exponents 1..255).
void AddLut2d(const CatalogOptions& o, const std::string& profile_name, std::vector<Method>* out) {
  Method x;
  x.family = Family::kLut2d;
  x.profile = profile_name;
  x.per_pixel = true;
  x.id = fmt::format("lut2d@{}", profile_name);
  x.label = "lut2d pp";
  x.realisation = "ps.1.4 two-phase dependent read of a 256x256 8-bit table (x, n)";
  for (int n = 1; n <= 255; n += std::max(1, o.lut2d_step)) {
    x.ns.push_back(n);
    x.n_codes.push_back(n);
  }
  if (!FindBuiltinProfile(profile_name)->Runs(14)) {
    x.fits = false;
    x.reason = "needs ps.1.4 (a dependent read addressed by two values)";
    out->push_back(x);
    return;
  }
  auto landing =
      BuildLut(&x, true, true, "2D table of x^n over (x, n): n = the code in stage 1 alpha");
  if (!x.fits) {
    out->push_back(x);
    return;
  }
  Texture table = MakeRgba(kSweepLevels, kSweepLevels, "x^n table (x, n)");
  for (int j = 0; j < kSweepLevels; ++j)
    for (int i = 0; i < kSweepLevels; ++i) {
      int b = Unorm8(std::pow(i / 255.0, j));
      SetTexel(&table, i, j, {b, b, b, b});
    }
  for (size_t p = 0; p < landing.size(); ++p) {
    size_t row = p / kSweepLevels, k = p % kSweepLevels;
    int b = Unorm8(std::pow(static_cast<double>(k) / 255.0, x.ns[row]));
    SetTexel(&table, landing[p].first, landing[p].second, {b, b, b, b});
  }
  x.tables.push_back({2, table});
  out->push_back(x);
}

void AddSuccessive(const CatalogOptions& o, const std::string& profile_name,
                   std::vector<Method>* out) {
  Method x;
  x.family = Family::kSuccessive;
  x.profile = profile_name;
  x.ns = {o.n};
  x.id = fmt::format("successive@{}", profile_name);
  x.label = "succ mul";
  const int version = FindBuiltinProfile(profile_name)->Runs(14) ? 14 : 11;
  if (o.n != std::floor(o.n) || o.n < 1 || o.n > 1 << 20) {
    x.fits = false;
    x.reason = fmt::format("needs an integer n >= 1, found {:g}", o.n);
    out->push_back(x);
    return;
  }
  auto s = GenerateSuccessive(static_cast<int>(o.n), version);
  x.shader = s->text;
  x.realisation = fmt::format("ps.1.{}: {} squarings + {} products", version % 10,
                              CountSuccessive(static_cast<int>(o.n)).squarings,
                              CountSuccessive(static_cast<int>(o.n)).products);
  if (!s->fits) {
    x.fits = false;
    x.arithmetic_slots = s->arithmetic_slots;
    x.texture_stages = 1;
    x.reason = fmt::format("needs {} arithmetic slots, ps.1.x has 8", s->arithmetic_slots);
    out->push_back(x);
    return;
  }
  Check(&x);
  out->push_back(x);
}

Method GlslMethod(const CatalogOptions& o, Family family) {
  Method x;
  x.family = family;
  x.profile = "native";
  x.ns = {o.n};
  const bool exact = family == Family::kExact;
  x.id = exact ? "exact@native" : "schlick-float@native";
  x.label = exact ? "exact pow" : "schlick float";
  x.glsl_expression = exact ? "pow(x, n)" : "x / (n - n * x + x)";
  x.realisation = exact ? "one float GLSL pass, native pow (what Wine/DXVK run)"
                        : "one float GLSL pass (the divide has no ps.1.x form)";
  x.source = exact ? "" : kSchlickSource;
  return x;
}

}  // namespace

const char* FamilyName(Family f) {
  for (const auto& row : kFamilies)
    if (row.family == f) return row.name;
  return "?";
}

double Schlick(double x, double n) {
  return x / (n - n * x + x);
}

std::vector<Method> BuildCatalog(const CatalogOptions& o) {
  std::vector<Method> out;
  auto wanted = [&](Family f) {
    return std::find(o.families.begin(), o.families.end(), f) != o.families.end();
  };
  if (wanted(Family::kExact)) out.push_back(GlslMethod(o, Family::kExact));
  if (wanted(Family::kSchlick)) out.push_back(GlslMethod(o, Family::kSchlick));
  for (const std::string& profile : o.profiles) {
    if (!FindBuiltinProfile(profile)) continue;
    if (wanted(Family::kApprox))
      for (bool per_pixel : {false, true})
        for (int m : o.ms)
          for (bool optimize : {false, true}) AddApprox(o, profile, m, per_pixel, optimize, &out);
    if (wanted(Family::kApprox))
      for (const std::string& design : o.designs) AddDesign(o, profile, design, &out);
    if (wanted(Family::kLut1d)) AddLut1d(o, profile, false, &out);
    if (wanted(Family::kLut2d)) AddLut2d(o, profile, &out);
    if (wanted(Family::kSuccessive)) AddSuccessive(o, profile, &out);
    if (wanted(Family::kSchlick) && FindBuiltinProfile(profile)->Runs(14))
      AddLut1d(o, profile, true, &out);
  }
  return out;
}

ShaderInputs MakeInputs(const Method& method, int width, int height) {
  ShaderInputs in;
  in.pixels.width = width;
  in.pixels.height = height;
  AffineInput uv;
  uv.origin = {0, 0, 0, 1};
  uv.du = {1, 0, 0, 0};
  uv.dv = {0, 1, 0, 0};
  std::vector<glm::vec4> plane = EvaluateAffine(uv, width, height);
  for (int s = 0; s < 3; ++s) in.pixels.texcoord[static_cast<size_t>(s)] = plane;
  Sampler nearest_clamp{Filter::kNearest, Wrap::kClamp};
  auto bind = [&](int stage, Texture t) {
    auto& b = in.stages[static_cast<size_t>(stage)];
    b.bound = true;
    b.texture = std::move(t);
    b.sampler = nearest_clamp;
  };
  bind(0, SweepTexture());
  if (method.per_pixel && !method.n_codes.empty()) bind(1, CodeTexture(method.n_codes));
  for (const auto& t : method.tables) bind(t.stage, t.texture);
  return in;
}

std::vector<SpherePixel> SpherePixels(int side, int rows) {
  const glm::dvec3 l = glm::normalize(glm::dvec3(-0.4, 0.5, 1.0));
  const glm::dvec3 h = glm::normalize(l + glm::dvec3(0, 0, 1));
  const double radius = side / 2.0;
  std::vector<SpherePixel> out(static_cast<size_t>(side) * static_cast<size_t>(side));
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      // Pixel centre on the disc, y up.
      const double px = (x + 0.5 - radius) / radius, py = (radius - (y + 0.5)) / radius;
      const double r2 = px * px + py * py;
      SpherePixel& p =
          out[static_cast<size_t>(y) * static_cast<size_t>(side) + static_cast<size_t>(x)];
      if (r2 >= 1.0) continue;
      const glm::dvec3 n(px, py, std::sqrt(1.0 - r2));
      p.covered = true;
      p.level = Unorm8(std::max(glm::dot(n, h), 0.0));
      p.row = std::min(rows - 1, y * rows / side);
    }
  return out;
}

ShaderInputs MakeSphereInputs(const Method& method, const std::vector<SpherePixel>& pixels,
                              int side) {
  ShaderInputs in = MakeInputs(method, side, side);
  const int rows = std::max<int>(1, static_cast<int>(method.ns.size()));
  std::vector<glm::vec4> plane(pixels.size(), glm::vec4(0.5f / kSweepLevels, 0, 0, 1));
  in.pixels.coverage.assign(pixels.size(), 0);
  for (size_t i = 0; i < pixels.size(); ++i) {
    if (!pixels[i].covered) continue;
    in.pixels.coverage[i] = 1;
    // The sweep frame's u and v at pixel (level, row): the same float operations.
    plane[i] =
        glm::vec4((static_cast<float>(pixels[i].level) + 0.5f) / kSweepLevels,
                  (static_cast<float>(pixels[i].row) + 0.5f) / static_cast<float>(rows), 0, 1);
  }
  for (int s = 0; s < 3; ++s) in.pixels.texcoord[static_cast<size_t>(s)] = plane;
  return in;
}

}  // namespace ps1x::bench
