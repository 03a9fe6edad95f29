#include "scene/build.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <map>

#include "asm/parser.h"
#include "common/atomic_file.h"
#include "image/image_io.h"
#include "power/chain.h"
#include "power/design.h"
#include "power/fit.h"
#include "power/shader_gen.h"
#include "power/translate.h"
#include "validate/validate.h"

namespace ps1x::scene {

namespace {

namespace fs = std::filesystem;

void Error(Diagnostics* d, const Scene& s, const std::string& code, const std::string& msg) {
  d->push_back({Severity::kError, code, s.file, {}, msg});
}

std::string Resolve(const Scene& s, const std::string& path) {
  fs::path p(path);
  if (p.is_absolute()) return path;
  return (fs::path(s.file).parent_path() / p).lexically_normal().string();
}

uint8_t ToUnorm8(float v) {
  return static_cast<uint8_t>(std::clamp(std::floor(v * 255.0f + 0.5f), 0.0f, 255.0f));
}

Texture MakeTexture(int size, const std::string& label) {
  Texture t;
  t.width = t.height = size;
  t.texels.assign(static_cast<size_t>(4 * size * size), 0);
  t.label = label;
  return t;
}

// An RGBA colour plane as an 8-bit texture.
Texture ColorTexture(const Plane<glm::vec4>& p, const std::string& label) {
  Texture t = MakeTexture(p.size, label);
  for (size_t i = 0; i < p.values.size(); ++i)
    for (int c = 0; c < 4; ++c) t.texels[4 * i + static_cast<size_t>(c)] = ToUnorm8(p.values[i][c]);
  return t;
}

// Reads a colour map file into a plane (for ExactPhong) through OpenImageIO.
std::optional<Plane<glm::vec4>> ReadColorPlane(const Scene& s, const TextureSpec& spec,
                                               const std::string& key, Diagnostics* d) {
  std::string why;
  auto tex = ReadTexture(Resolve(s, spec.file), TexelFormat::kRgba8, &why);
  if (!tex) {
    Error(d, s, "S101", fmt::format("{}: {}", key, why));
    return std::nullopt;
  }
  if (tex->width != tex->height) {
    Error(d, s, "S101",
          fmt::format("{}: expected a square texture, found {}x{}", key, tex->width, tex->height));
    return std::nullopt;
  }
  Plane<glm::vec4> p;
  p.size = tex->width;
  p.values.resize(static_cast<size_t>(p.size * p.size));
  for (size_t i = 0; i < p.values.size(); ++i)
    for (int c = 0; c < 4; ++c)
      p.values[i][c] = tex->texels[4 * i + static_cast<size_t>(c)] / 255.0f;
  return p;
}

std::optional<Plane<glm::vec4>> MaterialColor(const Scene& s, const TextureSpec& spec,
                                              const glm::vec3& fallback, const std::string& key,
                                              Diagnostics* d) {
  if (spec.kind == TextureSpec::Kind::kFile) return ReadColorPlane(s, spec, key, d);
  return ColorMap(spec, fallback);
}

glm::vec3 ToLight(const Light& l, const glm::vec3& p) {
  return l.directional ? glm::normalize(l.vector) : glm::normalize(l.vector - p);
}

// 0.5 (v + 1): a signed unit vector as a colour (docs/technique.md section 5).
glm::vec4 Encode(const glm::vec3& v) {
  return glm::vec4(0.5f * (v + 1.0f), 1.0f);
}

glm::vec3 InTangentSpace(const Vertex& v, const glm::vec3& w) {
  return {glm::dot(w, v.tangent), glm::dot(w, v.bitangent), glm::dot(w, v.normal)};
}

bool SamplesStage(const Plan& plan, int stage) {
  for (const auto& use : plan.inputs)
    if (use.reg.file == RegFile::kTexture && use.reg.index == stage) return true;
  return false;
}

glm::mat4 ViewProjection(const Scene& s) {
  glm::mat4 view = glm::lookAt(s.camera.eye, s.camera.target, s.camera.up);
  glm::mat4 proj =
      glm::perspective(glm::radians(s.camera.fov_degrees),
                       static_cast<float>(s.width) / static_cast<float>(s.height), 0.1f, 100.0f);
  return proj * view;
}

void WarnExtraLights(const Scene& s, Diagnostics* d) {
  if (s.lights.size() <= 1) return;
  d->push_back({Severity::kWarning,
                "S110",
                s.file,
                {},
                fmt::format("lights: the generated shaders light with one light; using lights[0] "
                            "and ignoring {} more",
                            s.lights.size() - 1)});
}

// Rasterizes every object once, with depth, so each pixel has one owner.
Framebuffer RasterizeScene(const Scene& s, const Light& light) {
  Framebuffer fb = MakeFramebuffer(s.width, s.height);
  const glm::mat4 vp = ViewProjection(s);
  for (size_t i = 0; i < s.objects.size(); ++i) {
    Mesh mesh = Tessellate(s.objects[i]);
    std::vector<VertexInputs> vin(mesh.vertices.size());
    for (size_t k = 0; k < mesh.vertices.size(); ++k) {
      const Vertex& v = mesh.vertices[k];
      glm::vec3 l = ToLight(light, v.position);
      glm::vec3 e = glm::normalize(s.camera.eye - v.position);
      glm::vec3 h = glm::normalize(l + e);
      vin[k].color0 = Encode(InTangentSpace(v, l));
      vin[k].color1 = Encode(InTangentSpace(v, h));
      vin[k].texcoord = glm::vec4(v.uv, 0.0f, 1.0f);
    }
    Rasterize(mesh, vin, vp, static_cast<int>(i), &fb);
  }
  return fb;
}

// What each object owns after the depth test: its bounding rectangle and its pixel count.
struct Coverage {
  PixelRect rect;
  int64_t covered = 0;
};

std::vector<Coverage> ObjectCoverage(const Framebuffer& fb, size_t objects) {
  struct Bounds {
    int x0 = INT_MAX, y0 = INT_MAX, x1 = -1, y1 = -1;
    int64_t covered = 0;
  };
  std::vector<Bounds> b(objects);
  for (int y = 0; y < fb.height; ++y)
    for (int x = 0; x < fb.width; ++x) {
      const int o =
          fb.owner[static_cast<size_t>(y) * static_cast<size_t>(fb.width) + static_cast<size_t>(x)];
      if (o < 0) continue;
      Bounds& ob = b[static_cast<size_t>(o)];
      ob.x0 = std::min(ob.x0, x);
      ob.y0 = std::min(ob.y0, y);
      ob.x1 = std::max(ob.x1, x);
      ob.y1 = std::max(ob.y1, y);
      ++ob.covered;
    }
  std::vector<Coverage> out(objects);
  for (size_t i = 0; i < objects; ++i)
    if (b[i].covered > 0)
      out[i] = {{b[i].x0, b[i].y0, b[i].x1 - b[i].x0 + 1, b[i].y1 - b[i].y0 + 1}, b[i].covered};
  return out;
}

// The map kinds the scene build can make: no normal map files yet, faceted exponent maps only.
bool CheckMaps(const Scene& s, const Material& mat, const std::string& key, Diagnostics* d) {
  if (mat.normal_map.kind == TextureSpec::Kind::kFile) {
    Error(d, s, "S103",
          fmt::format("{}.material.normal_map: normal map files are not supported yet; "
                      "expected {{\"procedural\": \"wrinkled\"}} or no normal map",
                      key));
    return false;
  }
  const auto kind = mat.exponent_map.kind;
  if (kind != TextureSpec::Kind::kNone && kind != TextureSpec::Kind::kFaceted) {
    Error(d, s, "S103",
          fmt::format("{}.material.exponent_map: expected {{\"procedural\": \"faceted\"}}", key));
    return false;
  }
  if (!mat.design.empty() && (kind == TextureSpec::Kind::kNone || mat.use != "phong" ||
                              !mat.shader.empty() || !power::FindDesign(mat.design))) {
    Error(d, s, "S107",
          fmt::format("{}.material.design: expected a generated \"phong\" material with an "
                      "exponent_map (a design is a per-pixel exponent chain), found design "
                      "\"{}\"{}",
                      key, mat.design, kind == TextureSpec::Kind::kNone ? " without one" : ""));
    return false;
  }
  return true;
}

// The power toolkit's options for a generated material, from the light and the material.
std::optional<power::ShaderOptions> GeneratorOptions(const Scene& s, const Object& o,
                                                     const Profile& profile, const Light& light,
                                                     const std::string& key, Diagnostics* d) {
  const Material& mat = o.material;
  const bool per_pixel = mat.exponent_map.kind != TextureSpec::Kind::kNone;
  power::ShaderOptions gen;
  gen.use = mat.use == "spot" ? power::ShaderUse::kSpot : power::ShaderUse::kPhong;
  if (!per_pixel) gen.n = mat.n;
  gen.m = mat.m;
  gen.chain = power::UniformChain(mat.m, 2);
  gen.profile = profile;
  gen.version = profile.Runs(11) ? 11 : 14;
  gen.optimize = mat.optimize;
  if (per_pixel) {
    gen.n_min = mat.exponent_map.n_min;
    gen.n_max = mat.exponent_map.n_max;
  }
  if (const power::Design* design = power::FindDesign(mat.design)) {
    gen.design = design->name;
    gen.m = design->m();
    gen.chain = design->chain;
  }
  for (int c = 0; c < 3; ++c) {
    gen.ambient[c] = mat.ambient[c] * light.ambient[c];
    gen.diffuse[c] = light.diffuse[c];
    gen.specular[c] = light.specular[c];
    gen.light[c] = light.diffuse[c];
  }
  if (gen.use == power::ShaderUse::kSpot) {
    if (o.type == Object::Type::kSphere || !light.spot_axis || light.directional) {
      Error(d, s, "S104",
            fmt::format("{}.material.use: \"spot\" needs a plane or quad lit by a "
                        "point light with a \"spot\" cone (its tangent frame must be "
                        "constant so the axis is one constant)",
                        key));
      return std::nullopt;
    }
    // The cone test is (surface-to-light) . (-axis) in the plane's constant tangent frame.
    Mesh m = Tessellate(o);
    glm::vec3 axis = InTangentSpace(m.vertices.front(), -glm::normalize(*light.spot_axis));
    gen.spot_axis = {axis.x, axis.y, axis.z};
  }
  return gen;
}

// The shader text: a file, or generated by the power toolkit (`gen` then holds its options).
bool ShaderText(const Scene& s, const Object& o, const Light& light, const std::string& key,
                ObjectJob* job, power::ShaderOptions* gen, Diagnostics* d) {
  const Material& mat = o.material;
  if (!mat.shader.empty()) {
    std::string path = Resolve(s, mat.shader), why;
    if (!ReadFileLimited(path, kMaxShaderBytes, &job->shader_text, &why)) {
      Error(d, s, "S101", fmt::format("{}.material.shader: {}", key, why));
      return false;
    }
    job->shader_origin = path;
    return true;
  }
  auto options = GeneratorOptions(s, o, job->profile, light, key, d);
  if (!options) return false;
  *gen = *options;
  Diagnostics gd;
  auto shader = power::GeneratePowerShader(*gen, &gd);
  if (!shader) {
    for (auto& g : gd) Error(d, s, "S105", fmt::format("{}.material: {}", key, g.message));
    return false;
  }
  job->shader_text = shader->text;
  const bool per_pixel = !gen->n.has_value();
  job->shader_origin =
      fmt::format("generated: {}, {}, m = {}{}", power::ShaderUseName(gen->use),
                  per_pixel ? fmt::format("n in [{:g}, {:g}] per pixel", gen->n_min, gen->n_max)
                            : fmt::format("n = {:g}", mat.n),
                  gen->m, gen->design.empty() ? "" : ", design " + gen->design);
  return true;
}

// Parses and validates the job's shader for its profile; sets program and plan.
bool CompileShader(ObjectJob* job, Diagnostics* d) {
  auto parsed = Parse(job->shader_text, job->shader_origin);
  if (!parsed.program || HasErrors(parsed.diagnostics)) {
    d->insert(d->end(), parsed.diagnostics.begin(), parsed.diagnostics.end());
    return false;
  }
  ValidationResult vr = Validate(*parsed.program, &job->profile);
  if (!vr.valid()) {
    d->insert(d->end(), vr.diagnostics.begin(), vr.diagnostics.end());
    return false;
  }
  job->program = *parsed.program;
  job->plan = vr.report.plan ? *vr.report.plan : MakePlan(job->program);
  return true;
}

// The rasterized inputs over the job's rectangle: coverage where the object owns the pixel,
// v0, v1, and texture coordinates for the stages the shader samples; the material's constants.
void CropInputs(const Scene& s, const Framebuffer& fb, const Material& mat, ObjectJob* job) {
  const PixelRect& r = job->rect;
  const size_t n = r.Pixels();
  PixelInputs& px = job->inputs.pixels;
  px.width = r.width;
  px.height = r.height;
  px.background = s.background;
  px.coverage.resize(n);
  px.color[0].resize(n);
  px.color[1].resize(n);
  bool sampled = false;
  for (int t = 0; t < kMaxTextureStages; ++t) sampled |= SamplesStage(job->plan, t);
  std::vector<glm::vec4> texcoord(sampled ? n : 0);
  for (size_t i = 0; i < n; ++i) {
    const size_t f = r.FrameIndex(i, fb.width);
    px.coverage[i] = fb.owner[f] == job->object;
    px.color[0][i] = fb.color0[f];
    px.color[1][i] = fb.color1[f];
    if (sampled) texcoord[i] = fb.texcoord[f];
  }
  for (int t = 0; t < kMaxTextureStages; ++t)
    if (SamplesStage(job->plan, t)) px.texcoord[static_cast<size_t>(t)] = texcoord;
  for (const auto& [index, value] : mat.constants) {
    job->inputs.constants[static_cast<size_t>(index)] = value;
    job->inputs.constant_set[static_cast<size_t>(index)] = true;
  }
}

// Maps and textures made once per build: objects that share a map spec (Figure 12's 16 spheres
// use three normal maps, two exponent maps and two specular maps) share its planes.
struct MapCache {
  std::map<std::string, Plane<glm::vec3>> normals;
  std::map<std::string, Plane<float>> exponents;
  std::map<std::string, Plane<glm::vec4>> colors;
  struct Stage0 {
    Texture texture;
    std::vector<uint8_t> flag;  // a split design's regime flag per texel (255 high, 0 low)
  };
  std::map<std::string, Stage0> stage0;
};

// Every field of a spec, floats in hexadecimal (exact): equal keys make equal maps.
std::string SpecKey(const TextureSpec& t) {
  auto v4 = [](const glm::vec4& v) {
    return fmt::format("{:a},{:a},{:a},{:a}", v.x, v.y, v.z, v.w);
  };
  return fmt::format("{}|{}|{}|{}|{:a}|{:a}|{}|{:a}|{:a}|{}|{}", static_cast<int>(t.kind), t.file,
                     v4(t.color), v4(t.spot_color), t.amplitude, t.frequency, t.facets, t.n_min,
                     t.n_max, t.size, t.seed);
}

std::string ChainKey(const power::ModifierChain& chain) {
  return fmt::format("{}", fmt::join(chain.shifts, ","));
}

template <typename T, typename Make>
const T& Cached(std::map<std::string, T>* cache, const std::string& key, const Make& make) {
  auto it = cache->find(key);
  if (it == cache->end()) it = cache->emplace(key, make()).first;
  return it->second;
}

// A' texels of the exponent map under the article's chain (TranslateTexture), or nullopt with
// an S106 error.
std::optional<std::vector<uint8_t>> ArticleTexels(const Scene& s, const Material& mat,
                                                  const power::ModifierChain& chain,
                                                  const power::ExponentMap& em,
                                                  const std::string& key, Diagnostics* d) {
  std::vector<float> distinct = em.n;  // a map holds few exponents (its facets)
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  power::PrefetchFits(std::vector<double>(distinct.begin(), distinct.end()), chain.m());
  Diagnostics td;
  auto tr = power::TranslateTexture(em, chain, &td);
  if (tr && tr->out_of_range == 0) return tr->alpha;
  Error(
      d, s, "S106",
      tr ? fmt::format("{}.material.exponent_map: {} texels have n outside [{}, {:.2f}] "
                       "(first at {},{}); expected n_min >= m and n_max <= MaxN",
                       key, tr->out_of_range, mat.m, tr->max_n,
                       tr->first_out_of_range.front().first, tr->first_out_of_range.front().second)
         : fmt::format("{}.material.exponent_map: {}", key,
                       td.empty() ? "cannot translate" : td[0].message));
  return std::nullopt;
}

// A' texels (and a split's flag) of a design for the exponent map: the shared c from the same
// search over the integer n of [n_min, n_max] as the design's shader (GenerateDesignShader).
bool DesignTexels(const Scene& s, const Material& mat, const Profile& profile,
                  const power::ExponentMap& em, const std::string& key, MapCache::Stage0* out,
                  std::vector<uint8_t>* alpha, Diagnostics* d) {
  Diagnostics td;
  auto t = power::TranslateForDesign(em.n, em.width, em.height, *power::FindDesign(mat.design),
                                     mat.exponent_map.n_min, mat.exponent_map.n_max, profile, &td);
  if (!t) {
    Error(d, s, "S106",
          fmt::format("{}.material.design: {}", key,
                      td.empty() ? "the design search failed" : td[0].message));
    return false;
  }
  if (t->out_of_range > 0) {
    Error(d, s, "S106",
          fmt::format("{}.material.exponent_map: {} texels have n outside [{:g}, {:g}] (first at "
                      "{},{})",
                      key, t->out_of_range, mat.exponent_map.n_min, mat.exponent_map.n_max,
                      t->first_out_of_range.first, t->first_out_of_range.second));
    return false;
  }
  *alpha = t->alpha;
  out->flag = t->flag;
  return true;
}

// Stage 0 of the generated layouts: the normal map in rgb, A' (the exponent map translated by
// the chain or the design) in alpha, or 255 with a constant exponent.
std::optional<MapCache::Stage0> NormalExponentTexture(const Scene& s, const Material& mat,
                                                      const power::ModifierChain& chain,
                                                      const std::string& key, const ObjectJob& job,
                                                      Diagnostics* d) {
  const bool per_pixel = mat.exponent_map.kind != TextureSpec::Kind::kNone;
  const int size = std::max(job.normals.size, job.exponents.size);
  MapCache::Stage0 out;
  out.texture = MakeTexture(size, per_pixel ? "normal map + A' (exponent map)" : "normal map");
  std::vector<uint8_t> alpha(static_cast<size_t>(size * size), 255);
  if (per_pixel) {
    power::ExponentMap em;
    em.width = em.height = size;
    em.n.resize(static_cast<size_t>(size * size));
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        em.n[static_cast<size_t>(y * size + x)] =
            job.exponents.At(x * job.exponents.size / size, y * job.exponents.size / size);
    if (!mat.design.empty()) {
      if (!DesignTexels(s, mat, job.profile, em, key, &out, &alpha, d)) return std::nullopt;
    } else {
      auto a = ArticleTexels(s, mat, chain, em, key, d);
      if (!a) return std::nullopt;
      alpha = std::move(*a);
    }
  }
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      size_t idx = static_cast<size_t>(y * size + x);
      glm::vec3 n = job.normals.At(x * job.normals.size / size, y * job.normals.size / size);
      for (int c = 0; c < 3; ++c)
        out.texture.texels[4 * idx + static_cast<size_t>(c)] = ToUnorm8(0.5f * (n[c] + 1.0f));
      out.texture.texels[4 * idx + 3] = alpha[idx];
    }
  return out;
}

// Stage 1 of a split design: the diffuse colour in rgb and the regime flag (flag_size squared
// texels) in alpha, both resampled (nearest) to the larger of the two sizes.
Texture DiffuseFlagTexture(const Plane<glm::vec4>& diffuse, const std::vector<uint8_t>& flag,
                           int flag_size) {
  const int size = std::max(diffuse.size, flag_size);
  Texture t = MakeTexture(size, "diffuse + regime flag (alpha)");
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const size_t idx = static_cast<size_t>(y * size + x);
      const glm::vec4 c = diffuse.At(x * diffuse.size / size, y * diffuse.size / size);
      for (int k = 0; k < 3; ++k) t.texels[4 * idx + static_cast<size_t>(k)] = ToUnorm8(c[k]);
      t.texels[4 * idx + 3] =
          flag[static_cast<size_t>((y * flag_size / size) * flag_size + x * flag_size / size)];
    }
  return t;
}

