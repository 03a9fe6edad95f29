#include "run/run_options.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "common/parse_number.h"
#include "image/image_io.h"
#include "image/procedural.h"

namespace ps1x::run {
namespace {

struct FormatRow {
  TexelFormat format;
  const char* name;
};
constexpr FormatRow kFormats[] = {
    {TexelFormat::kRgba8, "rgba8"},
    {TexelFormat::kV8U8, "v8u8"},
    {TexelFormat::kQ8W8V8U8, "q8w8v8u8"},
};

// Output extensions -o accepts (the writer picks the file format from it).
constexpr const char* kOutputExtensions[] = {".png", ".tif", ".tiff", ".exr"};

std::string Found(std::string_view flag, std::string_view expected, std::string_view found) {
  return fmt::format("{}: expected {}, found '{}'", flag, expected, found);
}

std::vector<std::string_view> Split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  while (true) {
    size_t at = s.find(sep);
    parts.push_back(s.substr(0, at));
    if (at == std::string_view::npos) break;
    s = s.substr(at + 1);
  }
  return parts;
}

// 1..max_count numbers; components not given keep the values already in *out.
bool ParseVector(std::string_view text, int min_count, int max_count, glm::vec4* out) {
  std::vector<std::string_view> parts = Split(text, ',');
  if (static_cast<int>(parts.size()) < min_count || static_cast<int>(parts.size()) > max_count)
    return false;
  glm::vec4 v = *out;
  for (size_t i = 0; i < parts.size(); ++i)
    if (!ParseNumber(parts[i], &v[static_cast<glm::length_t>(i)])) return false;
  *out = v;
  return true;
}

// "<letter>N=VALUE" (letter empty for stage flags "N=VALUE"): the index and the value text.
bool SplitIndexed(std::string_view text, std::string_view letter, int count, int* index,
                  std::string_view* value) {
  size_t eq = text.find('=');
  if (eq == std::string_view::npos) return false;
  std::string_view key = text.substr(0, eq);
  if (key.substr(0, letter.size()) != letter) return false;
  if (!ParseInt(key.substr(letter.size()), 0, count - 1, index)) return false;
  *value = text.substr(eq + 1);
  return true;
}

// ORIGIN[:DU:DV]; missing ORIGIN components are (0,0,0,1), missing DU/DV ones 0.
bool ParseAffine(std::string_view text, AffineInput* out) {
  std::vector<std::string_view> parts = Split(text, ':');
  if (parts.size() != 1 && parts.size() != 3) return false;
  AffineInput a;
  a.origin = glm::vec4(0, 0, 0, 1);
  if (!ParseVector(parts[0], 1, 4, &a.origin)) return false;
  if (parts.size() == 3 &&
      (!ParseVector(parts[1], 1, 4, &a.du) || !ParseVector(parts[2], 1, 4, &a.dv)))
    return false;
  *out = a;
  return true;
}

bool ParseTrace(std::string_view text, int w, int h, std::pair<int, int>* out) {
  std::vector<std::string_view> parts = Split(text, ',');
  return parts.size() == 2 && ParseInt(parts[0], 0, w - 1, &out->first) &&
         ParseInt(parts[1], 0, h - 1, &out->second);
}

template <typename Row, size_t N, typename T>
bool LookUp(const Row (&table)[N], std::string_view name, T Row::*field, T* out) {
  for (const Row& r : table) {
    if (name == r.name) {
      *out = r.*field;
      return true;
    }
  }
  return false;
}

// One `N=nearest|linear[,wrap|clamp]` value: each word is a filter or a wrap mode, each at most
// once.
bool ParseSampler(std::string_view text, Sampler* out) {
  struct Word {
    const char* name;
    bool is_filter;
    Filter filter;
    Wrap wrap;
  };
  static constexpr Word kWords[] = {
      {"nearest", true, Filter::kNearest, Wrap::kWrap},
      {"linear", true, Filter::kLinear, Wrap::kWrap},
      {"wrap", false, Filter::kNearest, Wrap::kWrap},
      {"clamp", false, Filter::kNearest, Wrap::kClamp},
  };
  std::vector<std::string_view> parts = Split(text, ',');
  if (parts.size() > 2) return false;
  bool have_filter = false, have_wrap = false;
  Sampler s;
  for (std::string_view p : parts) {
    const Word* w = std::find_if(std::begin(kWords), std::end(kWords),
                                 [&](const Word& x) { return p == x.name; });
    if (w == std::end(kWords)) return false;
    bool& have = w->is_filter ? have_filter : have_wrap;
    if (have) return false;
    have = true;
    if (w->is_filter)
      s.filter = w->filter;
    else
      s.wrap = w->wrap;
  }
  *out = s;
  return true;
}

bool HasOutputExtension(const std::string& path) {
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* ext : kOutputExtensions) {
    std::string_view e(ext);
    if (lower.size() > e.size() && lower.compare(lower.size() - e.size(), e.size(), e) == 0)
      return true;
  }
  return false;
}

}  // namespace

