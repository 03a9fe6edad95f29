// JSON -> Scene, strictly: every key is known, every value checked, every error names the key
// path ("objects[2].material.m") and says what was expected and what was found.
#include <fmt/format.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <set>

#include "common/atomic_file.h"
#include "common/json_scan.h"
#include "power/design.h"
#include "scene/scene.h"

namespace ps1x::scene {

namespace {

using nlohmann::json;

class Reader {
 public:
  Reader(std::string file, Diagnostics* diags) : m_file(std::move(file)), m_diags(diags) {}

  void Error(const std::string& code, const std::string& path, const std::string& what) {
    m_diags->push_back(
        {Severity::kError,
         code,
         m_file,
         {},
         Excerpt(fmt::format("{}: {}", path.empty() ? "(top level)" : path, what), 1000)});
  }

  // Reports keys of `j` outside `allowed`. False if `j` is not an object.
  bool Keys(const json& j, const std::string& path, const std::set<std::string>& allowed) {
    if (!j.is_object()) {
      Error("S002", path, fmt::format("expected an object, found {}", Show(j)));
      return false;
    }
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (allowed.count(it.key())) continue;
      std::string list;
      for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
      Error("S003", Join(path, it.key()), fmt::format("unknown key; expected one of: {}", list));
    }
    return true;
  }

  template <typename T>
  void Number(const json& j, const std::string& path, const char* key, T* out, double lo,
              double hi) {
    if (!j.contains(key)) return;
    const json& v = j[key];
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      Error("S004", Join(path, key), fmt::format("expected a number, found {}", Show(v)));
      return;
    }
    double d = v.get<double>();
    if (d < lo || d > hi) {
      Error("S005", Join(path, key),
            fmt::format("expected a number in [{}, {}], found {}", lo, hi, d));
      return;
    }
    *out = static_cast<T>(d);
  }
  void Integer(const json& j, const std::string& path, const char* key, int* out, long lo,
               long hi) {
    if (!j.contains(key)) return;
    const json& v = j[key];
    if (!v.is_number_integer()) {
      Error("S004", Join(path, key), fmt::format("expected an integer, found {}", Show(v)));
      return;
    }
    long x = v.get<long>();
    if (x < lo || x > hi) {
      Error("S005", Join(path, key),
            fmt::format("expected an integer in [{}, {}], found {}", lo, hi, x));
      return;
    }
    *out = static_cast<int>(x);
  }
  void Bool(const json& j, const std::string& path, const char* key, bool* out) {
    if (!j.contains(key)) return;
    if (!j[key].is_boolean()) {
      Error("S004", Join(path, key), fmt::format("expected true or false, found {}", Show(j[key])));
      return;
    }
    *out = j[key].get<bool>();
  }
  void String(const json& j, const std::string& path, const char* key, std::string* out,
              const std::set<std::string>& choices = {}) {
    if (!j.contains(key)) return;
    if (!j[key].is_string()) {
      Error("S004", Join(path, key), fmt::format("expected a string, found {}", Show(j[key])));
      return;
    }
    std::string s = j[key].get<std::string>();
    if (!choices.empty() && !choices.count(s)) {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
      Error("S005", Join(path, key), fmt::format("expected one of {}, found \"{}\"", list, s));
      return;
    }
    *out = s;
  }
  // A vector of exactly `n` finite numbers (n = 3 or 4; a 3-vector given for a 4-vector gets w=1).
  template <int N>
  bool Vector(const json& j, const std::string& path, const char* key, float* out, double lo = -1e6,
              double hi = 1e6, bool allow_rgb_for_rgba = false) {
    if (!j.contains(key)) return false;
    const json& v = j[key];
    size_t size = v.is_array() ? v.size() : 0;
    bool ok_size = size == static_cast<size_t>(N) || (allow_rgb_for_rgba && N == 4 && size == 3);
    if (!v.is_array() || !ok_size) {
      Error("S004", Join(path, key),
            fmt::format("expected an array of {} numbers, found {}", N, Show(v)));
      return false;
    }
    for (size_t i = 0; i < size; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>()) || v[i].get<double>() < lo ||
          v[i].get<double>() > hi) {
        Error("S005", fmt::format("{}[{}]", Join(path, key), i),
              fmt::format("expected a number in [{}, {}], found {}", lo, hi, Show(v[i])));
        return false;
      }
    }
    for (size_t i = 0; i < size; ++i) out[i] = v[i].get<float>();
    if (size == 3 && N == 4) out[3] = 1;
    return true;
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string Show(const json& v) { return Excerpt(v.dump()); }

 private:
  std::string m_file;
  Diagnostics* m_diags;
};

