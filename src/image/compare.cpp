#include "image/compare.h"

#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "image/oiio_util.h"

namespace ps1x {

namespace {

struct VerdictRow {
  Verdict verdict;
  const char* name;
};
constexpr VerdictRow kVerdicts[] = {
    {Verdict::kPass, "pass"},
    {Verdict::kWarn, "warn"},
    {Verdict::kFail, "fail"},
};

std::string ChannelName(int c, int nchannels) {
  static constexpr char kRgba[] = "RGBA";
  if (nchannels <= 4 && c >= 0 && c < 4) return std::string(1, kRgba[c]);
  return fmt::format("{}", c);
}

// Numbers in reasons: shortest round-trip form, so "0.1" reads as the user wrote it.
std::string Num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

std::string Percent(int64_t count, int64_t total) {
  return total > 0 ? Num(100.0 * static_cast<double>(count) / static_cast<double>(total)) + "%"
                   : "0%";
}

// The NaN/Inf rule: two values agree when both are NaN, or they are equal (so +Inf matches +Inf);
// only then is their difference a number.
bool NonfiniteMismatch(float a, float b) {
  if (std::isfinite(a) && std::isfinite(b)) return false;
  if (std::isnan(a) && std::isnan(b)) return false;
  return !(a == b);
}

// |a - b| in double (exact for floats), 0 for agreeing non-finite values.
double AbsDiff(float a, float b) {
  if (!std::isfinite(a) || !std::isfinite(b)) return 0;
  return std::fabs(static_cast<double>(a) - static_cast<double>(b));
}

bool Malformed(const FloatImage& img) {
  return img.width < 0 || img.height < 0 || img.channels < 0 ||
         img.pixels.size() != static_cast<size_t>(img.width) * img.height * img.channels;
}

// Percent allowances are compared as idiff does: count > percent / 100 * pixels.
bool OverPercent(int64_t count, double percent, int64_t pixels) {
  return static_cast<double>(count) > percent / 100.0 * static_cast<double>(pixels);
}

nlohmann::json JsonNumber(double v) {
  if (std::isfinite(v)) return v;
  return Num(v);
}

}  // namespace

std::string_view VerdictName(Verdict v) {
  for (const VerdictRow& r : kVerdicts) {
    if (r.verdict == v) return r.name;
  }
  return "fail";
}

CompareResult CompareImages(const FloatImage& expected, const FloatImage& actual,
                            const CompareThresholds& t) {
  CompareResult r;
  r.width = expected.width;
  r.height = expected.height;
  r.channels = expected.channels;
  r.pixels = static_cast<int64_t>(expected.width) * expected.height;

  // Structure first: idiff 2.4 would compare over the union of the windows (black padding) or
  // ignore extra channels; a golden must not pass that way.
  if (Malformed(expected) || Malformed(actual)) {
    r.reasons.push_back("malformed image: pixel count does not match width x height x channels");
  }
  if (expected.width != actual.width || expected.height != actual.height) {
    r.reasons.push_back(fmt::format("size differs: expected {}x{}, actual {}x{}", expected.width,
                                    expected.height, actual.width, actual.height));
  }
  if (expected.channels != actual.channels) {
    r.reasons.push_back(fmt::format("channel count differs: expected {}, actual {}",
                                    expected.channels, actual.channels));
  }
  if (!r.reasons.empty()) {
    r.structural_mismatch = true;
    r.verdict = Verdict::kFail;
    return r;
  }

  // One scan in scan order (deterministic): NaN/Inf agreement, the maximum and its first
  // location, and per-pixel threshold counts in double precision.
  const int nch = expected.channels;
  const size_t npix = static_cast<size_t>(r.pixels);
  std::vector<float> a = expected.pixels, b = actual.pixels;
  for (size_t p = 0; p < npix; ++p) {
    bool over_fail = false, over_warn = false;
    for (int c = 0; c < nch; ++c) {
      const size_t k = p * nch + c;
      const float ea = expected.pixels[k], ab = actual.pixels[k];
      if (NonfiniteMismatch(ea, ab)) {
        if (r.nonfinite_mismatches++ == 0) {
          r.nonfinite_x = static_cast<int>(p % expected.width);
          r.nonfinite_y = static_cast<int>(p / expected.width);
          r.nonfinite_channel = c;
          r.expected_at_nonfinite = ea;
          r.actual_at_nonfinite = ab;
        }
        over_fail = over_warn = true;
      }
      // OIIO's statistics see 0 for any non-finite pair: mismatches are reported apart, and
      // agreeing NaN/Inf are no error.
      if (!std::isfinite(ea) || !std::isfinite(ab)) a[k] = b[k] = 0;
      const double d = AbsDiff(ea, ab);
      if (d > r.max_error) {
        r.max_error = d;
        r.max_x = static_cast<int>(p % expected.width);
        r.max_y = static_cast<int>(p / expected.width);
        r.max_channel = c;
        r.expected_at_max = ea;
        r.actual_at_max = ab;
      }
      over_fail = over_fail || d > t.fail;
      over_warn = over_warn || d > t.warn;
    }
    r.pixels_over_fail += over_fail ? 1 : 0;
    r.pixels_over_warn += over_warn ? 1 : 0;
  }

  if (npix > 0) {
    OIIO::ImageBuf ba =
        image_detail::ToImageBuf(FloatImage{expected.width, expected.height, nch, a});
    OIIO::ImageBuf bb =
        image_detail::ToImageBuf(FloatImage{expected.width, expected.height, nch, b});
    OIIO::ImageBufAlgo::CompareResults cr =
        OIIO::ImageBufAlgo::compare(ba, bb, static_cast<float>(t.fail), static_cast<float>(t.warn));
    r.mean_error = cr.meanerror;
    r.rms_error = cr.rms_error;
    r.psnr = cr.rms_error > 0 ? cr.PSNR : std::numeric_limits<double>::infinity();
  }

  // Verdict, rules in the order documented in compare.h.
  std::vector<std::string> fails, warns;
  if (r.nonfinite_mismatches > 0) {
    fails.push_back(fmt::format(
        "NaN/Inf mismatch in {} channel(s), first at ({}, {}) channel {}: "
        "expected {}, actual {}",
        r.nonfinite_mismatches, r.nonfinite_x, r.nonfinite_y, ChannelName(r.nonfinite_channel, nch),
        Num(r.expected_at_nonfinite), Num(r.actual_at_nonfinite)));
  }
  if (r.max_error > t.hardfail) {
    fails.push_back(fmt::format("max error {} at ({}, {}) channel {} is over hardfail {}",
                                Num(r.max_error), r.max_x, r.max_y, ChannelName(r.max_channel, nch),
                                Num(t.hardfail)));
  }
  const bool fail_over_percent = OverPercent(r.pixels_over_fail, t.failpercent, r.pixels);
  if (fail_over_percent) {
    fails.push_back(fmt::format("{} of {} pixels ({}) over fail {}, more than failpercent {}%",
                                r.pixels_over_fail, r.pixels, Percent(r.pixels_over_fail, r.pixels),
                                Num(t.fail), Num(t.failpercent)));
  } else if (r.pixels_over_fail > 0) {
    warns.push_back(fmt::format("{} of {} pixels ({}) over fail {}, tolerated by failpercent {}%",
                                r.pixels_over_fail, r.pixels, Percent(r.pixels_over_fail, r.pixels),
                                Num(t.fail), Num(t.failpercent)));
  }
  if (OverPercent(r.pixels_over_warn, t.warnpercent, r.pixels)) {
    warns.push_back(fmt::format("{} of {} pixels ({}) over warn {}, more than warnpercent {}%",
                                r.pixels_over_warn, r.pixels, Percent(r.pixels_over_warn, r.pixels),
                                Num(t.warn), Num(t.warnpercent)));
  }
  if (!fails.empty()) {
    r.verdict = Verdict::kFail;
    r.reasons = fails;
  } else if (!warns.empty()) {
    r.verdict = Verdict::kWarn;
    r.reasons = warns;
  }
  return r;
}

namespace {

// The stored pixel type of a file (header only), e.g. "uint8", "half".
std::optional<std::string> FilePixelType(const std::string& path, std::string* reason) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    *reason = fmt::format("cannot read '{}': {}", path, OIIO::geterror());
    return std::nullopt;
  }
  std::string type = in->spec().format.c_str();
  in->close();
  return type;
}

}  // namespace

