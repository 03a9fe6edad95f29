#include "bench/measure.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

namespace ps1x::bench {

int Unorm8(double v) {
  double c = std::clamp(v, 0.0, 1.0);
  return static_cast<int>(std::floor(c * 255.0 + 0.5));
}

namespace {
// Distinct values and largest consecutive jump of one group's 8-bit outputs.
struct Banding {
  int levels = 0;
  int largest_step = 0;
};
Banding BandingOf(const std::vector<int>& outputs) {
  Banding b;
  b.levels = static_cast<int>(std::set<int>(outputs.begin(), outputs.end()).size());
  for (size_t i = 1; i < outputs.size(); ++i)
    b.largest_step = std::max(b.largest_step, std::abs(outputs[i] - outputs[i - 1]));
  return b;
}
}  // namespace

ImageError MeasureImageError(const std::vector<Sample>& samples) {
  ImageError e;
  e.pixels = samples.size();
  double sum_sq = 0;
  for (const Sample& x : samples) {
    const double d = std::abs(x.value - x.exact);
    e.max_error = std::max(e.max_error, d);
    sum_sq += d * d;
  }
  if (!samples.empty()) e.rms_error = std::sqrt(sum_sq / static_cast<double>(samples.size()));
  return e;
}

ErrorStats MeasureError(const std::vector<Sample>& samples) {
  ErrorStats s;
  s.samples = samples.size();
  if (samples.empty()) return s;
  const ImageError e = MeasureImageError(samples);
  s.max_error = e.max_error;
  s.rms_error = e.rms_error;

  int groups = 0;
  s.min_levels = 1 << 30;
  double level_sum = 0, ideal_sum = 0;
  for (size_t begin = 0; begin < samples.size();) {
    size_t end = begin;
    std::vector<int> got, ideal;
    while (end < samples.size() && samples[end].group == samples[begin].group) {
      got.push_back(samples[end].unorm8);
      ideal.push_back(Unorm8(samples[end].exact));
      ++end;
    }
    Banding b = BandingOf(got), i = BandingOf(ideal);
    level_sum += b.levels;
    ideal_sum += i.levels;
    s.min_levels = std::min(s.min_levels, b.levels);
    s.largest_step = std::max(s.largest_step, b.largest_step);
    s.ideal_largest_step = std::max(s.ideal_largest_step, i.largest_step);
    ++groups;
    begin = end;
  }
  s.levels = level_sum / groups;
  s.ideal_levels = ideal_sum / groups;
  return s;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  size_t h = values.size() / 2;
  return values.size() % 2 ? values[h] : 0.5 * (values[h - 1] + values[h]);
}

std::vector<size_t> ParetoFront(const std::vector<Point>& points) {
  std::vector<size_t> front;
  for (size_t i = 0; i < points.size(); ++i) {
    bool dominated = false;
    for (size_t j = 0; j < points.size() && !dominated; ++j) {
      const Point &a = points[j], &b = points[i];
      dominated = a.time <= b.time && a.error <= b.error && (a.time < b.time || a.error < b.error);
    }
    if (!dominated) front.push_back(i);
  }
  std::sort(front.begin(), front.end(), [&](size_t a, size_t b) {
    return points[a].time != points[b].time ? points[a].time < points[b].time
                                            : points[a].error < points[b].error;
  });
  return front;
}

}  // namespace ps1x::bench