// The material's maps (float, kept for ExactPhong) and the textures of the stages the shader
// samples. Generated layouts: stage 0 = normal map (rgb) + A' (alpha), stage 1 = diffuse
// colour (a split design: its regime flag in alpha), stage 2 = specular colour; other stages
// stay unbound (they sample (0,0,0,1)).
bool BuildTextures(const Scene& s, const Material& mat, const power::ModifierChain& chain,
                   const std::string& key, MapCache* cache, ObjectJob* job, Diagnostics* d) {
  job->normals =
      Cached(&cache->normals, SpecKey(mat.normal_map), [&] { return NormalMap(mat.normal_map); });
  const std::string exponent_key = fmt::format("{}|{:a}", SpecKey(mat.exponent_map), mat.n);
  job->exponents =
      Cached(&cache->exponents, exponent_key, [&] { return ExponentMap(mat.exponent_map, mat.n); });
  auto color = [&](const TextureSpec& spec, const glm::vec3& fallback, const std::string& what) {
    const std::string k =
        fmt::format("{}|{:a},{:a},{:a}", SpecKey(spec), fallback.x, fallback.y, fallback.z);
    auto it = cache->colors.find(k);
    if (it != cache->colors.end()) return std::optional<Plane<glm::vec4>>(it->second);
    auto plane = MaterialColor(s, spec, fallback, key + ".material." + what, d);
    if (plane) cache->colors.emplace(k, *plane);  // a file that fails is reported per object
    return plane;
  };
  auto diffuse = color(mat.diffuse_map, mat.diffuse, "diffuse_map");
  auto specular = color(mat.specular_map, mat.specular, "specular_map");
  if (!diffuse || !specular) return false;
  job->diffuse = *diffuse;
  job->specular = *specular;
  const MapCache::Stage0* stage0 = nullptr;
  for (int stage = 0; stage < kMaxTextureStages; ++stage) {
    if (!SamplesStage(job->plan, stage) || stage > 2) continue;
    StageBinding& b = job->inputs.stages[static_cast<size_t>(stage)];
    b.bound = true;
    b.sampler = Sampler{Filter::kLinear, Wrap::kWrap};
    if (stage == 0) {
      // A design's texels depend on the profile's grid as well.
      const std::string k =
          fmt::format("{}#{}#{}#{}#{}", SpecKey(mat.normal_map), exponent_key, ChainKey(chain),
                      mat.design, mat.design.empty() ? "" : job->profile.name);
      auto it = cache->stage0.find(k);
      if (it == cache->stage0.end()) {
        auto t = NormalExponentTexture(s, mat, chain, key, *job, d);
        if (!t) return false;
        it = cache->stage0.emplace(k, std::move(*t)).first;
      }
      stage0 = &it->second;
      b.texture = it->second.texture;
    } else if (stage == 1 && stage0 && !stage0->flag.empty()) {
      b.texture = DiffuseFlagTexture(job->diffuse, stage0->flag, stage0->texture.width);
    } else {
      b.texture = ColorTexture(stage == 1 ? job->diffuse : job->specular,
                               stage == 1 ? "diffuse" : "specular");
    }
    job->textures_built.push_back(stage);
  }
  return true;
}

