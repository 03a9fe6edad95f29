// `ps1x pow fit|table|maxn|texture|shader`: the seed's technique as a toolkit (issue 5,
// docs/technique.md): the minimax fit, its tables, the largest exponent a modifier chain reaches,
// per-texel A' textures, quantization-aware constants and generated ps.1.x shaders.
// Exit 0 ok, 2 bad input (one line on stderr); every output file is written atomically.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "common/atomic_file.h"
#include "image/image_io.h"
#include "power/chain.h"
#include "power/fit.h"
#include "power/quantize.h"
#include "power/shader_gen.h"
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
                "of the list for each m); adds a worst-case row");
  auto* fmt_json = cmd->add_flag("--json", *as_json, "Print JSON");
  cmd->add_flag("--csv", *as_csv, "Print CSV")->excludes(fmt_json);
  cmd->callback([=, &state] {
    std::string why;
    auto m_list = ParseIntList(*ms, &why);
    if (!m_list) {
      state.exit_code = UsageError(why);
      return;
    }
    auto n_list = ParseNumberList(*ns, &why);
    if (!n_list) {
      state.exit_code = UsageError(why);
      return;
    }
    std::optional<Profile> prof;
    if (!profile->empty()) {
      Diagnostics d;
      prof = ResolveProfile(*profile, &d);
      if (!prof) {
        state.exit_code = DiagError(d, "unknown profile");
        return;
      }
    } else if (*optimize || *per_pixel) {
      state.exit_code = UsageError("--optimize and --per-pixel need --profile P");
      return;
    }
    json rows = json::array();
    json worst_rows = json::array();
    for (int m : *m_list) {
      std::optional<ModifierChain> chain;
      std::optional<MaxNResult> maxn;
      if (prof) {
        if (!ChainLevels(m)) {
          state.exit_code = UsageError(
              fmt::format("expected m a power of two in [1, 64] with --profile, found {}", m));
          return;
        }
        chain = UniformChain(m, 2);
        maxn = MaxN(*chain, nullptr);
      }
      std::vector<double> pp_ns;
      for (double n : *n_list) {
        // In a list, m bounds the smallest usable n (the default lists pair n = 8 with m = 16);
        // a value no m of the list can use is rejected below, as `pow fit` rejects it.
        if (n < m && n >= *std::min_element(m_list->begin(), m_list->end())) continue;
        FitOutcome f = Fit(n, m);
        if (!f.fit) {
          state.exit_code = DiagError(f.diagnostics, "fit failed");
          return;
        }
        json row = FitJson(*f.fit);
        if (prof) {
          row["profile"] = prof->name;
          if (n > maxn->max_n) {
            row["quantized"] = nullptr;  // A' > 1: not encodable with this chain
          } else if (*per_pixel) {
            pp_ns.push_back(n);
          } else {
            Diagnostics d;
            auto q =
                OptimizeUniform(*f.fit, *chain, *prof, &d, *optimize ? kDefaultConstantWindow : 0);
            if (!q) {
              state.exit_code = DiagError(d, "quantized evaluation failed");
              return;
            }
            row["float_fit_error"] = q->float_fit.error;
            row["a_prime"] = q->float_fit.a_prime;
            row["b_prime"] = q->float_fit.b_prime;
            if (*optimize) {
              row["optimized_error"] = q->optimized.error;
              row["optimized_a_prime"] = q->optimized.a_prime;
              row["optimized_b_prime"] = q->optimized.b_prime;
            }
          }
        }
        rows.push_back(row);
      }
      if (prof && *per_pixel && !pp_ns.empty()) {
        Diagnostics d;
        auto q = *optimize ? OptimizePerPixel(pp_ns, *chain, *prof, &d)
                           : OptimizePerPixel(pp_ns, *chain, *prof, &d, 0, 0);
        if (!q) {
          state.exit_code = DiagError(d, "per-pixel evaluation failed");
          return;
        }
        for (const auto& e : q->entries)
          for (auto& row : rows)
            if (row["m"] == m && row["n"] == e.n) {
              row["float_fit_error"] = e.fit_error;
              row["fit_texel"] = e.fit_texel;
              row["c"] = q->c_fit;
              if (*optimize) {
                row["optimized_error"] = e.best_error;
                row["optimized_texel"] = e.best_texel;
                row["optimized_c"] = q->c_best;
              }
            }
        json w = {{"m", m},
                  {"n_min", pp_ns.front()},
                  {"n_max", pp_ns.back()},
                  {"profile", prof->name},
                  {"c", q->c_fit},
                  {"worst_float_fit_error", q->worst_fit}};
        if (*optimize) {
          w["optimized_c"] = q->c_best;
          w["worst_optimized_error"] = q->worst_best;
        }
        worst_rows.push_back(w);
      }
    }
    auto num = [](const json& j, const char* key) {
      return j.contains(key) && j[key].is_number() ? fmt::format("{:.6f}", j[key].get<double>())
                                                   : std::string("-");
    };
    if (*as_json) {
      json out = {{"rows", rows}};
      if (!worst_rows.empty()) out["worst_case"] = worst_rows;
      fmt::print("{}\n", out.dump(2));
      return;
    }
    if (*as_csv) {
      fmt::print("m,n,a,b,k,max_error{}\n", prof ? ",float_fit_error,optimized_error" : "");
      for (const auto& r : rows) {
        fmt::print("{},{},{:.9g},{:.9g},{:.9g},{:.9g}", r["m"].get<int>(), r["n"].get<double>(),
                   r["a"].get<double>(), r["b"].get<double>(), r["k"].get<double>(),
                   r["max_error"].get<double>());
        if (prof) fmt::print(",{},{}", num(r, "float_fit_error"), num(r, "optimized_error"));
        fmt::print("\n");
      }
      return;
    }
    fmt::print("{:>3} {:>9} {:>11} {:>11} {:>9} {:>10}", "m", "n", "A", "B", "k", "max error");
    if (prof)
      fmt::print("  {:>12} {:>12}", fmt::format("{} fit", prof->name),
                 *optimize ? "optimized" : "");
    fmt::print("\n");
    for (const auto& r : rows) {
      fmt::print("{:>3} {:>9g} {:>11.6f} {:>11.6f} {:>9.6f} {:>10.6f}", r["m"].get<int>(),
                 r["n"].get<double>(), r["a"].get<double>(), r["b"].get<double>(),
                 r["k"].get<double>(), r["max_error"].get<double>());
      if (prof) {
        if (r.contains("quantized") && r["quantized"].is_null())
          fmt::print("  {:>12} {:>12}", "n > MaxN", "");
        else
          fmt::print("  {:>12} {:>12}", num(r, "float_fit_error"),
                     *optimize ? num(r, "optimized_error") : "");
      }
      fmt::print("\n");
    }
    for (const auto& w : worst_rows)
      fmt::print("worst over n in [{:g}, {:g}], m = {}: float-fit c = {:.6f}: {:.6f}{}\n",
                 w["n_min"].get<double>(), w["n_max"].get<double>(), w["m"].get<int>(),
                 w["c"].get<double>(), w["worst_float_fit_error"].get<double>(),
                 *optimize
                     ? fmt::format("; optimized c = {:.6f}: {:.6f}", w["optimized_c"].get<double>(),
                                   w["worst_optimized_error"].get<double>())
                     : "");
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

void RegisterTexture(CLI::App* pow, CliState& state) {
  auto* cmd = pow->add_subcommand("texture",
                                  "Translate a per-texel exponent map into A' in an "
                                  "8-bit alpha channel (the seed's TranslateTexture)");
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
  cmd->add_option("--m", *m, "Power m (a power of two)")->required();
  cmd->add_option("--chain", *chain_text, "Shifts, e.g. x4 (default) or x2,x4,x4,x4");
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
    Diagnostics d;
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
      if (std::sscanf(size->c_str(), "%dx%d", &map.width, &map.height) != 2 || map.width <= 0 ||
          map.height <= 0 || map.width > 16384 || map.height > 16384) {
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
    FloatImage img;
    img.width = r->width;
    img.height = r->height;
    img.channels = 4;
    img.pixels.resize(static_cast<size_t>(img.width) * img.height * 4);
    const float flat[3] = {128.0f / 255, 128.0f / 255, 1.0f};
    for (size_t i = 0; i < r->alpha.size(); ++i) {
      for (int c = 0; c < 3; ++c)
        img.pixels[4 * i + c] = rgb_img ? rgb_img->pixels[i * rgb_img->channels + c] : flat[c];
      img.pixels[4 * i + 3] = r->alpha[i] / 255.0f;  // exact: WriteImage rounds v*255 to nearest
    }
    std::string why = WriteImage(*out, img, PixelType::kUint8);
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
  auto out = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  auto* n_opt = cmd->add_option("--n", *n, "Exponent for the whole shader");
  auto* pp = cmd->add_flag("--per-pixel", *per_pixel, "A' per pixel from a texture alpha");
  n_opt->excludes(pp);
  cmd->add_option("--m", *m, "Power m (1, 2, 4, 8, 16)")->required();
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
  auto* pow = app.add_subcommand("pow",
                                 "The seed's non-integer power function: fit, tables, max n, "
                                 "translate texture, shader generator");
  pow->require_subcommand(1);
  RegisterFit(pow, state);
  RegisterTable(pow, state);
  RegisterMaxN(pow, state);
  RegisterTexture(pow, state);
  RegisterShader(pow, state);
}

}  // namespace ps1x::cli
