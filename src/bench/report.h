// What `ps1x bench` writes (README "Speed against error"): JSON and CSV rows, the terminal table,
// and the gnuplot chart of time against max error with the Pareto front.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/bench.h"

namespace ps1x::bench {

constexpr char kJsonSchema[] = "ps1x-bench/1";

nlohmann::json ReportJson(const BenchReport& report);
// One row per method and engine (a method that did not run has one row with its reason).
std::string ReportCsv(const BenchReport& report);
// The terminal table: one line per method, time per engine.
std::string ReportTable(const BenchReport& report);

// The chart's engine for ps.1.x methods: fused, else multipass, else reference (the first that
// timed any method). Float GLSL methods always use their native pass.
std::string ChartEngine(const BenchReport& report);

struct ChartPoint {
  std::string label;    // "m8 qa nv2x"
  std::string profile;  // series ("native" for the float GLSL passes)
  double error_steps = 0;
  double ms_per_mpix = 0;
  int slots = 0;  // arithmetic slots + texture stages (ps.1.x only)
  bool native = false;
  bool on_front = false;       // on its profile's Pareto front of time against error
  bool on_slot_front = false;  // on its profile's front of slots + stages against error
};
// Measured methods with a time on the chart engine; errors below kErrorFloor are raised to it
// so that they show on a log axis. The fronts are per profile and over ps.1.x methods only: the
// native float passes are drawn as reference points (they are what a modern GPU runs, not a
// choice on ps.1.x hardware).
constexpr double kErrorFloor = 1e-4;
std::vector<ChartPoint> ChartPoints(const BenchReport& report);

// The gnuplot script that draws the chart into `png_path`.
std::string PlotScript(const BenchReport& report, const std::string& png_path);
// Runs `gnuplot` (the path given) on the script, into a temporary file renamed to `png_path`
// on success. Returns an empty string on success, else a one-line reason.
std::string WritePlot(const BenchReport& report, const std::string& png_path,
                      const std::string& gnuplot = "gnuplot");

}  // namespace ps1x::bench