void AddRunFlags(CLI::App* cmd, RunFlags* f) {
  cmd->add_option("shader", f->shader, "The .psh shader to run")->required();
  cmd->add_option("--profile", f->profile,
                  "Hardware profile: a built-in name or a .json file (default: nv2x for "
                  "ps.1.1-1.3, r200 for ps.1.4)");
  cmd->add_option("--size", f->size, "Frame size WxH, each side 1..8192 (default 256x256)");
  cmd->add_option("--engine", f->engine, "reference | multipass | fused (default reference)");
  auto repeat = [&](const char* name, std::vector<std::string>* into, const char* help) {
    cmd->add_option(name, *into, help)
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  };
  repeat("--const", &f->constants, "cN=r,g,b,a: set constant cN (overrides the shader's def)");
  repeat("--color", &f->colors,
         "vN=ORIGIN[:DU:DV]: colour input ORIGIN + u*DU + v*DV (default 1,1,1,1)");
  repeat("--texcoord", &f->texcoords,
         "tN=ORIGIN[:DU:DV]: texture coordinate ORIGIN + u*DU + v*DV (default (u,v,0,1))");
  repeat("--texture", &f->textures, "N=FILE|solid:r,g,b,a|ramp|checker:SIZE: bind stage N");
  repeat("--format", &f->formats, "N=rgba8|v8u8|q8w8v8u8: texel format of stage N (default rgba8)");
  repeat("--sampler", &f->samplers,
         "N=nearest|linear[,wrap|clamp]: sampler of stage N (default nearest,wrap)");
  repeat("--bumpenv", &f->bumpenvs,
         "N=m00,m01,m10,m11[,lscale,loffset]: bump-environment matrix of stage N");
  repeat("--projected", &f->projected,
         "N[=COUNT]: D3DTTFF_PROJECTED on stage N: ps.1.1-1.3 `tex` divides the first COUNT-1 "
         "coordinates by coordinate COUNT (2..4, default 4: by q); ps.1.4 ignores it");
  cmd->add_option(
      "-o,--output", f->output,
      "Write the final r0: .png/.tif as an 8-bit target holds it, .exr as exact values");
  cmd->add_option("--trace", f->trace, "X,Y: explain this pixel stage by stage");
  cmd->add_flag("--json", f->json, "Print a machine-readable JSON summary");
  cmd->add_option("--backend", f->backend, "GL backend of the GL engines: osmesa | egl");
  cmd->add_option("--dump", f->dump, "Write every stage's registers into this directory");
  cmd->add_flag("--force", f->force, "Allow --dump into an existing directory");
  cmd->footer(
      "Inputs: pixel (x, y), x right and y down from the top-left, has u = (x+0.5)/W and\n"
      "v = (y+0.5)/H; ORIGIN:DU:DV means ORIGIN + u*DU + v*DV. A vector has 1-4 comma-separated\n"
      "numbers: missing ORIGIN components are x=y=z=0, w=1; missing DU/DV components are 0.\n"
      "Defaults: tN = (u, v, 0, 1), v0 = v1 = (1, 1, 1, 1), constants 0 (--const overrides def),\n"
      "size 256x256, textures unbound, sampler nearest,wrap, format rgba8.\n"
      "Textures: ramp = 256x256 with (column, row, 0, 255); checker:SIZE = 256x256, 0/255 squares\n"
      "of SIZE texels (top-left black); solid:r,g,b,a = 1x1, each floor(v*255 + 0.5).\n"
      "-o: .png/.tif hold floor(clamp(r0, 0, 1) * 255 + 0.5) per channel, exactly as an 8-bit\n"
      "target; .exr holds r0's real values (count / grid denominator) as float.\n"
      "Exit: 0 ran, 1 invalid shader, 2 bad flag or input (nothing is written).");
}