void ReadTexture(Reader& r, const json& j, const std::string& path, TextureSpec* t,
                 bool allow_faceted) {
  if (j.is_string()) {
    t->kind = TextureSpec::Kind::kFile;
    t->file = j.get<std::string>();
    return;
  }
  if (!r.Keys(j, path,
              {"file", "procedural", "color", "spot_color", "amplitude", "frequency", "facets",
               "n_min", "n_max", "size", "seed"}))
    return;
  std::string proc;
  r.String(j, path, "procedural", &proc, {"solid", "wrinkled", "faceted", "spotted"});
  if (j.contains("file")) {
    r.String(j, path, "file", &t->file);
    t->kind = TextureSpec::Kind::kFile;
    if (j.contains("procedural"))
      r.Error("S006", path, "expected either \"file\" or \"procedural\", found both");
  } else if (proc == "solid") {
    t->kind = TextureSpec::Kind::kSolid;
  } else if (proc == "wrinkled") {
    t->kind = TextureSpec::Kind::kWrinkled;
  } else if (proc == "faceted") {
    t->kind = TextureSpec::Kind::kFaceted;
    if (!allow_faceted)
      r.Error("S006", path + ".procedural",
              "\"faceted\" makes an exponent map; expected it under exponent_map only");
  } else if (proc == "spotted") {
    t->kind = TextureSpec::Kind::kSpotted;
  } else if (!j.contains("procedural")) {
    r.Error("S006", path, "expected \"file\" or \"procedural\"");
  }
  r.Vector<4>(j, path, "color", &t->color.x, 0, 1, true);
  r.Vector<4>(j, path, "spot_color", &t->spot_color.x, 0, 1, true);
  r.Number(j, path, "amplitude", &t->amplitude, 0, 4);
  r.Number(j, path, "frequency", &t->frequency, 0.01, 256);
  r.Integer(j, path, "facets", &t->facets, 1, 256);
  r.Number(j, path, "n_min", &t->n_min, 1, 1e4);
  r.Number(j, path, "n_max", &t->n_max, 1, 1e4);
  r.Integer(j, path, "size", &t->size, 1, 4096);
  int seed = static_cast<int>(t->seed);
  r.Integer(j, path, "seed", &seed, 0, 1L << 30);
  t->seed = static_cast<unsigned>(seed);
  if (t->n_min > t->n_max)
    r.Error("S005", path,
            fmt::format("expected n_min <= n_max, found {} > {}", t->n_min, t->n_max));
}

// The designs a material can name: those with a shared c (a texel c needs a channel the
// Phong layout does not have), and "best".
std::set<std::string> DesignChoices() {
  std::set<std::string> out = {"best"};
  for (const auto& d : power::NamedDesigns())
    if (!d.texel_c) out.insert(d.name);
  return out;
}