// One object's job over its rectangle; nullopt (with diagnostics) when it cannot be built.
std::optional<ObjectJob> BuildObject(const Scene& s, const BuildOptions& options,
                                     const Framebuffer& fb, size_t i, const Coverage& coverage,
                                     MapCache* cache, Diagnostics* diags) {
  const Object& o = s.objects[i];
  const Material& mat = o.material;
  const Light& light = s.lights.front();
  const std::string key = fmt::format("objects[{}]", i);
  ObjectJob job;
  job.object = static_cast<int>(i);
  job.name = o.name;
  job.rect = coverage.rect;
  job.covered = coverage.covered;
  const std::string profile_name =
      !options.profile.empty() ? options.profile : o.profile.value_or(s.profile);
  Diagnostics pd;
  auto profile = ResolveProfile(profile_name, &pd);
  if (!profile) {
    for (auto& d : pd) Error(diags, s, "S102", fmt::format("{}: {}", key, d.message));
    return std::nullopt;
  }
  job.profile = *profile;
  power::ShaderOptions gen;
  if (!CheckMaps(s, mat, key, diags) || !ShaderText(s, o, light, key, &job, &gen, diags) ||
      !CompileShader(&job, diags))
    return std::nullopt;
  CropInputs(s, fb, mat, &job);
  if (!BuildTextures(s, mat, gen.chain, key, cache, &job, diags)) return std::nullopt;
  job.generated_phong = mat.shader.empty() && gen.use == power::ShaderUse::kPhong;
  for (int c = 0; c < 3; ++c) {
    job.ambient_product[c] = mat.ambient[c] * light.ambient[c];
    job.light_diffuse[c] = light.diffuse[c];
    job.light_specular[c] = light.specular[c];
  }
  return job;
}

}  // namespace