std::optional<CompareResult> CompareFiles(const std::string& expected_path,
                                          const std::string& actual_path,
                                          const CompareThresholds& thresholds,
                                          std::string* reason) {
  std::string local;
  if (!reason) reason = &local;
  auto expected = ReadImage(expected_path, reason);
  if (!expected) return std::nullopt;
  auto actual = ReadImage(actual_path, reason);
  if (!actual) return std::nullopt;
  auto expected_type = FilePixelType(expected_path, reason);
  if (!expected_type) return std::nullopt;
  auto actual_type = FilePixelType(actual_path, reason);
  if (!actual_type) return std::nullopt;
  CompareResult r = CompareImages(*expected, *actual, thresholds);
  if (*expected_type != *actual_type) {
    if (!r.structural_mismatch) r.reasons.clear();
    r.reasons.insert(r.reasons.begin(), fmt::format("pixel format differs: expected {}, actual {}",
                                                    *expected_type, *actual_type));
    r.structural_mismatch = true;
    r.verdict = Verdict::kFail;
  }
  return r;
}

namespace {

// Heatmap ramp for e / max_error in (0, 1]; stops are (t, r, g, b), linear between them. The
// first stop is a visible dark blue, not black, so that black means "no difference" only.
constexpr std::array<std::array<float, 4>, 5> kRamp = {{
    {0.0f, 0.0f, 0.0f, 0.35f},
    {0.25f, 0.0f, 0.0f, 1.0f},
    {0.5f, 0.0f, 1.0f, 1.0f},
    {0.75f, 1.0f, 1.0f, 0.0f},
    {1.0f, 1.0f, 0.0f, 0.0f},
}};
constexpr float kNonfiniteColour[3] = {1.0f, 0.0f, 1.0f};  // magenta

void RampColour(double t, float out[3]) {
  t = std::clamp(t, 0.0, 1.0);
  for (size_t s = 1; s < kRamp.size(); ++s) {
    if (t <= kRamp[s][0] || s + 1 == kRamp.size()) {
      const double t0 = kRamp[s - 1][0], t1 = kRamp[s][0];
      const double f = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
      for (int c = 0; c < 3; ++c) {
        out[c] =
            static_cast<float>(kRamp[s - 1][c + 1] + f * (kRamp[s][c + 1] - kRamp[s - 1][c + 1]));
      }
      return;
    }
  }
}

}  // namespace

