#include "scene/build.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "asm/parser.h"
#include "common/atomic_file.h"
#include "image/image_io.h"
#include "power/chain.h"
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

// 0.5 (v + 1): a signed unit vector as a colour (technique.md section 5).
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

}  // namespace

std::optional<SceneJobs> BuildScene(const Scene& s, const BuildOptions& options,
                                    Diagnostics* diags) {
  const size_t before = diags->size();
  SceneJobs out;
  out.width = s.width;
  out.height = s.height;
  out.background = s.background;
  const Light& light = s.lights.front();
  if (s.lights.size() > 1)
    diags->push_back(
        {Severity::kWarning,
         "S110",
         s.file,
         {},
         fmt::format("lights: the generated shaders light with one light; using lights[0] "
                     "and ignoring {} more",
                     s.lights.size() - 1)});

  // Rasterize every object once, with depth, so each pixel has one owner.
  Framebuffer fb = MakeFramebuffer(s.width, s.height);
  glm::mat4 vp = ViewProjection(s);
  std::vector<Mesh> meshes;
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
  out.owner = fb.owner;

  for (size_t i = 0; i < s.objects.size(); ++i) {
    const Object& o = s.objects[i];
    const Material& mat = o.material;
    const std::string key = fmt::format("objects[{}]", i);
    int64_t covered = std::count(fb.owner.begin(), fb.owner.end(), static_cast<int>(i));
    if (covered == 0) {
      out.skipped.push_back(static_cast<int>(i));
      continue;
    }
    ObjectJob job;
    job.object = static_cast<int>(i);
    job.name = o.name;
    job.covered = covered;
    std::string profile_name =
        !options.profile.empty() ? options.profile : o.profile.value_or(s.profile);
    Diagnostics pd;
    auto profile = ResolveProfile(profile_name, &pd);
    if (!profile) {
      for (auto& d : pd) Error(diags, s, "S102", fmt::format("{}: {}", key, d.message));
      continue;
    }
    job.profile = *profile;

    // Material maps (float), only those the material names; exponent map only when per-pixel.
    const bool per_pixel = mat.exponent_map.kind != TextureSpec::Kind::kNone;
    if (mat.normal_map.kind == TextureSpec::Kind::kFile) {
      Error(diags, s, "S103",
            fmt::format("{}.material.normal_map: normal map files are not supported yet; "
                        "expected {{\"procedural\": \"wrinkled\"}} or no normal map",
                        key));
      continue;
    }
    if (per_pixel && mat.exponent_map.kind != TextureSpec::Kind::kFaceted) {
      Error(diags, s, "S103",
            fmt::format("{}.material.exponent_map: expected {{\"procedural\": \"faceted\"}}", key));
      continue;
    }

    // The shader: a file, or generated by the power toolkit from the lights and the material.
    power::ShaderOptions gen;
    if (mat.shader.empty()) {
      gen.use = mat.use == "spot" ? power::ShaderUse::kSpot : power::ShaderUse::kPhong;
      if (!per_pixel) gen.n = mat.n;
      gen.m = mat.m;
      gen.chain = power::UniformChain(mat.m, 2);
      gen.profile = job.profile;
      gen.version = job.profile.Runs(11) ? 11 : 14;
      gen.optimize = mat.optimize;
      if (per_pixel) {
        gen.n_min = mat.exponent_map.n_min;
        gen.n_max = mat.exponent_map.n_max;
      }
      for (int c = 0; c < 3; ++c) {
        gen.ambient[c] = mat.ambient[c] * light.ambient[c];
        gen.diffuse[c] = light.diffuse[c];
        gen.specular[c] = light.specular[c];
        gen.light[c] = light.diffuse[c];
      }
      if (gen.use == power::ShaderUse::kSpot) {
        if (o.type == Object::Type::kSphere || !light.spot_axis || light.directional) {
          Error(diags, s, "S104",
                fmt::format("{}.material.use: \"spot\" needs a plane or quad lit by a "
                            "point light with a \"spot\" cone (its tangent frame must be "
                            "constant so the axis is one constant)",
                            key));
          continue;
        }
        // The cone test is (surface-to-light) . (-axis) in the plane's constant tangent frame.
        Mesh m = Tessellate(o);
        glm::vec3 axis = InTangentSpace(m.vertices.front(), -glm::normalize(*light.spot_axis));
        gen.spot_axis = {axis.x, axis.y, axis.z};
      }
      Diagnostics gd;
      auto shader = power::GeneratePowerShader(gen, &gd);
      if (!shader) {
        for (auto& d : gd) Error(diags, s, "S105", fmt::format("{}.material: {}", key, d.message));
        continue;
      }
      job.shader_text = shader->text;
      job.shader_origin =
          fmt::format("generated: {}, {}, m = {}", power::ShaderUseName(gen.use),
                      per_pixel ? fmt::format("n in [{:g}, {:g}] per pixel", gen.n_min, gen.n_max)
                                : fmt::format("n = {:g}", mat.n),
                      mat.m);
    } else {
      std::string path = Resolve(s, mat.shader), why;
      if (!ReadFileLimited(path, kMaxShaderBytes, &job.shader_text, &why)) {
        Error(diags, s, "S101", fmt::format("{}.material.shader: {}", key, why));
        continue;
      }
      job.shader_origin = path;
    }
    auto parsed = Parse(job.shader_text, job.shader_origin);
    if (!parsed.program || HasErrors(parsed.diagnostics)) {
      for (auto& d : parsed.diagnostics) diags->push_back(d);
      continue;
    }
    ValidationResult vr = Validate(*parsed.program, &job.profile);
    if (!vr.valid()) {
      for (auto& d : vr.diagnostics) diags->push_back(d);
      continue;
    }
    job.program = *parsed.program;
    job.plan = vr.report.plan ? *vr.report.plan : MakePlan(job.program);

    // Per-pixel inputs over the owned pixels.
    PixelInputs& px = job.inputs.pixels;
    px.width = s.width;
    px.height = s.height;
    px.background = s.background;
    px.coverage.assign(fb.owner.size(), 0);
    for (size_t p = 0; p < fb.owner.size(); ++p)
      px.coverage[p] = fb.owner[p] == static_cast<int>(i);
    px.color[0] = fb.color0;
    px.color[1] = fb.color1;
    for (int t = 0; t < kMaxTextureStages; ++t)
      if (SamplesStage(job.plan, t)) px.texcoord[static_cast<size_t>(t)] = fb.texcoord;
    for (const auto& [index, value] : mat.constants) {
      job.inputs.constants[static_cast<size_t>(index)] = value;
      job.inputs.constant_set[static_cast<size_t>(index)] = true;
    }

    // Textures: only the stages the shader samples. Generated layouts: stage 0 = normal map
    // (rgb) + A' (alpha), stage 1 = diffuse colour, stage 2 = specular colour.
    job.normals = NormalMap(mat.normal_map);
    job.exponents = ExponentMap(mat.exponent_map, mat.n);
    auto diffuse =
        MaterialColor(s, mat.diffuse_map, mat.diffuse, key + ".material.diffuse_map", diags);
    auto specular =
        MaterialColor(s, mat.specular_map, mat.specular, key + ".material.specular_map", diags);
    if (!diffuse || !specular) continue;
    job.diffuse = *diffuse;
    job.specular = *specular;
    Sampler sampler{Filter::kLinear, Wrap::kWrap};
    bool failed = false;
    for (int stage = 0; stage < kMaxTextureStages && !failed; ++stage) {
      if (!SamplesStage(job.plan, stage)) continue;
      StageBinding& b = job.inputs.stages[static_cast<size_t>(stage)];
      b.bound = true;
      b.sampler = sampler;
      if (stage == 0) {
        int size = std::max(job.normals.size, job.exponents.size);
        Texture t = MakeTexture(size, per_pixel ? "normal map + A' (exponent map)" : "normal map");
        std::vector<uint8_t> alpha(static_cast<size_t>(size * size), 255);
        if (per_pixel) {
          power::ExponentMap em;
          em.width = em.height = size;
          em.n.resize(static_cast<size_t>(size * size));
          for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x)
              em.n[static_cast<size_t>(y * size + x)] =
                  job.exponents.At(x * job.exponents.size / size, y * job.exponents.size / size);
          Diagnostics td;
          auto tr = power::TranslateTexture(em, gen.chain, &td);
          if (!tr || tr->out_of_range > 0) {
            Error(
                diags, s, "S106",
                tr ? fmt::format("{}.material.exponent_map: {} texels have n outside [{}, {:.2f}] "
                                 "(first at {},{}); expected n_min >= m and n_max <= MaxN",
                                 key, tr->out_of_range, mat.m, tr->max_n,
                                 tr->first_out_of_range.front().first,
                                 tr->first_out_of_range.front().second)
                   : fmt::format("{}.material.exponent_map: {}", key,
                                 td.empty() ? "cannot translate" : td[0].message));
            failed = true;
            break;
          }
          alpha = tr->alpha;
        }
        for (int y = 0; y < size; ++y)
          for (int x = 0; x < size; ++x) {
            size_t idx = static_cast<size_t>(y * size + x);
            glm::vec3 n = job.normals.At(x * job.normals.size / size, y * job.normals.size / size);
            for (int c = 0; c < 3; ++c)
              t.texels[4 * idx + static_cast<size_t>(c)] = ToUnorm8(0.5f * (n[c] + 1.0f));
            t.texels[4 * idx + 3] = alpha[idx];
          }
        b.texture = std::move(t);
      } else if (stage == 1) {
        b.texture = ColorTexture(job.diffuse, "diffuse");
      } else if (stage == 2) {
        b.texture = ColorTexture(job.specular, "specular");
      } else {
        b.bound = false;  // not part of the generated layouts: samples (0,0,0,1)
        continue;
      }
      job.textures_built.push_back(stage);
    }
    if (failed) continue;
    job.generated_phong = mat.shader.empty() && gen.use == power::ShaderUse::kPhong;
    for (int c = 0; c < 3; ++c) {
      job.ambient_product[c] = mat.ambient[c] * light.ambient[c];
      job.light_diffuse[c] = light.diffuse[c];
      job.light_specular[c] = light.specular[c];
    }
    out.jobs.push_back(std::move(job));
  }
  if (HasErrors(Diagnostics(diags->begin() + static_cast<long>(before), diags->end())))
    return std::nullopt;
  return out;
}

