// The measures of the benchmark (README "Speed against error"): error against x^n evaluated in
// double, the banding an 8-bit render target shows, medians of repeated timings and the Pareto
// front of the time-against-error chart. Pure functions of values, so tests can check them by hand.
#pragma once

#include <cstddef>
#include <vector>

namespace ps1x::bench {

// One output of a method at one input: `value` the real value the method produced (a register
// value as a real, or a float), `exact` = x^n in double, `unorm8` what an 8-bit render target
// holds for `value` (0..255), and `group` the sweep row it belongs to (a per-pixel exponent).
struct Sample {
  double value = 0;
  double exact = 0;
  int unorm8 = 0;
  int group = 0;
};

struct ErrorStats {
  size_t samples = 0;
  double max_error = 0;                                   // max |value - exact|
  double rms_error = 0;                                   // sqrt(mean (value - exact)^2)
  double max_steps() const { return max_error * 255.0; }  // in 8-bit steps (1/255)
  double rms_steps() const { return rms_error * 255.0; }
  // Banding, on the 8-bit outputs of each group (inputs in increasing x within a group):
  // distinct levels (averaged over groups when there are several; the minimum is reported too)
  // and the largest jump between consecutive inputs, in 8-bit steps.
  double levels = 0;
  int min_levels = 0;
  int largest_step = 0;
  // The same two for round(255 x^n) itself: what a perfect method would show.
  double ideal_levels = 0;
  int ideal_largest_step = 0;
};

// Samples must be ordered by group, then by increasing x inside a group.
ErrorStats MeasureError(const std::vector<Sample>& samples);

// The error over the pixels of a rendered image (the sphere): max and RMS of |value - exact|
// over the samples, in reals and in 8-bit steps. No banding: pixels have no order of x.
struct ImageError {
  size_t pixels = 0;
  double max_error = 0;
  double rms_error = 0;
  double max_steps() const { return max_error * 255.0; }
  double rms_steps() const { return rms_error * 255.0; }
};
ImageError MeasureImageError(const std::vector<Sample>& samples);

// round(255 v) for v clamped to [0,1], ties up: the 8-bit target value of an exact result.
int Unorm8(double v);

// The median of the values (mean of the two middle ones for an even count); 0 when empty.
double Median(std::vector<double> values);

// A point of the chart: both coordinates are minimized.
struct Point {
  double time = 0;
  double error = 0;
};
// Indices of the points no other point dominates (another point with time <= and error <=,
// one of them strictly), ordered by increasing time. Equal points are all kept.
std::vector<size_t> ParetoFront(const std::vector<Point>& points);

}  // namespace ps1x::bench