std::optional<DiffImages> MakeDiffImages(const FloatImage& expected, const FloatImage& actual,
                                         std::string* reason) {
  std::string local;
  if (!reason) reason = &local;
  if (Malformed(expected) || Malformed(actual) || expected.width != actual.width ||
      expected.height != actual.height || expected.channels != actual.channels ||
      expected.channels <= 0) {
    *reason = fmt::format("cannot make a difference image of {}x{}x{} and {}x{}x{} images",
                          expected.width, expected.height, expected.channels, actual.width,
                          actual.height, actual.channels);
    return std::nullopt;
  }
  const int nch = expected.channels;
  const size_t npix = static_cast<size_t>(expected.width) * expected.height;
  DiffImages d;
  for (size_t k = 0; k < expected.pixels.size(); ++k) {
    d.max_error = std::max(d.max_error, AbsDiff(expected.pixels[k], actual.pixels[k]));
  }
  d.gain = d.max_error > 0 ? 1.0 / d.max_error : 0.0;
  d.abs_diff = FloatImage{expected.width, expected.height, 3, {}};
  d.heatmap = FloatImage{expected.width, expected.height, 3, {}};
  d.abs_diff.pixels.assign(npix * 3, 0.0f);
  d.heatmap.pixels.assign(npix * 3, 0.0f);
  for (size_t p = 0; p < npix; ++p) {
    double diff[4] = {0, 0, 0, 0};  // per shown RGB channel (grey for 1-2 channel images)
    double largest = 0;
    bool nonfinite = false;
    for (int c = 0; c < nch; ++c) {
      const float ea = expected.pixels[p * nch + c], ab = actual.pixels[p * nch + c];
      const bool bad = NonfiniteMismatch(ea, ab);
      const double e = bad ? d.max_error : AbsDiff(ea, ab);
      const double scaled = bad ? 1.0 : std::min(1.0, e * d.gain);
      nonfinite = nonfinite || bad;
      largest = std::max(largest, e);
      if (nch >= 3 && c < 3) diff[c] = scaled;
      if (nch < 3) diff[0] = diff[1] = diff[2] = std::max(diff[0], scaled);
    }
    float* out = &d.abs_diff.pixels[p * 3];
    for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(diff[c]);
    float* heat = &d.heatmap.pixels[p * 3];
    if (nonfinite) {
      std::copy(kNonfiniteColour, kNonfiniteColour + 3, heat);
    } else if (largest > 0) {
      RampColour(largest * d.gain, heat);
    }
  }
  return d;
}

