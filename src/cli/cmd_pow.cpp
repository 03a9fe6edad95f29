// `ps1x pow fit|table|search|maxn|texture|shader`: the article's technique as a toolkit
// (docs/technique.md): the minimax fit, its tables, the largest exponent a modifier chain reaches,
// per-texel A' textures, quantization-aware constants and generated ps.1.x shaders.
// Exit 0 ok, 2 bad input (one line on stderr); every output file is written atomically.
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "common/atomic_file.h"
#include "common/parse_number.h"
#include "image/image_io.h"
#include "power/chain.h"
#include "power/design.h"
#include "power/fit.h"
#include "power/quantize.h"
#include "power/shader_gen.h"
#include "power/table.h"
#include "power/translate.h"
#include "profile/profile.h"

namespace ps1x::cli {

namespace {

using nlohmann::json;
using namespace ps1x::power;

// Library diagnostics -> the one-line CLI error.
int DiagError(const Diagnostics& d, const std::string& fallback) {
  for (const auto& x : d)
    if (x.severity == Severity::kError)
      return UsageError(fmt::format("[{}] {}", x.code, x.message));
  return UsageError(fallback);
}

// "8,16,100" and ranges "8:116" (step 1) or "8:116:4"; nullopt with a reason when malformed.
std::optional<std::vector<double>> ParseNumberList(const std::string& text, std::string* why) {
  std::vector<double> out;
  size_t start = 0;
  while (start <= text.size()) {
    size_t comma = text.find(',', start);
    std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    std::vector<double> parts;
    size_t p = 0;
    while (true) {
      size_t colon = item.find(':', p);
      std::string num = item.substr(p, colon == std::string::npos ? std::string::npos : colon - p);
      try {
        size_t used = 0;
        parts.push_back(std::stod(num, &used));
        if (used != num.size()) throw std::invalid_argument(num);
      } catch (const std::exception&) {
        *why =
            fmt::format("expected a number list like 8,16,100 or 8:116[:step], found '{}'", text);
        return std::nullopt;
      }
      if (colon == std::string::npos) break;
      p = colon + 1;
    }
    if (parts.size() == 1) {
      out.push_back(parts[0]);
    } else {
      double step = parts.size() == 3 ? parts[2] : 1;
      if (parts.size() > 3 || !(step > 0) || !(parts[1] >= parts[0]) ||
          (parts[1] - parts[0]) / step > 100000) {
        *why = fmt::format(
            "expected a range LO:HI[:STEP] with LO <= HI, STEP > 0 and at most 100000 steps, "
            "found '{}'",
            item);
        return std::nullopt;
      }
      for (double v = parts[0]; v <= parts[1] + 1e-9 * step; v += step) out.push_back(v);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::optional<std::vector<int>> ParseIntList(const std::string& text, std::string* why) {
  auto values = ParseNumberList(text, why);
  if (!values) return std::nullopt;
  std::vector<int> out;
  for (double v : *values) {
    if (v != std::floor(v) || v < 1 || v > kMaxM) {
      *why = fmt::format("expected integers m in [1, {}], found {}", kMaxM, v);
      return std::nullopt;
    }
    out.push_back(static_cast<int>(v));
  }
  return out;
}

json FitJson(const PowerFit& f) {
  return {{"n", f.n},
          {"m", f.m},
          {"a", f.a},
          {"b", f.b},
          {"k", f.k},
          {"max_error", f.max_error},
          {"left_error", f.left_error},
          {"right_error", f.right_error}};
}

std::optional<ModifierChain> ChainFor(const std::string& text, int m, Diagnostics* d) {
  if (text.empty()) return UniformChain(m, 2);
  return ParseChain(text, m, d);
}

void RegisterFit(CLI::App* pow, CliState& state) {
  auto* cmd = pow->add_subcommand("fit", "Minimax fit of x^n by max(Ax+B,0)^m on [0,1]");
  auto n = std::make_shared<double>(16);
  auto m = std::make_shared<int>(8);
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("--n", *n, "Exponent n (real, m <= n <= 1e5)")->required();
  cmd->add_option("--m", *m, "Power m of the approximation (1..1024)")->required();
  cmd->add_flag("--json", *as_json, "Print JSON");
  cmd->callback([&state, n, m, as_json] {
    FitOutcome f = Fit(*n, *m);
    if (!f.fit) {
      state.exit_code = DiagError(f.diagnostics, "fit failed");
      return;
    }
    if (*as_json) {
      fmt::print("{}\n", FitJson(*f.fit).dump(2));
      return;
    }
    fmt::print(
        "n = {:g}, m = {}\n  A = {:.6f}\n  B = {:.6f}\n  k = {:.6f}\n  max error = {:.6f} "
        "(left lobe {:.6g}, right lobe {:.6g})\n",
        f.fit->n, f.fit->m, f.fit->a, f.fit->b, f.fit->k, f.fit->max_error, f.fit->left_error,
        f.fit->right_error);
  });
}

// One design's row: name, m, alpha instructions, texture stages of its Phong shader, worst error.
json DesignJson(const DesignResult& r, const Profile& p) {
  double at = 0, worst = -1;
  for (const auto& e : r.entries)
    if (e.error > worst) worst = e.error, at = e.n;
  return {{"design", r.design.name},
          {"summary", r.design.summary},
          {"m", r.design.m()},
          {"chain", ChainText(r.design.chain)},
          {"prescale", PrescaleName(r.design.prescale)},
          {"split", r.design.low_prescale.has_value()},
          {"alpha_ops", r.design.AlphaOps()},
          {"phong_ps11_fits", r.design.AlphaOps() <= 6},
          {"texture_stages", 3},
          {"c", r.design.texel_c ? -1.0 : static_cast<double>(r.c) / p.grid_denominator},
          {"c_candidates", r.c_candidates},
          {"worst_error", r.worst},
          {"worst_at_n", at},
          {"texels", [&] {
             json t = json::array();
             for (const auto& e : r.entries)
               t.push_back({{"n", e.n},
                            {"a_texel", e.a_texel},
                            {"flag", e.flag},
                            {"c_texel", e.c_texel},
                            {"error", e.error}});
             return t;
           }()}};
}

void PrintDesignRows(const json& rows) {
  fmt::print("{:<34} {:>3} {:>9} {:>8} {:>10} {:>9} {:>6}\n", "design", "m", "alpha ops", "c",
             "worst err", "at n", "fits");
  for (const auto& r : rows)
    fmt::print("{:<34} {:>3} {:>9} {:>8} {:>10.6f} {:>9g} {:>6}\n", r["design"].get<std::string>(),
               r["m"].get<int>(), r["alpha_ops"].get<int>(),
               r["c"].get<double>() < 0 ? std::string("texel")
                                        : fmt::format("{:.6f}", r["c"].get<double>()),
               r["worst_error"].get<double>(), r["worst_at_n"].get<double>(),
               r["phong_ps11_fits"].get<bool>() ? "yes" : "no");
}

json TableRowJson(const TableRow& r, const TableRequest& req) {
  json row = FitJson(r.fit);
  if (!r.quantized) return row;
  row["profile"] = req.profile->name;
  if (r.above_max_n) {
    row["quantized"] = nullptr;  // A' > 1: not encodable with this chain
    return row;
  }
  row["float_fit_error"] = r.float_fit_error;
  if (req.per_pixel) {
    row["fit_texel"] = r.fit_texel;
    row["c"] = r.c;
  } else {
    row["a_prime"] = r.a_prime;
    row["b_prime"] = r.b_prime;
  }
  if (!req.optimize) return row;
  row["optimized_error"] = r.optimized_error;
  if (req.per_pixel) {
    row["optimized_texel"] = r.optimized_texel;
    row["optimized_c"] = r.optimized_c;
  } else {
    row["optimized_a_prime"] = r.optimized_a_prime;
    row["optimized_b_prime"] = r.optimized_b_prime;
  }
  return row;
}

std::string Cell(const TableRow& r, bool optimized) {
  if (!r.quantized) return "-";
  return fmt::format("{:.6f}", optimized ? r.optimized_error : r.float_fit_error);
}

// `pow table` output: JSON, CSV or the text table, then the per-pixel worst case and designs.
void PrintTable(const PowerTable& t, const TableRequest& req, bool as_json, bool as_csv) {
  const bool prof = req.profile.has_value();
  json designs = json::array();
  for (const auto& d : t.designs) designs.push_back(DesignJson(d, *req.profile));
  if (as_json) {
    json rows = json::array(), worst = json::array();
    for (const auto& r : t.rows) rows.push_back(TableRowJson(r, req));
    for (const auto& w : t.worst) {
      json j = {{"m", w.m},         {"n_min", w.n_min},
                {"n_max", w.n_max}, {"profile", req.profile->name},
                {"c", w.c},         {"worst_float_fit_error", w.worst_fit}};
      if (req.optimize) {
        j["optimized_c"] = w.optimized_c;
        j["worst_optimized_error"] = w.worst_optimized;
      }
      worst.push_back(j);
    }
    json out = {{"rows", rows}};
    if (!worst.empty()) out["worst_case"] = worst;
    if (!designs.empty()) out["designs"] = designs;
    fmt::print("{}\n", out.dump(2));
    return;
  }
  if (as_csv) {
    fmt::print("m,n,a,b,k,max_error{}\n", prof ? ",float_fit_error,optimized_error" : "");
    for (const auto& r : t.rows) {
      fmt::print("{},{},{:.9g},{:.9g},{:.9g},{:.9g}", r.fit.m, r.fit.n, r.fit.a, r.fit.b, r.fit.k,
                 r.fit.max_error);
      if (prof)
        fmt::print(",{},{}", r.above_max_n ? "-" : Cell(r, false),
                   r.above_max_n || !req.optimize ? "-" : Cell(r, true));
      fmt::print("\n");
    }
    return;
  }
  fmt::print("{:>3} {:>9} {:>11} {:>11} {:>9} {:>10}", "m", "n", "A", "B", "k", "max error");
  if (prof)
    fmt::print("  {:>12} {:>12}", fmt::format("{} fit", req.profile->name),
               req.optimize ? "optimized" : "");
  fmt::print("\n");
  for (const auto& r : t.rows) {
    fmt::print("{:>3} {:>9g} {:>11.6f} {:>11.6f} {:>9.6f} {:>10.6f}", r.fit.m, r.fit.n, r.fit.a,
               r.fit.b, r.fit.k, r.fit.max_error);
    if (prof) {
      if (r.above_max_n)
        fmt::print("  {:>12} {:>12}", "n > MaxN", "");
      else
        fmt::print("  {:>12} {:>12}", Cell(r, false), req.optimize ? Cell(r, true) : "");
    }
    fmt::print("\n");
  }
  for (const auto& w : t.worst)
    fmt::print("worst over n in [{:g}, {:g}], m = {}: float-fit c = {:.6f}: {:.6f}{}\n", w.n_min,
               w.n_max, w.m, w.c, w.worst_fit,
               req.optimize
                   ? fmt::format("; optimized c = {:.6f}: {:.6f}", w.optimized_c, w.worst_optimized)
                   : "");
  if (!designs.empty()) {
    fmt::print(
        "\ndesigns (exhaustive search on {}, integer n of the list; alpha ops after N.H, "
        "ps.1.1 Phong fits 6):\n",
        req.profile->name);
    PrintDesignRows(designs);
  }
}

void RegisterTable(CLI::App* pow, CliState& state) {
  auto* cmd = pow->add_subcommand("table",
                                  "A, B, k and max error per n and m (Table 1 kind); "
                                  "with --profile, the quantized error of float-fit vs optimized "
                                  "constants");
  auto ms = std::make_shared<std::string>("1,2,4,8,16");
  auto ns = std::make_shared<std::string>("8,16,32,64,100,116");
  auto profile = std::make_shared<std::string>();
  auto optimize = std::make_shared<bool>(false);
  auto per_pixel = std::make_shared<bool>(false);
  auto as_json = std::make_shared<bool>(false);
  auto as_csv = std::make_shared<bool>(false);
  cmd->add_option("--m", *ms, "List of m (default 1,2,4,8,16)");
  cmd->add_option("--n", *ns, "List or range of n: 8,16,100 or 8:116[:step]");
  cmd->add_option("--profile", *profile,
                  "Also evaluate the chain (all _x4) as this profile computes it");
  cmd->add_flag("--optimize", *optimize, "With --profile: search quantization-aware constants too");
  cmd->add_flag("--per-pixel", *per_pixel,
                "With --profile: per-pixel form (8-bit A' texel, shared c optimized over all n "
                "of the list for each m); adds a worst-case row and the designs of `pow search`");
  auto* fmt_json = cmd->add_flag("--json", *as_json, "Print JSON");
  cmd->add_flag("--csv", *as_csv, "Print CSV")->excludes(fmt_json);
  cmd->callback([=, &state] {
    std::string why;
    TableRequest req;
    auto m_list = ParseIntList(*ms, &why);
    auto n_list = m_list ? ParseNumberList(*ns, &why) : std::nullopt;
    if (!m_list || !n_list) {
      state.exit_code = UsageError(why);
      return;
    }
    req.ms = *m_list;
    req.ns = *n_list;
    req.optimize = *optimize;
    req.per_pixel = *per_pixel;
    Diagnostics d;
    if (!profile->empty()) {
      req.profile = ResolveProfile(*profile, &d);
      if (!req.profile) {
        state.exit_code = DiagError(d, "unknown profile");
        return;
      }
    }
    auto table = BuildPowerTable(req, &d);
    if (!table) {
      state.exit_code = DiagError(d, "table failed");
      return;
    }
    PrintTable(*table, req, *as_json, *as_csv);
  });
}

// "none,bias2,inv4" -> prescales; nullopt with a reason naming `flag`.
std::optional<std::vector<Prescale>> ParsePrescales(const std::string& text, const char* flag,
                                                    std::string* why) {
  std::vector<Prescale> out;
  for (size_t start = 0; start <= text.size();) {
    size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    auto p = ParsePrescale(item);
    if (!p) {
      *why =
          fmt::format("expected {} none, bias2 or inv4 (comma-separated), found '{}'", flag, item);
      return std::nullopt;
    }
    out.push_back(*p);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

void RegisterSearch(CLI::App* pow, CliState& state) {
  auto* cmd = pow->add_subcommand(
      "search",
      "Exhaustive search of per-pixel exponent designs: every modifier schedule of each prescale "
      "(and cnd split), every shared c, every A' texel per n, on the exact chain");
  auto profile = std::make_shared<std::string>("nv2x");
  auto ns = std::make_shared<std::string>("8:116");
  auto ms = std::make_shared<std::string>("8,16");
  auto prescales = std::make_shared<std::string>("none,bias2,inv4");
  auto split = std::make_shared<bool>(false);
  auto texel_c = std::make_shared<bool>(false);
  auto max_shift = std::make_shared<int>(2);
  auto top = std::make_shared<int>(10);
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("--profile", *profile, "Hardware profile (default nv2x)");
  cmd->add_option("--n", *ns, "Integer exponents, list or range (default 8:116)");
  cmd->add_option("--m", *ms, "List of m, powers of two (default 8,16)");
  cmd->add_option("--prescale", *prescales, "Prescales: none, bias2, inv4 (default all)");
  auto split_low = std::make_shared<std::string>("none");
  cmd->add_flag("--split", *split,
                "cnd split: a flag texel picks the --split-low prescale (low n) or --prescale "
                "(high n)");
  cmd->add_option("--split-low", *split_low,
                  "With --split: prescales of the low regime (default none, i.e. 1-x)");
  cmd->add_flag("--texel-c", *texel_c, "c from a second texel channel instead of a def");
  cmd->add_option("--max-shift", *max_shift, "Largest shift per instruction: 2 = _x4 (default)");
  cmd->add_option("--top", *top, "Rows to print, best first (default 10)");
  cmd->add_flag("--json", *as_json, "Print JSON");
  cmd->callback([=, &state] {
    std::string why;
    auto n_list = ParseNumberList(*ns, &why);
    auto m_list = n_list ? ParseIntList(*ms, &why) : std::nullopt;
    if (!n_list || !m_list) {
      state.exit_code = UsageError(why);
      return;
    }
    auto pres = ParsePrescales(*prescales, "--prescale", &why);
    auto split_lows = pres ? ParsePrescales(*split_low, "--split-low", &why) : std::nullopt;
    if (!pres || !split_lows) {
      state.exit_code = UsageError(why);
      return;
    }
    if (*max_shift < 0 || *max_shift > 3 || *top < 1) {
      state.exit_code = UsageError(fmt::format(
          "expected --max-shift in [0, 3] and --top >= 1, found {} and {}", *max_shift, *top));
      return;
    }
    Diagnostics d;
    auto prof = ResolveProfile(*profile, &d);
    if (!prof) {
      state.exit_code = DiagError(d, "unknown profile");
      return;
    }
    double n_max = 0;
    for (double n : *n_list) n_max = std::max(n_max, n);
    std::vector<Design> designs = EnumerateDesigns(*m_list, *pres, *texel_c, *max_shift, n_max);
    if (*split) {
      std::vector<Design> splits;
      for (Prescale low : *split_lows)
        for (Design design : designs) {
          if (design.prescale == low) continue;
          design.low_prescale = low;
          design.name = fmt::format("split-{}-{}", PrescaleName(low), design.name);
          splits.push_back(design);
        }
      designs = splits;
    }
    std::vector<DesignResult> results;
    DesignSearchOptions o;
    for (const auto& design : designs) {
      auto r = SearchDesign(design, *n_list, *prof, &d, o);
      if (!r) {
        state.exit_code = DiagError(d, "design search failed");
        return;
      }
      if (!r->entries.empty()) results.push_back(*r);
    }
    std::stable_sort(
        results.begin(), results.end(),
        [](const DesignResult& a, const DesignResult& b) { return a.worst < b.worst; });
    json rows = json::array();
    for (size_t i = 0; i < results.size() && static_cast<int>(i) < *top; ++i)
      rows.push_back(DesignJson(results[i], *prof));
    if (*as_json) {
      fmt::print(
          "{}\n",
          json{{"profile", prof->name}, {"searched", designs.size()}, {"rows", rows}}.dump(2));
      return;
    }
    fmt::print("{} designs searched on {} over n in [{:g}, {:g}]; best {}:\n", designs.size(),
               prof->name, n_list->front(), n_list->back(), rows.size());
    PrintDesignRows(rows);
  });
}

void RegisterMaxN(CLI::App* pow, CliState& state) {
  auto* cmd = pow->add_subcommand("maxn",
                                  "Largest n whose A', B' fit [-1,1] for a modifier chain "
                                  "(Table 2 kind)");
  auto ms = std::make_shared<std::string>("1,2,4,8,16");
  auto chain_text = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("--m", *ms, "List of m, powers of two (default 1,2,4,8,16)");
  cmd->add_option("--chain", *chain_text,
                  "Shifts per instruction, e.g. x4,x4,x4,x4 (m = 2^(count-1)), or one shift for "
                  "every instruction (default x4)");
  cmd->add_flag("--json", *as_json, "Print JSON");
  cmd->callback([=, &state] {
    std::string why;
    std::vector<ModifierChain> chains;
    Diagnostics d;
    bool explicit_chain = !chain_text->empty() && chain_text->find(',') != std::string::npos;
    if (explicit_chain) {
      auto c = ParseChain(*chain_text, 0, &d);
      if (!c) {
        state.exit_code = DiagError(d, "bad chain");
        return;
      }
      chains.push_back(*c);
    } else {
      auto m_list = ParseIntList(*ms, &why);
      if (!m_list) {
        state.exit_code = UsageError(why);
        return;
      }
      for (int m : *m_list) {
        auto c = ChainFor(*chain_text, m, &d);
        if (!c || c->shifts.empty()) {
          state.exit_code =
              c ? UsageError(fmt::format("expected m a power of two in [1, 64], found {}", m))
                : DiagError(d, "bad chain");
          return;
        }
        chains.push_back(*c);
      }
    }
    json rows = json::array();
    for (const auto& c : chains) {
      auto r = MaxN(c, &d);
      if (!r) {
        state.exit_code = DiagError(d, "max n failed");
        return;
      }
      rows.push_back({{"m", r->m},
                      {"chain", ChainText(c)},
                      {"instructions", c.Length()},
                      {"log2_k", r->log2_k},
                      {"k_inv_root", r->k_inv_root},
                      {"max_n", r->max_n},
                      {"capped", r->capped}});
    }
    if (*as_json) {
      fmt::print("{}\n", rows.dump(2));
      return;
    }
    fmt::print("{:>3} {:>12} {:>20} {:>10} {:>10}\n", "m", "instructions", "chain", "K^(-1/m)",
               "max n");
    for (const auto& r : rows)
      fmt::print("{:>3} {:>12} {:>20} {:>10.6f} {:>10.3f}{}\n", r["m"].get<int>(),
                 r["instructions"].get<int>(), r["chain"].get<std::string>(),
                 r["k_inv_root"].get<double>(), r["max_n"].get<double>(),
                 r["capped"].get<bool>() ? " (capped)" : "");
  });
}

// The flat normal (0, 0, 1) as an 8-bit normal map stores it.
constexpr std::array<float, 3> kFlatNormal = {128.0f / 255, 128.0f / 255, 1.0f};

// rgb from `rgb` (or `flat`) and the alpha codes, as an 8-bit RGBA image.
FloatImage RgbaImage(int width, int height, const std::optional<FloatImage>& rgb,
                     const std::vector<uint8_t>& alpha, const std::array<float, 3>& flat) {
  FloatImage img;
  img.width = width;
  img.height = height;
  img.channels = 4;
  img.pixels.resize(static_cast<size_t>(width) * height * 4);
  for (size_t i = 0; i < alpha.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      img.pixels[4 * i + c] = rgb ? rgb->pixels[i * rgb->channels + c] : flat[c];
    img.pixels[4 * i + 3] = alpha[i] / 255.0f;  // exact: WriteImage rounds v*255 to nearest
  }
  return img;
}

// `pow texture --design`: the design's A' (and flag) texels; exit code.
int WriteDesignTexture(const ExponentMap& map, const std::optional<FloatImage>& rgb,
                       const std::string& name, const std::string& profile_name,
                       const std::string& out, const std::string& flag_out, bool as_json) {
  const Design* design = FindDesign(name);
  if (!design || design->texel_c)
    return UsageError(fmt::format(
        "expected --design article, article-opt, pre2, split or best, found '{}'", name));
  if (design->low_prescale && flag_out.empty())
    return UsageError(fmt::format("expected --flag-output FILE for the split design '{}'", name));
  Diagnostics d;
  auto prof = ResolveProfile(profile_name, &d);
  if (!prof) return DiagError(d, "unknown profile");
  auto t = TranslateForDesign(map.n, map.width, map.height, *design, 8, 116, *prof, &d);
  if (!t) return DiagError(d, "design search failed");
  if (t->out_of_range > 0)
    return UsageError(fmt::format(
        "[T031] {} texel(s) have n outside [8, 116] or not finite and cannot be encoded for "
        "design {} (first at ({},{})); nothing written",
        t->out_of_range, design->name, t->first_out_of_range.first, t->first_out_of_range.second));
  std::string why = WriteImage(out, RgbaImage(map.width, map.height, rgb, t->alpha, kFlatNormal),
                               PixelType::kUint8);
  if (why.empty() && !t->flag.empty())
    why = WriteImage(flag_out, RgbaImage(map.width, map.height, std::nullopt, t->flag, {1, 1, 1}),
                     PixelType::kUint8);
  if (!why.empty()) return UsageError(why);
  if (as_json) {
    fmt::print("{}\n", json{{"output", out},
                            {"design", design->name},
                            {"profile", prof->name},
                            {"c", static_cast<double>(t->c) / prof->grid_denominator},
                            {"flag_output", t->flag.empty() ? json(nullptr) : json(flag_out)},
                            {"distinct_n", t->distinct_n}}
                           .dump(2));
    return 0;
  }
  fmt::print("wrote {}{} ({}x{}): design {} on {}, {} distinct n; the shader's c = {}/{}\n", out,
             t->flag.empty() ? "" : " and " + flag_out, map.width, map.height, design->name,
             prof->name, t->distinct_n, t->c, prof->grid_denominator);
  return 0;
}

void RegisterTexture(CLI::App* pow, CliState& state) {
  auto* cmd = pow->add_subcommand("texture",
                                  "Translate a per-texel exponent map into A' in an "
                                  "8-bit alpha channel (the article's TranslateTexture)");
  auto n_map = std::make_shared<std::string>();
  auto n_const = std::make_shared<double>(0);
  auto m = std::make_shared<int>(8);
  auto chain_text = std::make_shared<std::string>();
  auto size = std::make_shared<std::string>("1x1");
  auto scale = std::make_shared<double>(1);
  auto offset = std::make_shared<double>(0);
  auto rgb = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  auto* map_opt = cmd->add_option("--n-map", *n_map,
                                  "Image whose first channel holds n per texel "
                                  "(n = offset + scale * value)");
  auto* n_opt = cmd->add_option("--n", *n_const, "One exponent for every texel");
  map_opt->excludes(n_opt);
  auto* m_opt = cmd->add_option("--m", *m, "Power m (a power of two); required without --design");
  cmd->add_option("--chain", *chain_text, "Shifts, e.g. x4 (default) or x2,x4,x4,x4");
  auto design = std::make_shared<std::string>();
  auto profile = std::make_shared<std::string>("nv2x");
  auto flag_out = std::make_shared<std::string>();
  cmd->add_option("--design", *design,
                  "A design of `ps1x pow table --per-pixel` (best = split): A' texels from its "
                  "exhaustive search for n in [8, 116]");
  cmd->add_option("--profile", *profile, "With --design: the hardware profile (default nv2x)");
  cmd->add_option("--flag-output", *flag_out,
                  "With a split design: the diffuse map for stage 1, rgb white and the regime "
                  "flag in alpha (.png)");
  cmd->add_option("--size", *size, "WxH of the output with --n (default 1x1)");
  cmd->add_option("--n-scale", *scale, "n = offset + scale * value for --n-map (default 1)");
  cmd->add_option("--n-offset", *offset, "see --n-scale (default 0)");
  cmd->add_option("--rgb", *rgb, "Image for the rgb channels (a normal map); default (0.5,0.5,1)");
  cmd->add_option("-o,--output", *out, "Output image (.png)")->required();
  cmd->add_flag("--json", *as_json, "Print a JSON report");
  cmd->callback([=, &state] {
    if (n_map->empty() && n_opt->count() == 0) {
      state.exit_code = UsageError("expected --n-map IMG or --n N");
      return;
    }
    if (m_opt->count() == 0 && design->empty()) {
      state.exit_code = UsageError("expected --m M (or --design NAME)");
      return;
    }
    Diagnostics d;
    if (!design->empty()) *m = 8;  // unused by a design; keeps the chain check below quiet
    auto chain = ChainFor(*chain_text, *m, &d);
    if (!chain || chain->shifts.empty()) {
      state.exit_code =
          chain ? UsageError(fmt::format("expected m a power of two in [1, 64], found {}", *m))
                : DiagError(d, "bad chain");
      return;
    }
    ExponentMap map;
    if (!n_map->empty()) {
      std::string why;
      auto img = ReadImage(*n_map, &why);
      if (!img) {
        state.exit_code = UsageError(why);
        return;
      }
      map.width = img->width;
      map.height = img->height;
      for (size_t i = 0; i < static_cast<size_t>(img->width) * img->height; ++i)
        map.n.push_back(static_cast<float>(*offset + *scale * img->pixels[i * img->channels]));
    } else {
      if (!ParseSize(*size, 16384, &map.width, &map.height)) {
        state.exit_code =
            UsageError(fmt::format("expected --size WxH (1..16384), found '{}'", *size));
        return;
      }
      map.n.assign(static_cast<size_t>(map.width) * map.height, static_cast<float>(*n_const));
    }
    std::optional<FloatImage> rgb_img;
    if (!rgb->empty()) {
      std::string why;
      rgb_img = ReadImage(*rgb, &why);
      if (!rgb_img) {
        state.exit_code = UsageError(why);
        return;
      }
      if (rgb_img->width != map.width || rgb_img->height != map.height || rgb_img->channels < 3) {
        state.exit_code = UsageError(
            fmt::format("expected a {}x{} rgb image for --rgb, found {}x{} with {} channels",
                        map.width, map.height, rgb_img->width, rgb_img->height, rgb_img->channels));
        return;
      }
    }
    if (!design->empty()) {
      state.exit_code =
          WriteDesignTexture(map, rgb_img, *design, *profile, *out, *flag_out, *as_json);
      return;
    }
    auto r = TranslateTexture(map, *chain, &d);
    if (!r) {
      state.exit_code = DiagError(d, "translate failed");
      return;
    }
    if (r->out_of_range > 0) {
      std::string where;
      for (auto [x, y] : r->first_out_of_range)
        where += fmt::format("{}({},{})", where.empty() ? "" : " ", x, y);
      state.exit_code = UsageError(fmt::format(
          "[T031] {} texel(s) have n outside [m, MaxN] = [{}, {:.4f}] or not finite and cannot be "
          "encoded (first at {}); nothing written",
          r->out_of_range, *m, r->max_n, where));
      return;
    }
    std::string why = WriteImage(
        *out, RgbaImage(r->width, r->height, rgb_img, r->alpha, kFlatNormal), PixelType::kUint8);
    if (!why.empty()) {
      state.exit_code = UsageError(why);
      return;
    }
    int lo = 255, hi = 0;
    for (uint8_t a : r->alpha) lo = std::min<int>(lo, a), hi = std::max<int>(hi, a);
    if (*as_json) {
      fmt::print("{}\n", json{{"output", *out},
                              {"width", r->width},
                              {"height", r->height},
                              {"m", *m},
                              {"chain", ChainText(*chain)},
                              {"c", r->c},
                              {"max_n", r->max_n},
                              {"distinct_n", r->distinct_n},
                              {"alpha_min", lo},
                              {"alpha_max", hi}}
                             .dump(2));
      return;
    }
    fmt::print(
        "wrote {} ({}x{}): A' texels {}..{} from {} distinct n; set c#.a = K^(-1/m) = {:.6f}\n",
        *out, r->width, r->height, lo, hi, r->distinct_n, r->c);
  });
}

void RegisterShader(CLI::App* pow, CliState& state) {
  auto* cmd = pow->add_subcommand("shader",
                                  "Generate a commented ps.1.x shader using the power "
                                  "approximation");
  auto n = std::make_shared<double>(0);
  auto per_pixel = std::make_shared<bool>(false);
  auto m = std::make_shared<int>(8);
  auto profile = std::make_shared<std::string>("nv2x");
  auto optimize = std::make_shared<bool>(false);
  auto use = std::make_shared<std::string>("plain");
  auto chain_text = std::make_shared<std::string>();
  auto version = std::make_shared<std::string>();
  auto n_range = std::make_shared<std::string>();
  auto threshold = std::make_shared<double>(0.5);
  auto design = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  auto* n_opt = cmd->add_option("--n", *n, "Exponent for the whole shader");
  cmd->add_option("--design", *design,
                  "Per-pixel: a design from `ps1x pow table --per-pixel` (article, article-opt, "
                  "pre2, split; best = split), constants by exhaustive search");
  auto* pp = cmd->add_flag("--per-pixel", *per_pixel, "A' per pixel from a texture alpha");
  n_opt->excludes(pp);
  auto* m_opt = cmd->add_option("--m", *m, "Power m (1, 2, 4, 8, 16); required without --design");
  cmd->add_option("--profile", *profile, "Hardware profile (default nv2x)");
  cmd->add_flag("--optimize", *optimize, "Quantization-aware constants for the profile");
  cmd->add_option("--use", *use, "plain | phong | step | spot (default plain)");
  cmd->add_option("--chain", *chain_text, "Shifts, e.g. x4 (default) or x8 (ps.1.4)");
  cmd->add_option("--version", *version,
                  "1.1 .. 1.4 (default: 1.4 if the profile runs it, else 1.1)");
  cmd->add_option("--n-range", *n_range,
                  "Per-pixel: LO,HI the shared c is evaluated over (default m,MaxN)");
  cmd->add_option("--threshold", *threshold, "step: threshold in (0,1] (default 0.5)");
  cmd->add_option("-o,--output", *out, "Output .psh")->required();
  cmd->add_flag("--json", *as_json, "Print a JSON report");
  cmd->callback([=, &state] {
    if (n_opt->count() == 0 && !*per_pixel) {
      state.exit_code = UsageError("expected --n N or --per-pixel");
      return;
    }
    if (m_opt->count() == 0 && design->empty()) {
      state.exit_code = UsageError("expected --m M (or --design NAME)");
      return;
    }
    Diagnostics d;
    ShaderOptions o;
    auto u = ParseShaderUse(*use);
    if (!u) {
      state.exit_code =
          UsageError(fmt::format("expected --use plain, phong, step or spot, found '{}'", *use));
      return;
    }
    o.use = *u;
    if (!*per_pixel) o.n = *n;
    o.m = *m;
    o.optimize = *optimize;
    o.design = *design;
    o.threshold = *threshold;
    auto prof = ResolveProfile(*profile, &d);
    if (!prof) {
      state.exit_code = DiagError(d, "unknown profile");
      return;
    }
    o.profile = *prof;
    if (!chain_text->empty()) {
      auto c = ChainFor(*chain_text, *m, &d);
      if (!c) {
        state.exit_code = DiagError(d, "bad chain");
        return;
      }
      o.chain = *c;
    }
    if (!version->empty()) {
      int major = 0, minor = 0;
      if (std::sscanf(version->c_str(), "%d.%d", &major, &minor) != 2 || major != 1 || minor < 1 ||
          minor > 4) {
        state.exit_code =
            UsageError(fmt::format("expected --version 1.1 .. 1.4, found '{}'", *version));
        return;
      }
      o.version = 10 + minor;
    }
    if (!n_range->empty()) {
      if (std::sscanf(n_range->c_str(), "%lf,%lf", &o.n_min, &o.n_max) != 2) {
        state.exit_code = UsageError(fmt::format("expected --n-range LO,HI, found '{}'", *n_range));
        return;
      }
    }
    auto g = GeneratePowerShader(o, &d);
    if (!g) {
      state.exit_code = DiagError(d, "shader generation failed");
      return;
    }
    std::string why = WriteFileAtomic(*out, g->text);
    if (!why.empty()) {
      state.exit_code = UsageError(why);
      return;
    }
    if (*as_json) {
      json j = {{"output", *out},
                {"use", ShaderUseName(o.use)},
                {"version", fmt::format("ps.1.{}", g->version % 10)},
                {"profile", o.profile.name},
                {"m", o.m},
                {"arithmetic_slots", g->arithmetic_slots},
                {"texture_stages", g->texture_stages},
                {"max_n", g->max_n},
                {"fit_error", g->fit_error},
                {"float_fit_quantized_error", g->float_fit_quantized_error},
                {"quantized_error", g->quantized_error},
                {"optimized", o.optimize}};
      if (!o.design.empty()) j["design"] = g->design;
      if (o.n) {
        j["n"] = *o.n;
        j["a_prime"] = g->a_prime;
        j["b_prime"] = g->b_prime;
      } else {
        j["c"] = g->c;
      }
      fmt::print("{}\n", j.dump(2));
      return;
    }
    fmt::print(
        "wrote {} (ps.1.{}, {} arithmetic slots, {} texture stages); max error on 8-bit x "
        "under {}: float-fit {:.6f}{}\n",
        *out, g->version % 10, g->arithmetic_slots, g->texture_stages, o.profile.name,
        g->float_fit_quantized_error,
        o.optimize ? fmt::format(", optimized {:.6f}", g->quantized_error) : "");
  });
}

}  // namespace

void RegisterPowCommand(CLI::App& app, CliState& state) {
  auto* pow = app.add_subcommand(
      "pow",
      "The non-integer power function of Beaudoin & Guardado (ShaderX 2002): fit, "
      "tables, design search, max n, translate texture, shader generator");
  pow->require_subcommand(1);
  RegisterFit(pow, state);
  RegisterTable(pow, state);
  RegisterSearch(pow, state);
  RegisterMaxN(pow, state);
  RegisterTexture(pow, state);
  RegisterShader(pow, state);
}

}  // namespace ps1x::cli