void ReadMaterial(Reader& r, const json& j, const std::string& path, Material* m) {
  if (!r.Keys(j, path,
              {"shader", "use", "n", "exponent_map", "m", "optimize", "design", "normal_map",
               "diffuse_map", "specular_map", "ambient", "diffuse", "specular", "constants"}))
    return;
  r.String(j, path, "shader", &m->shader);
  r.String(j, path, "use", &m->use, {"phong", "spot"});
  r.Number(j, path, "n", &m->n, 1, 1e4);
  r.Integer(j, path, "m", &m->m, 1, 16);
  if (m->m & (m->m - 1))
    r.Error("S005", path + ".m",
            fmt::format("expected a power of two (1, 2, 4, 8, 16), found {}", m->m));
  r.Bool(j, path, "optimize", &m->optimize);
  r.String(j, path, "design", &m->design, DesignChoices());
  if (j.contains("exponent_map"))
    ReadTexture(r, j["exponent_map"], path + ".exponent_map", &m->exponent_map, true);
  if (j.contains("normal_map"))
    ReadTexture(r, j["normal_map"], path + ".normal_map", &m->normal_map, false);
  if (j.contains("diffuse_map"))
    ReadTexture(r, j["diffuse_map"], path + ".diffuse_map", &m->diffuse_map, false);
  if (j.contains("specular_map"))
    ReadTexture(r, j["specular_map"], path + ".specular_map", &m->specular_map, false);
  r.Vector<3>(j, path, "ambient", &m->ambient.x, 0, 1);
  r.Vector<3>(j, path, "diffuse", &m->diffuse.x, 0, 1);
  r.Vector<3>(j, path, "specular", &m->specular.x, 0, 1);
  if (j.contains("constants")) {
    const json& c = j["constants"];
    std::string cpath = path + ".constants";
    if (!c.is_object()) {
      r.Error("S002", cpath,
              fmt::format("expected an object such as {{\"c3\": [1,0,0,1]}}, found {}",
                          Reader::Show(c)));
    } else {
      for (auto it = c.begin(); it != c.end(); ++it) {
        const std::string& k = it.key();
        if (k.size() != 2 || k[0] != 'c' || k[1] < '0' || k[1] > '7') {
          r.Error("S003", cpath + "." + k, "expected a constant register c0..c7");
          continue;
        }
        glm::vec4 v{0, 0, 0, 0};
        if (r.Vector<4>(c, cpath, k.c_str(), &v.x, -1e3, 1e3)) m->constants[k[1] - '0'] = v;
      }
    }
  }
}

void ReadObject(Reader& r, const json& j, const std::string& path, Object* o) {
  if (!r.Keys(j, path,
              {"name", "type", "center", "radius", "segments", "rings", "normal", "extent",
               "profile", "material"}))
    return;
  std::string type = "sphere";
  r.String(j, path, "type", &type, {"sphere", "plane", "quad"});
  o->type = type == "sphere"  ? Object::Type::kSphere
            : type == "plane" ? Object::Type::kPlane
                              : Object::Type::kQuad;
  r.String(j, path, "name", &o->name);
  r.Vector<3>(j, path, "center", &o->center.x);
  r.Number(j, path, "radius", &o->radius, 1e-4, 1e4);
  r.Integer(j, path, "segments", &o->segments, 3, 1024);
  r.Integer(j, path, "rings", &o->rings, 2, 1024);
  if (r.Vector<3>(j, path, "normal", &o->normal.x) && o->normal.x == 0 && o->normal.y == 0 &&
      o->normal.z == 0)
    r.Error("S005", path + ".normal", "expected a non-zero vector, found [0,0,0]");
  r.Vector<2>(j, path, "extent", &o->extent.x, 1e-4, 1e4);
  if (j.contains("profile")) {
    std::string p;
    r.String(j, path, "profile", &p);
    o->profile = p;
  }
  if (j.contains("material"))
    ReadMaterial(r, j["material"], path + ".material", &o->material);
  else
    r.Error("S007", path, "missing required key 'material'");
}

}  // namespace