std::optional<SceneJobs> BuildScene(const Scene& s, const BuildOptions& options,
                                    Diagnostics* diags) {
  const size_t before = diags->size();
  WarnExtraLights(s, diags);
  SceneJobs out;
  out.width = s.width;
  out.height = s.height;
  out.background = s.background;
  const Framebuffer fb = RasterizeScene(s, s.lights.front());
  const std::vector<Coverage> coverage = ObjectCoverage(fb, s.objects.size());
  out.owner = fb.owner;
  MapCache cache;
  for (size_t i = 0; i < s.objects.size(); ++i) {
    if (coverage[i].covered == 0) {
      out.skipped.push_back(static_cast<int>(i));
      continue;
    }
    auto job = BuildObject(s, options, fb, i, coverage[i], &cache, diags);
    if (job) out.jobs.push_back(std::move(*job));
  }
  if (HasErrors(Diagnostics(diags->begin() + static_cast<long>(before), diags->end())))
    return std::nullopt;
  return out;
}

std::vector<glm::vec4> Compose(const SceneJobs& jobs, const std::vector<RunResult>& results) {
  std::vector<glm::vec4> image(jobs.owner.size(), jobs.background);
  for (size_t j = 0; j < jobs.jobs.size() && j < results.size(); ++j) {
    const ObjectJob& job = jobs.jobs[j];
    const RunResult& r = results[j];
    float scale = r.grid_denominator > 0 ? 1.0f / static_cast<float>(r.grid_denominator) : 1.0f;
    for (size_t i = 0; i < job.rect.Pixels() && i < r.r0.values.size(); ++i) {
      const size_t p = job.rect.FrameIndex(i, jobs.width);
      if (jobs.owner[p] == job.object) image[p] = r.r0.values[i] * scale;
    }
  }
  return image;
}