std::string WriteDiffImages(const DiffImages& diff, const std::string& abs_diff_path,
                            const std::string& heatmap_path) {
  if (std::string why = WriteImage(abs_diff_path, diff.abs_diff, PixelType::kUint8); !why.empty()) {
    return why;
  }
  return WriteImage(heatmap_path, diff.heatmap, PixelType::kUint8);
}

nlohmann::json CompareResultJson(const CompareResult& r) {
  nlohmann::json j = {
      {"verdict", VerdictName(r.verdict)},
      {"reasons", r.reasons},
      {"structural_mismatch", r.structural_mismatch},
      {"width", r.width},
      {"height", r.height},
      {"channels", r.channels},
      {"pixels", r.pixels},
  };
  if (r.structural_mismatch) return j;
  j["max_error"] = JsonNumber(r.max_error);
  j["max_at"] = {{"x", r.max_x},
                 {"y", r.max_y},
                 {"channel", r.max_channel},
                 {"expected", JsonNumber(r.expected_at_max)},
                 {"actual", JsonNumber(r.actual_at_max)}};
  j["mean_error"] = JsonNumber(r.mean_error);
  j["rms_error"] = JsonNumber(r.rms_error);
  j["psnr"] = JsonNumber(r.psnr);
  j["pixels_over_fail"] = r.pixels_over_fail;
  j["pixels_over_warn"] = r.pixels_over_warn;
  j["nonfinite_mismatches"] = r.nonfinite_mismatches;
  if (r.nonfinite_mismatches > 0) {
    j["first_nonfinite"] = {{"x", r.nonfinite_x},
                            {"y", r.nonfinite_y},
                            {"channel", r.nonfinite_channel},
                            {"expected", JsonNumber(r.expected_at_nonfinite)},
                            {"actual", JsonNumber(r.actual_at_nonfinite)}};
  }
  return j;
}

nlohmann::json ThresholdsJson(const CompareThresholds& t) {
  return {{"fail", JsonNumber(t.fail)},
          {"failpercent", JsonNumber(t.failpercent)},
          {"hardfail", JsonNumber(t.hardfail)},
          {"warn", JsonNumber(t.warn)},
          {"warnpercent", JsonNumber(t.warnpercent)}};
}

bool ThresholdsFromJson(const nlohmann::json& j, CompareThresholds* out, std::string* reason) {
  std::string local;
  if (!reason) reason = &local;
  if (!j.is_object()) {
    *reason = "tolerances: expected an object, found " + std::string(j.type_name());
    return false;
  }
  struct Field {
    const char* key;
    double CompareThresholds::*member;
  };
  static constexpr Field kFields[] = {
      {"fail", &CompareThresholds::fail},
      {"failpercent", &CompareThresholds::failpercent},
      {"hardfail", &CompareThresholds::hardfail},
      {"warn", &CompareThresholds::warn},
      {"warnpercent", &CompareThresholds::warnpercent},
  };
  CompareThresholds t = *out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "reason") continue;
    const Field* field = nullptr;
    for (const Field& f : kFields) {
      if (it.key() == f.key) field = &f;
    }
    if (!field) {
      *reason = fmt::format(
          "tolerances: unknown key '{}' (expected fail, failpercent, hardfail, "
          "warn, warnpercent or reason)",
          it.key());
      return false;
    }
    double v;
    if (it->is_number()) {
      v = it->get<double>();
    } else if (it->is_string() && it->get<std::string>() == "inf") {
      v = std::numeric_limits<double>::infinity();
    } else {
      *reason = fmt::format("tolerances: '{}' expected a number, found {}", it.key(), it->dump());
      return false;
    }
    if (!(v >= 0)) {
      *reason = fmt::format("tolerances: '{}' expected a value >= 0, found {}", it.key(), Num(v));
      return false;
    }
    t.*(field->member) = v;
  }
  *out = t;
  return true;
}

}  // namespace ps1x
