#include "golden/references.h"

#include <OpenImageIO/hash.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <system_error>

#include "common/atomic_file.h"
#include "common/json_scan.h"
#include "image/compare.h"

namespace ps1x::golden {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr char kChannelLetters[4] = {'r', 'g', 'b', 'a'};
constexpr size_t kMaxJsonBytes = 16 << 20;

std::string MaskLetters(uint8_t mask) {
  std::string s;
  for (int c = 0; c < 4; ++c)
    if (mask & (1u << c)) s += kChannelLetters[c];
  return s;
}

std::optional<uint8_t> MaskFromLetters(const std::string& s) {
  uint8_t mask = 0;
  for (char ch : s) {
    const char* at = std::find(std::begin(kChannelLetters), std::end(kChannelLetters), ch);
    if (at == std::end(kChannelLetters)) return std::nullopt;
    mask |= static_cast<uint8_t>(1u << (at - std::begin(kChannelLetters)));
  }
  return mask;
}

// Exact equality of two images, NaN equal to NaN (the comparer's rule).
bool SameImage(const FloatImage& a, const FloatImage& b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) return false;
  CompareResult r = CompareImages(a, b, CompareThresholds{});
  return r.verdict == Verdict::kPass && r.max_error == 0;
}

bool SamePlane(const RegisterPlane& a, const RegisterPlane& b) {
  if (a.width != b.width || a.height != b.height || a.mask != b.mask ||
      a.values.size() != b.values.size())
    return false;
  for (size_t i = 0; i < a.values.size(); ++i) {
    if (!(a.mask & (1u << (i % 4)))) continue;
    const float x = a.values[i], y = b.values[i];
    if (!(x == y) && !(std::isnan(x) && std::isnan(y))) return false;
  }
  return true;
}

// "changed final.exr: max error 0.0039 at (5, 7)": what a reviewer reads first.
std::string ImageChange(const std::string& file, const FloatImage& old_img, const FloatImage& now) {
  if (old_img.width != now.width || old_img.height != now.height ||
      old_img.channels != now.channels)
    return fmt::format("changed {}: {}x{}x{} -> {}x{}x{}", file, old_img.width, old_img.height,
                       old_img.channels, now.width, now.height, now.channels);
  CompareResult r = CompareImages(old_img, now, CompareThresholds{});
  return fmt::format("changed {}: {} pixels differ, max error {} at ({}, {})", file,
                     r.pixels_over_fail, r.max_error, r.max_x, r.max_y);
}

}  // namespace

std::optional<FloatImage> ReadUnorm8Image(const std::string& path, std::string* reason) {
  std::optional<FloatImage> img = ReadImage(path, reason);
  if (img)
    for (float& v : img->pixels) v = std::round(v * 255.0f) / 255.0f;
  return img;
}

std::optional<RegisterPlane> ReadRegisterExr(const std::string& path, const std::string& reg,
                                             uint8_t mask, std::string* reason) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    *reason = fmt::format("cannot read '{}': {}", path, OIIO::geterror());
    return std::nullopt;
  }
  const OIIO::ImageSpec spec = in->spec();
  std::vector<float> px(static_cast<size_t>(spec.width) * static_cast<size_t>(spec.height) *
                        static_cast<size_t>(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data())) {
    *reason = fmt::format("cannot read '{}': {}", path, in->geterror());
    return std::nullopt;
  }
  RegisterPlane plane;
  plane.name = reg;
  plane.width = spec.width;
  plane.height = spec.height;
  plane.mask = mask;
  plane.denominator = spec.get_int_attribute("ps1x:denominator", 0);
  plane.values.assign(static_cast<size_t>(spec.width) * static_cast<size_t>(spec.height) * 4, 0.0f);
  // EXR stores channels sorted by name; find each by its name, counts preferred.
  auto find = [&](const std::string& name) {
    for (int ch = 0; ch < spec.nchannels; ++ch)
      if (spec.channelnames[static_cast<size_t>(ch)] == name) return ch;
    return -1;
  };
  for (int c = 0; c < 4; ++c) {
    if (!(mask & (1u << c))) continue;
    int ch = find(fmt::format("{}_count.{}", reg, kChannelLetters[c]));
    if (ch < 0) ch = find(fmt::format("{}.{}", reg, kChannelLetters[c]));
    if (ch < 0) {
      *reason =
          fmt::format("'{}': expected channel {}.{}, found none", path, reg, kChannelLetters[c]);
      return std::nullopt;
    }
    const size_t n = static_cast<size_t>(spec.width) * static_cast<size_t>(spec.height);
    for (size_t i = 0; i < n; ++i)
      plane.values[4 * i + static_cast<size_t>(c)] =
          px[i * static_cast<size_t>(spec.nchannels) + static_cast<size_t>(ch)];
  }
  return plane;
}