std::vector<glm::vec4> Compose(const SceneJobs& jobs, const std::vector<RunResult>& results) {
  std::vector<glm::vec4> image(jobs.owner.size(), jobs.background);
  for (size_t j = 0; j < jobs.jobs.size() && j < results.size(); ++j) {
    const RunResult& r = results[j];
    float scale = r.grid_denominator > 0 ? 1.0f / static_cast<float>(r.grid_denominator) : 1.0f;
    for (size_t p = 0; p < image.size() && p < r.r0.values.size(); ++p)
      if (jobs.owner[p] == jobs.jobs[j].object) image[p] = r.r0.values[p] * scale;
  }
  return image;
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
    for (size_t p = 0; p < image.size(); ++p) {
      if (!px.coverage[p] || tc.empty()) continue;
      float u = tc[p].x, v = tc[p].y;
      glm::dvec3 n = glm::normalize(glm::dvec3(SampleWrapLinear(job.normals, u, v)));
      glm::dvec3 l = glm::dvec3(px.color[0][p]) * 2.0 - 1.0;
      glm::dvec3 h = glm::dvec3(px.color[1][p]) * 2.0 - 1.0;
      double ndl = std::clamp(glm::dot(n, l), 0.0, 1.0);
      double ndh = std::clamp(glm::dot(n, h), 0.0, 1.0);
      double e = SampleWrapLinear(job.exponents, u, v);
      glm::dvec3 kd = glm::dvec3(SampleWrapLinear(job.diffuse, u, v));
      glm::dvec3 ks = glm::dvec3(SampleWrapLinear(job.specular, u, v));
      glm::dvec3 c = glm::dvec3(job.ambient_product) + kd * glm::dvec3(job.light_diffuse) * ndl +
                     ks * glm::dvec3(job.light_specular) * std::pow(ndh, e);
      image[p] = glm::vec4(glm::clamp(glm::vec3(c), 0.0f, 1.0f), 1.0f);
    }
  }
  return image;
}

}  // namespace ps1x::scene
