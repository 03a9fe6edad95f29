#include "golden/check.h"

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <system_error>

#include "golden/references.h"

namespace ps1x::golden {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr char kChannelLetters[4] = {'r', 'g', 'b', 'a'};

int Rank(Verdict v) {
  switch (v) {
    case Verdict::kPass: return 0;
    case Verdict::kWarn: return 1;
    case Verdict::kFail: return 2;
  }
  return 2;
}

Verdict Worst(Verdict a, Verdict b) {
  return Rank(a) >= Rank(b) ? a : b;
}

// The stored pixel type must be what update writes (float EXR, 8-bit PNG): a half EXR or a 16-bit
// PNG would compare values that were already rounded, so it is a failure, not a conversion.
std::string CheckPixelType(const std::string& path, OIIO::TypeDesc expected) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return fmt::format("cannot read '{}': {}", path, OIIO::geterror());
  if (in->spec().format != expected)
    return fmt::format("{}: expected {} pixels, found {}", path, expected.c_str(),
                       in->spec().format.c_str());
  return {};
}

// Shortest float form: a count prints as "130", a real as "0.50980395".
std::string Values(const std::array<float, 4>& v, uint8_t mask) {
  std::string s;
  for (int c = 0; c < 4; ++c)
    if (mask & (1u << c))
      s += (s.empty() ? "" : ", ") + fmt::format("{}", v[static_cast<size_t>(c)]);
  return "(" + s + ")";
}

std::string Letters(uint8_t mask) {
  std::string s;
  for (int c = 0; c < 4; ++c)
    if (mask & (1u << c)) s += kChannelLetters[c];
  return s;
}

// First differing pixel of two planes over the masked channels; false when none.
bool FirstDifference(const RegisterPlane& e, const RegisterPlane& a, StageDivergence* d) {
  const size_t n = static_cast<size_t>(e.width) * static_cast<size_t>(e.height);
  bool found = false;
  for (size_t i = 0; i < n; ++i) {
    bool differs = false;
    for (int c = 0; c < 4; ++c) {
      if (!(e.mask & (1u << c))) continue;
      const float x = e.values[4 * i + static_cast<size_t>(c)];
      const float y = a.values[4 * i + static_cast<size_t>(c)];
      if (!(x == y) && !(std::isnan(x) && std::isnan(y))) differs = true;
    }
    if (!differs) continue;
    ++d->pixels_differing;
    if (found) continue;
    found = true;
    d->has_pixel = true;
    d->x = static_cast<int>(i % static_cast<size_t>(e.width));
    d->y = static_cast<int>(i / static_cast<size_t>(e.width));
    for (size_t c = 0; c < 4; ++c) {
      d->expected[c] = e.values[4 * i + c];
      d->actual[c] = a.values[4 * i + c];
    }
  }
  return found;
}

StageDivergence FromEntry(const StageEntry& e) {
  StageDivergence d;
  d.stage = e.stage;
  d.object = e.object;
  d.object_name = e.object_name;
  d.file = e.file;
  d.reg = e.reg;
  d.text = e.text;
  d.mask = e.mask;
  return d;
}

std::string Join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// The stale inputs of the default reference (see CaseOutcome::stale_inputs); a provenance that
// cannot be read or an input that cannot be hashed is one line too.
std::vector<std::string> StaleReference(const GoldenCase& c, const CaseRender& r) {
  std::string why;
  std::optional<json> recorded = ReadProvenance(ReferenceDir(c, ""), &why);
  if (!recorded) return why.empty() ? std::vector<std::string>{} : std::vector<std::string>{why};
  std::optional<json> now = InputHashes(c, r, &why);
  if (!now) return {why};
  return StaleInputs(*recorded, *now);
}

}  // namespace

std::string DescribeDivergence(const StageDivergence& d) {
  std::string where = fmt::format("stage {}", d.stage);
  if (d.object >= 0) where = fmt::format("object {} ({}) {}", d.object, d.object_name, where);
  std::string s =
      fmt::format("first divergent stage: {} [{}] {}", where, Join(d.text, " | "), d.reg);
  if (!d.reference_text.empty())
    s = fmt::format("first divergent stage: {} [{}, stored as: {}] {}", where, Join(d.text, " | "),
                    Join(d.reference_text, " | "), d.reg);
  if (!d.note.empty()) return s + ": " + d.note;
  const char* unit = d.denominator > 0 ? "counts" : "reals";
  s += fmt::format(".{} at ({}, {}): expected {} actual {} {}", Letters(d.mask), d.x, d.y,
                   Values(d.expected, d.mask), Values(d.actual, d.mask), unit);
  if (d.denominator > 0) {
    std::array<float, 4> e = d.expected, a = d.actual;
    for (size_t c = 0; c < 4; ++c) {
      e[c] /= static_cast<float>(d.denominator);
      a[c] /= static_cast<float>(d.denominator);
    }
    s += fmt::format(" = {} vs {} (/{})", Values(e, d.mask), Values(a, d.mask), d.denominator);
  }
  return s + fmt::format("; {} pixel(s) differ in this register", d.pixels_differing);
}