json StageIndexJson(const std::vector<StageImage>& stages) {
  json rows = json::array();
  for (const StageImage& s : stages)
    rows.push_back(json{{"file", s.file},
                        {"object", s.object < 0 ? json(nullptr) : json(s.object)},
                        {"object_name", s.object_name},
                        {"stage", s.stage},
                        {"register", s.plane.name},
                        {"mask", MaskLetters(s.plane.mask)},
                        {"denominator", s.plane.denominator},
                        {"text", s.text}});
  return json{{"stages", rows}};
}

std::optional<std::vector<StageEntry>> ReadStageIndex(const std::string& ref_dir,
                                                      std::string* reason) {
  const std::string path = (fs::path(ref_dir) / kStagesDir / kStageIndexFile).string();
  std::string text, why;
  if (!ReadFileLimited(path, kMaxJsonBytes, &text, &why)) {
    *reason = fmt::format("{}", why);
    return std::nullopt;
  }
  if (std::string bad = PrescanJson(text); !bad.empty()) {
    *reason = fmt::format("{}: {}", path, bad);
    return std::nullopt;
  }
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("stages") || !j["stages"].is_array()) {
    *reason = fmt::format("{}: expected {{\"stages\": [...]}}", path);
    return std::nullopt;
  }
  std::vector<StageEntry> out;
  for (const json& row : j["stages"]) {
    StageEntry e;
    try {
      e.file = row.at("file").get<std::string>();
      e.object = row.at("object").is_null() ? -1 : row.at("object").get<int>();
      e.object_name = row.value("object_name", "");
      e.stage = row.at("stage").get<int>();
      e.reg = row.at("register").get<std::string>();
      std::optional<uint8_t> mask = MaskFromLetters(row.at("mask").get<std::string>());
      if (!mask) throw std::runtime_error("mask");
      e.mask = *mask;
      e.text = row.value("text", std::vector<std::string>{});
    } catch (const std::exception&) {
      *reason = fmt::format("{}: expected rows with file, object, stage, register, mask; found {}",
                            path, row.dump());
      return std::nullopt;
    }
    if (e.file.find('/') != std::string::npos || e.file.find("..") != std::string::npos) {
      *reason = fmt::format("{}: expected a file name in ref/stages, found '{}'", path, e.file);
      return std::nullopt;
    }
    out.push_back(std::move(e));
  }
  return out;
}

std::string UtcNow() {
  std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::optional<std::string> FileSha1(const std::string& path, std::string* reason) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *reason = fmt::format("cannot read '{}'", path);
    return std::nullopt;
  }
  OIIO::SHA1 sha;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (in.gcount() > 0) sha.append(buf.data(), static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) {
    *reason = fmt::format("cannot read '{}'", path);
    return std::nullopt;
  }
  OIIO::SHA1::Hash h;
  sha.gethash(h);
  std::string hex;
  for (unsigned char b : h.hash) hex += fmt::format("{:02x}", b);
  return hex;
}

std::optional<json> InputHashes(const GoldenCase& c, const CaseRender& r, std::string* reason) {
  json out = json::array();
  for (const InputFile& f : r.inputs) {
    std::optional<std::string> sha = FileSha1(f.path, reason);
    if (!sha) return std::nullopt;
    out.push_back(json{{"role", f.role},
                       {"path", fs::path(f.path).lexically_relative(c.dir).generic_string()},
                       {"sha1", *sha}});
  }
  return out;
}