namespace {
// A rectangle's plane pasted into a frame-sized one, `fill` elsewhere.
template <typename T>
std::vector<T> PasteInFrame(const SceneJobs& jobs, const PixelRect& rect,
                            const std::vector<T>& plane, T fill) {
  if (plane.empty()) return {};
  std::vector<T> frame(static_cast<size_t>(jobs.width) * static_cast<size_t>(jobs.height), fill);
  for (size_t i = 0; i < rect.Pixels() && i < plane.size(); ++i)
    frame[rect.FrameIndex(i, jobs.width)] = plane[i];
  return frame;
}

RegisterImage RegisterInFrame(const SceneJobs& jobs, const PixelRect& rect,
                              const RegisterImage& image) {
  RegisterImage out = image;
  out.width = jobs.width;
  out.height = jobs.height;
  out.values = PasteInFrame(jobs, rect, image.values, glm::vec4(0));
  return out;
}
}  // namespace

RunResult InFrame(const SceneJobs& jobs, const ObjectJob& job, const RunResult& result) {
  RunResult out = result;
  out.width = jobs.width;
  out.height = jobs.height;
  for (StageResult& s : out.stages)
    for (RegisterImage& w : s.written) w = RegisterInFrame(jobs, job.rect, w);
  out.r0 = RegisterInFrame(jobs, job.rect, result.r0);
  out.killed = PasteInFrame(jobs, job.rect, result.killed, uint8_t{0});
  out.depth = PasteInFrame(jobs, job.rect, result.depth, 0.0f);
  return out;
}