std::optional<Scene> ParseScene(const std::string& text, const std::string& file,
                                Diagnostics* diags) {
  if (std::string bad = PrescanJson(text); !bad.empty()) {
    diags->push_back({Severity::kError, "S001", file, {}, bad});
    return std::nullopt;
  }
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    diags->push_back({Severity::kError,
                      "S001",
                      file,
                      {},
                      fmt::format("expected JSON, found a syntax error: {}", e.what())});
    return std::nullopt;
  }
  size_t before = diags->size();
  Reader r(file, diags);
  Scene s;
  s.file = file;
  if (!r.Keys(j, "", {"size", "profile", "engine", "background", "camera", "lights", "objects"}))
    return std::nullopt;
  if (j.contains("size")) {
    float wh[2] = {0, 0};
    if (r.Vector<2>(j, "", "size", wh, 1, 8192)) {
      if (wh[0] != std::floor(wh[0]) || wh[1] != std::floor(wh[1]))
        r.Error("S005", "size", "expected whole numbers of pixels");
      s.width = static_cast<int>(wh[0]);
      s.height = static_cast<int>(wh[1]);
    }
  }
  r.String(j, "", "profile", &s.profile);
  r.String(j, "", "engine", &s.engine, {"reference", "multipass", "fused"});
  r.Vector<4>(j, "", "background", &s.background.x, -1, 1, true);
  if (j.contains("camera") && r.Keys(j["camera"], "camera", {"eye", "target", "up", "fov"})) {
    const json& c = j["camera"];
    r.Vector<3>(c, "camera", "eye", &s.camera.eye.x);
    r.Vector<3>(c, "camera", "target", &s.camera.target.x);
    r.Vector<3>(c, "camera", "up", &s.camera.up.x);
    r.Number(c, "camera", "fov", &s.camera.fov_degrees, 1, 170);
    // A view needs a direction and an up that is not along it (else nothing is on screen).
    const glm::vec3 view = s.camera.target - s.camera.eye;
    if (glm::length(view) < 1e-6f)
      r.Error("S005", "camera.target", "expected a point other than camera.eye, found the same");
    else if (glm::length(glm::cross(glm::normalize(view), s.camera.up)) < 1e-6f)
      r.Error("S005", "camera.up", "expected a direction not parallel to the view, found one");
  }
  if (j.contains("lights")) {
    if (!j["lights"].is_array()) {
      r.Error("S004", "lights",
              fmt::format("expected an array of lights, found {}", Reader::Show(j["lights"])));
    } else {
      for (size_t i = 0; i < j["lights"].size(); ++i) {
        const json& l = j["lights"][i];
        std::string path = fmt::format("lights[{}]", i);
        Light light;
        if (!r.Keys(l, path, {"direction", "position", "ambient", "diffuse", "specular", "spot"}))
          continue;
        bool has_dir = r.Vector<3>(l, path, "direction", &light.vector.x);
        bool has_pos = r.Vector<3>(l, path, "position", &light.vector.x);
        if (has_dir == has_pos)
          r.Error("S006", path, "expected exactly one of \"direction\" or \"position\"");
        light.directional = has_dir;
        if (has_dir && glm::length(light.vector) < 1e-6f)
          r.Error("S005", path + ".direction", "expected a non-zero vector, found [0,0,0]");
        r.Vector<3>(l, path, "ambient", &light.ambient.x, 0, 1);
        r.Vector<3>(l, path, "diffuse", &light.diffuse.x, 0, 1);
        r.Vector<3>(l, path, "specular", &light.specular.x, 0, 1);
        if (l.contains("spot") && r.Keys(l["spot"], path + ".spot", {"axis", "inner", "outer"})) {
          glm::vec3 axis{0, -1, 0};
          r.Vector<3>(l["spot"], path + ".spot", "axis", &axis.x);
          if (glm::length(axis) < 1e-6f)
            r.Error("S005", path + ".spot.axis", "expected a non-zero vector, found [0,0,0]");
          light.spot_axis = axis;
          r.Number(l["spot"], path + ".spot", "inner", &light.spot_inner_degrees, 0, 89);
          r.Number(l["spot"], path + ".spot", "outer", &light.spot_outer_degrees, 0.1, 89.9);
          if (!has_pos)
            r.Error("S006", path + ".spot",
                    "expected a point light (\"position\") for a spotlight");
          if (light.spot_inner_degrees >= light.spot_outer_degrees)
            r.Error("S005", path + ".spot", "expected inner < outer");
        }
        s.lights.push_back(light);
      }
    }
  }
  if (!j.contains("objects") || !j["objects"].is_array() || j["objects"].empty()) {
    r.Error("S007", "objects", "expected a non-empty array of objects");
  } else {
    for (size_t i = 0; i < j["objects"].size(); ++i) {
      Object o;
      o.name = fmt::format("object{}", i);
      ReadObject(r, j["objects"][i], fmt::format("objects[{}]", i), &o);
      s.objects.push_back(o);
    }
  }
  if (s.lights.empty() && diags->size() == before)
    r.Error("S007", "lights", "expected at least one light");
  if (diags->size() != before) return std::nullopt;
  return s;
}

std::optional<Scene> LoadScene(const std::string& path, Diagnostics* diags) {
  std::string text, why;
  if (!ReadFileLimited(path, 8 << 20, &text, &why)) {
    diags->push_back({Severity::kError, "S000", path, {}, why});
    return std::nullopt;
  }
  return ParseScene(text, path, diags);
}

}  // namespace ps1x::scene