// The per-stage flags: formats, samplers, bump matrices, projection and textures.
std::string ParseStageFlags(const RunFlags& f, ShaderInputs* inputs) {
  auto twice = [](std::string_view flag, std::string_view what, std::string_view text) {
    return fmt::format("{}: expected each {} at most once, found a second '{}'", flag, what, text);
  };
  std::array<TexelFormat, kMaxTextureStages> formats;
  formats.fill(TexelFormat::kRgba8);
  std::array<bool, kMaxTextureStages> format_seen{}, sampler_seen{}, bump_seen{}, texture_seen{};
  for (const std::string& text : f.formats) {
    int n = 0;
    std::string_view value;
    TexelFormat fmt_value = TexelFormat::kRgba8;
    if (!SplitIndexed(text, "", kMaxTextureStages, &n, &value) ||
        !LookUp(kFormats, value, &FormatRow::format, &fmt_value))
      return Found("--format", "N=rgba8|v8u8|q8w8v8u8 with N in 0..5", text);
    if (format_seen[static_cast<size_t>(n)]) return twice("--format", "stage N", text);
    format_seen[static_cast<size_t>(n)] = true;
    formats[static_cast<size_t>(n)] = fmt_value;
  }
  for (const std::string& text : f.samplers) {
    int n = 0;
    std::string_view value;
    Sampler s;
    if (!SplitIndexed(text, "", kMaxTextureStages, &n, &value) || !ParseSampler(value, &s))
      return Found("--sampler", "N=nearest|linear[,wrap|clamp] with N in 0..5", text);
    if (sampler_seen[static_cast<size_t>(n)]) return twice("--sampler", "stage N", text);
    sampler_seen[static_cast<size_t>(n)] = true;
    inputs->stages[static_cast<size_t>(n)].sampler = s;
  }
  for (const std::string& text : f.bumpenvs) {
    int n = 0;
    std::string_view value;
    if (!SplitIndexed(text, "", kMaxTextureStages, &n, &value))
      return Found("--bumpenv", "N=m00,m01,m10,m11[,lscale,loffset] with N in 0..5", text);
    std::vector<std::string_view> parts = Split(value, ',');
    std::array<float, 6> m{0, 0, 0, 0, 1, 0};  // lscale 1, loffset 0 when not given
    bool ok = parts.size() == 4 || parts.size() == 6;
    for (size_t i = 0; ok && i < parts.size(); ++i) ok = ParseNumber(parts[i], &m[i]);
    if (!ok) return Found("--bumpenv", "N=m00,m01,m10,m11[,lscale,loffset] with N in 0..5", text);
    if (bump_seen[static_cast<size_t>(n)]) return twice("--bumpenv", "stage N", text);
    bump_seen[static_cast<size_t>(n)] = true;
    inputs->stages[static_cast<size_t>(n)].bumpenv = BumpEnv{m[0], m[1], m[2], m[3], m[4], m[5]};
  }
  std::array<bool, kMaxTextureStages> projected_seen{};
  for (const std::string& text : f.projected) {
    int n = 0;
    std::string_view value;
    int count = 4;  // D3DTTFF_COUNT4: divide by q
    const bool ok = text.find('=') == std::string::npos
                        ? ParseInt(text, 0, kMaxTextureStages - 1, &n)
                        : SplitIndexed(text, "", kMaxTextureStages, &n, &value) &&
                              ParseInt(value, 2, 4, &count);
    if (!ok) return Found("--projected", "N or N=COUNT with N in 0..5 and COUNT in 2..4", text);
    if (projected_seen[static_cast<size_t>(n)]) return twice("--projected", "stage N", text);
    projected_seen[static_cast<size_t>(n)] = true;
    inputs->stages[static_cast<size_t>(n)].projected = count;
  }
  for (const std::string& text : f.textures) {
    int n = 0;
    std::string_view value;
    if (!SplitIndexed(text, "", kMaxTextureStages, &n, &value) || value.empty())
      return Found("--texture", "N=FILE|solid:r,g,b,a|ramp|checker:SIZE with N in 0..5", text);
    size_t i = static_cast<size_t>(n);
    if (texture_seen[i]) return twice("--texture", "stage N", text);
    texture_seen[i] = true;
    std::string reason;
    std::optional<Texture> tex;
    if (IsProceduralSpec(value)) {
      tex = MakeProceduralTexture(value, formats[i], &reason);
      if (!tex) return fmt::format("--texture: {}", reason);
    } else {
      tex = ReadTexture(std::string(value), formats[i], &reason);
      if (!tex) return fmt::format("--texture: cannot use '{}' for stage {}: {}", value, n, reason);
    }
    inputs->stages[i].bound = true;
    inputs->stages[i].texture = std::move(*tex);
  }
  for (size_t i = 0; i < format_seen.size(); ++i) {
    if (format_seen[i] && !texture_seen[i])
      return fmt::format("--format: stage {} has a format but no --texture", i);
  }
  return {};
}