namespace {
// Bilinear with wrap at (u, v), the addressing of the engines' samplers (x = u N - 0.5), on the
// float plane the 8-bit texture was made from: the ideal the hardware's texels approximate.
template <typename T>
T SampleWrapLinear(const Plane<T>& p, float u, float v) {
  auto wrap = [&](int i) { return ((i % p.size) + p.size) % p.size; };
  float x = u * static_cast<float>(p.size) - 0.5f, y = v * static_cast<float>(p.size) - 0.5f;
  int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  T top = p.At(wrap(x0), wrap(y0)) * (1 - fx) + p.At(wrap(x0 + 1), wrap(y0)) * fx;
  T bottom = p.At(wrap(x0), wrap(y0 + 1)) * (1 - fx) + p.At(wrap(x0 + 1), wrap(y0 + 1)) * fx;
  return top * (1 - fy) + bottom * fy;
}
}  // namespace

std::vector<glm::vec4> ExactPhong(const Scene& scene, const SceneJobs& jobs) {
  (void)scene;
  std::vector<glm::vec4> image(jobs.owner.size(), jobs.background);
  for (const ObjectJob& job : jobs.jobs) {
    if (!job.generated_phong) continue;
    const PixelInputs& px = job.inputs.pixels;
    const auto& tc = px.texcoord[0];
    if (tc.empty()) continue;
    for (size_t i = 0; i < job.rect.Pixels(); ++i) {
      if (!px.coverage[i]) continue;
      float u = tc[i].x, v = tc[i].y;
      glm::dvec3 n = glm::normalize(glm::dvec3(SampleWrapLinear(job.normals, u, v)));
      glm::dvec3 l = glm::dvec3(px.color[0][i]) * 2.0 - 1.0;
      glm::dvec3 h = glm::dvec3(px.color[1][i]) * 2.0 - 1.0;
      double ndl = std::clamp(glm::dot(n, l), 0.0, 1.0);
      double ndh = std::clamp(glm::dot(n, h), 0.0, 1.0);
      double e = SampleWrapLinear(job.exponents, u, v);
      glm::dvec3 kd = glm::dvec3(SampleWrapLinear(job.diffuse, u, v));
      glm::dvec3 ks = glm::dvec3(SampleWrapLinear(job.specular, u, v));
      glm::dvec3 c = glm::dvec3(job.ambient_product) + kd * glm::dvec3(job.light_diffuse) * ndl +
                     ks * glm::dvec3(job.light_specular) * std::pow(ndh, e);
      image[job.rect.FrameIndex(i, jobs.width)] =
          glm::vec4(glm::clamp(glm::vec3(c), 0.0f, 1.0f), 1.0f);
    }
  }
  return image;
}

}  // namespace ps1x::scene