ReferenceComparison CompareWithReference(const CaseRender& r, const std::string& ref_dir,
                                         const CompareThresholds& thresholds) {
  ReferenceComparison out;
  const std::string exr = (fs::path(ref_dir) / kFinalExr).string();
  const std::string png = (fs::path(ref_dir) / kFinalPng).string();
  std::error_code ec;
  if (!fs::exists(exr, ec)) {
    out.missing = true;
    out.error = fmt::format("no reference {}", exr);
    return out;
  }
  if (!fs::exists(png, ec)) {
    out.error = fmt::format("incomplete reference: {} is missing", png);
    return out;
  }
  std::string why;
  std::optional<FloatImage> expected = ReadImage(exr, &why);
  std::optional<FloatImage> expected8 = expected ? ReadUnorm8Image(png, &why) : std::nullopt;
  if (!expected || !expected8) {
    out.error = why;
    return out;
  }
  out.exact = CompareImages(*expected, r.exact, thresholds);
  out.unorm8 = CompareImages(*expected8, r.unorm8, thresholds);
  // A stored format other than update's fails, like a channel mismatch (compare.h).
  const std::pair<const std::string*, OIIO::TypeDesc> formats[] = {{&exr, OIIO::TypeDesc::FLOAT},
                                                                   {&png, OIIO::TypeDesc::UINT8}};
  for (const auto& [path, type] : formats) {
    if (std::string bad = CheckPixelType(*path, type); !bad.empty()) {
      CompareResult& target = path == &exr ? out.exact : *out.unorm8;
      target.verdict = Verdict::kFail;
      target.structural_mismatch = true;
      target.reasons.push_back(bad);
    }
  }
  out.verdict = Worst(out.exact.verdict, out.unorm8->verdict);
  return out;
}

std::optional<StageDivergence> FirstDivergentStage(const CaseRender& r, const std::string& ref_dir,
                                                   std::string* error) {
  std::error_code ec;
  // No stage images at all: the engine keeps none (fused runs the shader in one pass).
  if (r.stages.empty() || !fs::exists(fs::path(ref_dir) / kStagesDir / kStageIndexFile, ec))
    return std::nullopt;
  std::optional<std::vector<StageEntry>> index = ReadStageIndex(ref_dir, error);
  if (!index) return std::nullopt;
  std::map<std::string, const StageImage*> actual;
  for (const StageImage& s : r.stages) actual[s.file] = &s;
  for (const StageEntry& e : *index) {
    StageDivergence d = FromEntry(e);
    auto it = actual.find(e.file);
    if (it == actual.end()) {
      d.note = fmt::format(
          "the reference holds {}.{} here; this run wrote no such register (the "
          "stages differ)",
          e.reg, Letters(e.mask));
      return d;
    }
    const StageImage& s = *it->second;
    d.denominator = s.plane.denominator;
    if (s.text != e.text) {
      d.reference_text = e.text;
      d.text = s.text;
    }
    const std::string path = (fs::path(ref_dir) / kStagesDir / e.file).string();
    std::optional<RegisterPlane> expected = ReadRegisterExr(path, e.reg, e.mask, error);
    if (!expected) return std::nullopt;
    if (expected->width != s.plane.width || expected->height != s.plane.height ||
        expected->mask != s.plane.mask) {
      d.note = fmt::format("the reference is {}x{} .{}, this run {}x{} .{}", expected->width,
                           expected->height, Letters(expected->mask), s.plane.width, s.plane.height,
                           Letters(s.plane.mask));
      return d;
    }
    if (FirstDifference(*expected, s.plane, &d)) return d;
  }
  // A register this run wrote that the reference does not hold, in execution order.
  for (const StageImage& s : r.stages) {
    bool stored = std::any_of(index->begin(), index->end(),
                              [&](const StageEntry& e) { return e.file == s.file; });
    if (stored) continue;
    StageDivergence d;
    d.stage = s.stage;
    d.object = s.object;
    d.object_name = s.object_name;
    d.file = s.file;
    d.reg = s.plane.name;
    d.text = s.text;
    d.mask = s.plane.mask;
    d.note = "this run wrote this register; the reference holds no such dump";
    return d;
  }
  return std::nullopt;
}