std::string ParseRunFlags(const RunFlags& f, RunOptions* out) {
  RunOptions o;
  o.shader = f.shader;
  o.profile = f.profile;
  o.output = f.output;
  o.json = f.json;
  o.dump = f.dump;
  o.force = f.force;
  for (AffineInput& c : o.colors) c.origin = glm::vec4(1, 1, 1, 1);
  for (AffineInput& t : o.texcoords) {
    t.origin = glm::vec4(0, 0, 0, 1);
    t.du = glm::vec4(1, 0, 0, 0);
    t.dv = glm::vec4(0, 1, 0, 0);
  }

  if (!f.size.empty() && !ParseSize(f.size, kMaxRunSize, &o.width, &o.height))
    return Found("--size", "WxH with W and H in 1..8192", f.size);
  const std::optional<Engine> engine = ParseEngine(f.engine);
  if (!engine) return Found("--engine", "reference, multipass or fused", f.engine);
  o.engine = *engine;
  const std::optional<Backend> backend = ParseBackend(f.backend);
  if (!backend) return Found("--backend", "osmesa or egl", f.backend);
  o.backend = *backend;
  if (!f.output.empty() && !HasOutputExtension(f.output))
    return Found("-o", "a file name ending in .png, .tif, .tiff or .exr", f.output);
  if (!f.trace.empty()) {
    std::pair<int, int> xy;
    if (!ParseTrace(f.trace, o.width, o.height, &xy))
      return Found("--trace",
                   fmt::format("X,Y with X in 0..{} and Y in 0..{}", o.width - 1, o.height - 1),
                   f.trace);
    o.trace = xy;
  }

  // Each register or stage may be given once per flag: a second value is more likely a typo
  // than an intended override.
  auto twice = [](std::string_view flag, std::string_view what, std::string_view text) {
    return fmt::format("{}: expected each {} at most once, found a second '{}'", flag, what, text);
  };

  std::array<bool, kMaxColors> color_seen{};
  for (const std::string& text : f.colors) {
    int n = 0;
    std::string_view value;
    AffineInput a;
    if (!SplitIndexed(text, "v", kMaxColors, &n, &value) || !ParseAffine(value, &a))
      return Found("--color", "vN=ORIGIN[:DU:DV] with N in 0..1 and 1-4 numbers per vector", text);
    if (color_seen[static_cast<size_t>(n)]) return twice("--color", "vN", text);
    color_seen[static_cast<size_t>(n)] = true;
    o.colors[static_cast<size_t>(n)] = a;
  }
  std::array<bool, kMaxTextureStages> texcoord_seen{};
  for (const std::string& text : f.texcoords) {
    int n = 0;
    std::string_view value;
    AffineInput a;
    if (!SplitIndexed(text, "t", kMaxTextureStages, &n, &value) || !ParseAffine(value, &a))
      return Found("--texcoord", "tN=ORIGIN[:DU:DV] with N in 0..5 and 1-4 numbers per vector",
                   text);
    if (texcoord_seen[static_cast<size_t>(n)]) return twice("--texcoord", "tN", text);
    texcoord_seen[static_cast<size_t>(n)] = true;
    o.texcoords[static_cast<size_t>(n)] = a;
  }
  for (const std::string& text : f.constants) {
    int n = 0;
    std::string_view value;
    glm::vec4 c{0, 0, 0, 0};
    if (!SplitIndexed(text, "c", kMaxConstants, &n, &value) || !ParseVector(value, 4, 4, &c))
      return Found("--const", "cN=r,g,b,a with N in 0..7", text);
    size_t i = static_cast<size_t>(n);
    if (o.inputs.constant_set[i]) return twice("--const", "cN", text);
    o.inputs.constants[i] = c;
    o.inputs.constant_set[i] = true;
  }

  if (std::string error = ParseStageFlags(f, &o.inputs); !error.empty()) return error;
  *out = std::move(o);
  return {};
}

void FillPixelInputs(const RunOptions& options, unsigned color_mask, unsigned texcoord_mask,
                     PixelInputs* pixels) {
  pixels->width = options.width;
  pixels->height = options.height;
  for (size_t i = 0; i < options.colors.size(); ++i) {
    pixels->color[i].clear();
    if (color_mask & (1u << i))
      pixels->color[i] = EvaluateAffine(options.colors[i], options.width, options.height);
  }
  for (size_t i = 0; i < options.texcoords.size(); ++i) {
    pixels->texcoord[i].clear();
    if (texcoord_mask & (1u << i))
      pixels->texcoord[i] = EvaluateAffine(options.texcoords[i], options.width, options.height);
  }
}

}  // namespace ps1x::run