std::string GitCommit(const std::string& dir) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::string d = dir;
  const char* argv[] = {"git", "-C", d.c_str(), "rev-parse", "--verify", "HEAD", nullptr};
  pid_t pid = -1;
  const int rc =
      posix_spawnp(&pid, "git", &actions, nullptr, const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  std::string out;
  char buf[256];
  ssize_t n = 0;
  while (rc == 0 && (n = read(fds[0], buf, sizeof buf)) > 0 && out.size() < 4096)
    out.append(buf, static_cast<size_t>(n));
  close(fds[0]);
  int status = 0;
  if (rc != 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return {};
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  const bool hex = out.size() >= 40 && std::all_of(out.begin(), out.end(), [](char ch) {
                     return std::isxdigit(static_cast<unsigned char>(ch)) != 0;
                   });
  return hex ? out : std::string();
}

std::string ShellJoin(const std::vector<std::string>& argv) {
  static const std::string kPlain =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_@%+=:,./-";
  std::string s;
  for (const std::string& a : argv) {
    if (!s.empty()) s += ' ';
    if (!a.empty() && a.find_first_not_of(kPlain) == std::string::npos) {
      s += a;
      continue;
    }
    s += '\'';
    for (char ch : a) s += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    s += '\'';
  }
  return s;
}

std::optional<json> ReadProvenance(const std::string& ref_dir, std::string* reason) {
  reason->clear();
  const std::string path = (fs::path(ref_dir) / kProvenanceFile).string();
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  std::string text, why;
  if (!ReadFileLimited(path, kMaxJsonBytes, &text, &why)) {
    *reason = why;
    return std::nullopt;
  }
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    *reason = fmt::format("{}: expected a JSON object", path);
    return std::nullopt;
  }
  return j;
}

std::vector<std::string> StaleInputs(const json& recorded, const json& now) {
  if (!recorded.contains("inputs") || !recorded["inputs"].is_array())
    return {"provenance.json records no input hashes (references made before ps1x recorded them)"};
  auto key = [](const json& row) {
    return row.is_object() ? row.value("role", "") + " " + row.value("path", "") : row.dump();
  };
  std::map<std::string, std::string> old_hash;
  for (const json& row : recorded["inputs"])
    old_hash[key(row)] = row.is_object() ? row.value("sha1", "") : "";
  std::vector<std::string> out;
  for (const json& row : now) {
    auto it = old_hash.find(key(row));
    if (it == old_hash.end()) {
      out.push_back(fmt::format("{}: not an input when the references were made", key(row)));
    } else if (it->second != row.value("sha1", "")) {
      out.push_back(fmt::format("{}: changed (sha1 {} recorded, {} now)", key(row), it->second,
                                row.value("sha1", "")));
    }
    if (it != old_hash.end()) old_hash.erase(it);
  }
  for (const auto& [k, sha] : old_hash)
    out.push_back(fmt::format("{}: an input when the references were made, not now", k));
  return out;
}

json ProvenanceJson(const GoldenCase& c, const CaseRender& r, Engine kind, const Provenance& p,
                    const json& inputs) {
  const bool gl = kind != Engine::kReference;
  json profiles = json::array();
  std::set<std::string> seen;
  for (const std::string& name : r.profiles)
    if (seen.insert(name).second) profiles.push_back(name);
  return json{
      {"ps1x_version", p.ps1x_version},
      {"case", c.name},
      {"kind", c.kind == CaseKind::kRun ? "run" : "scene"},
      // As case.json names it (relative to the case), so the file does not depend on
      // where the repository was checked out.
      {"source",
       fs::path(c.kind == CaseKind::kRun ? c.shader : c.scene).lexically_relative(c.dir).string()},
      {"shader_version", r.version.empty() ? json(nullptr) : json(r.version)},
      {"profile", profiles},
      {"engine", EngineName(kind)},
      // The backend and renderer matter to the GL engines only.
      {"backend", gl && !p.backend.empty() ? json(p.backend) : json(nullptr)},
      {"renderer", gl && !p.renderer.empty() ? json(p.renderer) : json(nullptr)},
      {"width", r.exact.width},
      {"height", r.exact.height},
      {"stage_dumps", r.stages.size()},
      {"date", p.date.empty() ? UtcNow() : p.date},
      {"command", p.command},
      {"git_commit", p.git_commit.empty() ? json(nullptr) : json(p.git_commit)},
      {"inputs", inputs}};
}