CaseOutcome CheckCase(const GoldenCase& c, Engine engine_kind, engine::Session& session,
                      const RunArgsParser& parse_args, const CheckOptions& options) {
  CaseOutcome o;
  o.name = c.name;
  o.engine = std::string(EngineName(engine_kind));
  o.thresholds = c.thresholds;
  o.tolerance_reason = c.tolerance_reason;
  o.variants = ListVariants(c);

  bool input_error = false;
  std::string why;
  std::optional<CaseRender> render =
      RenderCase(c, engine_kind, session, parse_args, &why, &input_error);
  if (!render) {
    o.verdict = Verdict::kFail;
    o.input_error = input_error;
    o.error = why;
    o.reasons.push_back(why);
    return o;
  }
  o.milliseconds = render->milliseconds;
  o.stale_inputs = StaleReference(c, *render);

  ReferenceComparison best = CompareWithReference(*render, ReferenceDir(c, ""), c.thresholds);
  if (best.missing || !best.error.empty()) {
    o.verdict = Verdict::kFail;
    o.input_error = true;
    o.error = best.missing ? fmt::format("{}: run `ps1x golden update {}` and review the result",
                                         best.error, c.name)
                           : best.error;
    o.reasons.push_back(o.error);
    return o;
  }
  // Variants exist only where measured differences required one; the first that does best wins.
  for (const std::string& v : o.variants) {
    if (best.verdict == Verdict::kPass) break;
    ReferenceComparison cmp = CompareWithReference(*render, ReferenceDir(c, v), c.thresholds);
    if (!cmp.error.empty() || Rank(cmp.verdict) >= Rank(best.verdict)) continue;
    best = std::move(cmp);
    o.variant = v;
  }
  o.verdict = best.verdict;
  o.exact = best.exact;
  o.unorm8 = best.unorm8;
  for (const std::string& r : o.exact.reasons)
    o.reasons.push_back(std::string(kFinalExr) + ": " + r);
  if (o.unorm8)
    for (const std::string& r : o.unorm8->reasons)
      o.reasons.push_back(std::string(kFinalPng) + ": " + r);

  // Stage dumps are compared on every run: a failure names the first divergent stage, and a
  // final image that matches while a stored register differs (an engine disagreeing on a value
  // that a later stage happens to hide) is a warning, never a silent pass.
  const std::string ref_dir = ReferenceDir(c, o.variant);
  std::string stage_error;
  o.divergence = FirstDivergentStage(*render, ref_dir, &stage_error);
  if (!stage_error.empty()) {
    // A stored stage dump that cannot be read is a corrupt fixture (exit 2), not a warning.
    o.verdict = Verdict::kFail;
    o.input_error = true;
    o.error = "stage dumps: " + stage_error;
    o.reasons.push_back(o.error);
    return o;
  }
  if (o.verdict == Verdict::kFail && render->stages.empty() && c.stages &&
      fs::exists(fs::path(ref_dir) / kStagesDir / kStageIndexFile))
    o.reasons.push_back(
        fmt::format("engine {} keeps no per-stage registers: run `ps1x golden "
                    "check {} --engine multipass` for the first divergent stage",
                    o.engine, c.name));
  if (o.verdict == Verdict::kPass && (o.divergence || !stage_error.empty())) {
    o.verdict = options.strict ? Verdict::kFail : Verdict::kWarn;
    if (o.divergence)
      o.reasons.push_back("the final images match, but a stored stage register differs");
    if (options.strict) o.reasons.push_back("--strict: every stored stage must match");
  }

  const bool write = !options.artifacts_dir.empty() &&
                     (o.verdict != Verdict::kPass || options.always_write_artifacts);
  if (!write) return o;
  std::error_code ec;
  const fs::path dir(options.artifacts_dir);
  fs::create_directories(dir, ec);
  if (ec) {
    o.reasons.push_back(fmt::format("cannot create '{}': {}", dir.string(), ec.message()));
    return o;
  }
  o.artifacts_dir = dir.string();
  auto note = [&](const std::string& w) {
    if (!w.empty()) o.reasons.push_back("artifacts: " + w);
    return w.empty();
  };
  o.actual_exr = (dir / "actual.exr").string();
  o.actual_png = (dir / "actual.png").string();
  if (!note(WriteImage(o.actual_exr, render->exact, PixelType::kFloat))) o.actual_exr.clear();
  if (!note(WriteImage(o.actual_png, render->unorm8, PixelType::kUint8))) o.actual_png.clear();
  o.expected_png = (dir / "expected.png").string();
  fs::copy_file(fs::path(ref_dir) / kFinalPng, o.expected_png, fs::copy_options::overwrite_existing,
                ec);
  if (ec) {
    note(fmt::format("cannot copy the expected image: {}", ec.message()));
    o.expected_png.clear();
  }
  std::string reason;
  std::optional<FloatImage> expected = ReadImage((fs::path(ref_dir) / kFinalExr).string(), &reason);
  std::optional<DiffImages> diff =
      expected ? MakeDiffImages(*expected, render->exact, &reason) : std::nullopt;
  if (diff) {
    o.diff_png = (dir / "diff.png").string();
    o.heatmap_png = (dir / "heatmap.png").string();
    if (!note(WriteDiffImages(*diff, o.diff_png, o.heatmap_png))) {
      o.diff_png.clear();
      o.heatmap_png.clear();
    }
  } else if (o.verdict != Verdict::kPass) {
    note(fmt::format("no difference images: {}", reason));
  }
  // The divergent stage's register as this run computed it, beside the reference's.
  if (o.divergence && o.divergence->has_pixel) {
    for (const StageImage& s : render->stages)
      if (s.file == o.divergence->file)
        note(WriteRegisterExr((dir / ("actual_" + s.file)).string(), s.plane, true));
  }
  return o;
}

json OutcomeJson(const CaseOutcome& o) {
  json j{{"case", o.name},
         {"verdict", VerdictName(o.verdict)},
         {"engine", o.engine},
         {"input_error", o.input_error},
         {"error", o.error.empty() ? json(nullptr) : json(o.error)},
         {"variant", o.variant.empty() ? json(nullptr) : json(o.variant)},
         {"variants", o.variants},
         {"thresholds", ThresholdsJson(o.thresholds)},
         {"tolerance_reason", o.tolerance_reason},
         {"reasons", o.reasons},
         {"stale", !o.stale_inputs.empty()},
         {"stale_inputs", o.stale_inputs},
         {"milliseconds", o.milliseconds}};
  if (o.error.empty()) j["final_exr"] = CompareResultJson(o.exact);
  if (o.unorm8) j["final_png"] = CompareResultJson(*o.unorm8);
  if (o.divergence) {
    const StageDivergence& d = *o.divergence;
    json dj{{"stage", d.stage},
            {"object", d.object < 0 ? json(nullptr) : json(d.object)},
            {"object_name", d.object_name},
            {"file", d.file},
            {"register", d.reg},
            {"text", d.text},
            {"reference_text", d.reference_text.empty() ? json(nullptr) : json(d.reference_text)},
            {"mask", Letters(d.mask)},
            {"note", d.note.empty() ? json(nullptr) : json(d.note)},
            {"description", DescribeDivergence(d)}};
    if (d.has_pixel) {
      dj["x"] = d.x;
      dj["y"] = d.y;
      dj["denominator"] = d.denominator;
      dj["expected"] = d.expected;
      dj["actual"] = d.actual;
      dj["pixels_differing"] = d.pixels_differing;
    }
    j["first_divergent_stage"] = dj;
  }
  json a = json::object();
  const std::pair<const char*, const std::string*> files[] = {
      {"dir", &o.artifacts_dir},     {"expected", &o.expected_png}, {"actual_exr", &o.actual_exr},
      {"actual_png", &o.actual_png}, {"diff", &o.diff_png},         {"heatmap", &o.heatmap_png}};
  for (const auto& [key, path] : files)
    if (!path->empty()) a[key] = *path;
  j["artifacts"] = a;
  return j;
}

ReportCase ToReportCase(const CaseOutcome& o) {
  ReportCase rc;
  rc.name = o.name;
  rc.expected_image = o.expected_png;
  rc.actual_image = o.actual_png;
  rc.diff_image = o.diff_png;
  rc.heatmap_image = o.heatmap_png;
  rc.result = o.exact;
  if (!o.error.empty()) {
    rc.result.verdict = Verdict::kFail;
    rc.result.reasons = {o.error};
  }
  rc.thresholds = o.thresholds;
  rc.tolerance_reason = o.tolerance_reason;
  rc.variant = o.variant;
  rc.notes.push_back(fmt::format("engine {}, {:.1f} ms", o.engine, o.milliseconds));
  if (o.unorm8)
    rc.notes.push_back(fmt::format("final.png (8-bit): {}, max error {:.6g}",
                                   VerdictName(o.unorm8->verdict), o.unorm8->max_error));
  if (o.divergence) rc.notes.push_back(DescribeDivergence(*o.divergence));
  return rc;
}

}  // namespace ps1x::golden