std::optional<UpdateResult> UpdateReferences(const GoldenCase& c, const std::string& variant,
                                             const CaseRender& r, Engine kind, const Provenance& p,
                                             std::string* reason) {
  UpdateResult out;
  out.ref_dir = ReferenceDir(c, variant);
  const fs::path dir(out.ref_dir), stages_dir = fs::path(out.ref_dir) / kStagesDir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    *reason = fmt::format("cannot create '{}': {}", dir.string(), ec.message());
    return std::nullopt;
  }
  // Each write below is temp + rename; a file that did not change is not touched, so an update
  // that changes nothing leaves the tree (and git) exactly as it was.
  struct ImageFile {
    const char* name;
    const FloatImage* image;
    PixelType type;
  };
  const ImageFile finals[] = {
      {kFinalExr, &r.exact, PixelType::kFloat},   // exact reals: the verdict's image
      {kFinalPng, &r.unorm8, PixelType::kUint8},  // the 8-bit target, viewable
  };
  for (const ImageFile& f : finals) {
    const std::string path = (dir / f.name).string();
    std::string why;
    std::optional<FloatImage> old_img;
    if (fs::exists(path, ec))
      old_img = f.type == PixelType::kUint8 ? ReadUnorm8Image(path, &why) : ReadImage(path, &why);
    if (old_img && SameImage(*old_img, *f.image)) continue;
    out.changes.push_back(old_img ? ImageChange(f.name, *old_img, *f.image)
                                  : fmt::format("new {}", f.name));
    if (std::string w = WriteImage(path, *f.image, f.type); !w.empty()) {
      *reason = w;
      return std::nullopt;
    }
  }

  // Stage dumps: compared by value (counts), stale files removed.
  std::set<std::string> keep;
  if (!r.stages.empty()) {
    fs::create_directories(stages_dir, ec);
    if (ec) {
      *reason = fmt::format("cannot create '{}': {}", stages_dir.string(), ec.message());
      return std::nullopt;
    }
  }
  for (const StageImage& s : r.stages) {
    keep.insert(s.file);
    const std::string path = (stages_dir / s.file).string();
    std::string why;
    std::optional<RegisterPlane> old_plane =
        fs::exists(path, ec) ? ReadRegisterExr(path, s.plane.name, s.plane.mask, &why)
                             : std::nullopt;
    if (old_plane && old_plane->denominator == s.plane.denominator &&
        SamePlane(*old_plane, s.plane))
      continue;
    out.changes.push_back(fmt::format("{} stages/{}", old_plane ? "changed" : "new", s.file));
    if (std::string w = WriteRegisterExr(path, s.plane, true); !w.empty()) {
      *reason = w;
      return std::nullopt;
    }
  }
  const std::string index_path = (stages_dir / kStageIndexFile).string();
  if (!r.stages.empty()) {
    const std::string index = StageIndexJson(r.stages).dump(1) + "\n";
    std::string old_index, why;
    if (!ReadFileLimited(index_path, kMaxJsonBytes, &old_index, &why) || old_index != index) {
      out.changes.push_back(
          fmt::format("{} stages/{}", old_index.empty() ? "new" : "changed", kStageIndexFile));
      if (std::string w = WriteFileAtomic(index_path, index); !w.empty()) {
        *reason = w;
        return std::nullopt;
      }
    }
  }
  if (fs::is_directory(stages_dir, ec)) {
    for (const fs::directory_entry& e : fs::directory_iterator(stages_dir, ec)) {
      const std::string name = e.path().filename().string();
      if (keep.count(name) || (name == kStageIndexFile && !r.stages.empty())) continue;
      out.changes.push_back(fmt::format("removed stages/{}", name));
      fs::remove(e.path(), ec);
    }
    if (r.stages.empty()) fs::remove(stages_dir, ec);
  }

  // Provenance follows the images: rewritten when anything else changed, when missing, and when
  // the inputs' hashes or the engine it records are not this update's (images unchanged).
  const std::string prov_path = (dir / kProvenanceFile).string();
  std::optional<json> inputs = InputHashes(c, r, reason);
  if (!inputs) return std::nullopt;
  std::string why;
  std::optional<json> old_prov = ReadProvenance(out.ref_dir, &why);
  const bool stale = !old_prov || !StaleInputs(*old_prov, *inputs).empty();
  const bool engine_changed = old_prov && old_prov->value("engine", "") != EngineName(kind);
  out.changed = !out.changes.empty();
  if (out.changed || stale || engine_changed) {
    if (!out.changed)
      out.changes.push_back(!old_prov ? fmt::format("new {}", kProvenanceFile)
                                      : fmt::format("changed {} ({})", kProvenanceFile,
                                                    stale ? "input hashes" : "engine"));
    out.changed = true;
    std::string w =
        WriteFileAtomic(prov_path, ProvenanceJson(c, r, kind, p, *inputs).dump(2) + "\n");
    if (!w.empty()) {
      *reason = w;
      return std::nullopt;
    }
  }
  return out;
}

}  // namespace ps1x::golden
