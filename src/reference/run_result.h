// What an engine returns for one shader run: every stage's written registers as images of grid
// counts, clip/saturate counters, the final r0. Shared by the reference, multipass and fused
// engines so that they can be compared bit for bit and dumped the same way.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec4.hpp>
#include <string>
#include <vector>

#include "asm/program.h"

namespace ps1x {

// One register over the whole frame. Values are grid counts (exact integers held in float)
// under a quantized profile, raw floats under `float`. Real value = count / denominator.
struct RegisterImage {
  Register reg;
  uint8_t mask = kMaskAll;  // channels that hold meaningful values
  int width = 0, height = 0;
  std::vector<glm::vec4> values;  // row-major from the top-left
};

struct ChannelCounts {
  std::array<int64_t, 4> clipped{};    // clamped at the profile's range
  std::array<int64_t, 4> saturated{};  // clamped by _sat
};

struct StageResult {
  int stage = 0;                       // Plan::stages index
  std::vector<int> instructions;       // Program::instructions indices
  std::vector<RegisterImage> written;  // registers this stage wrote, masked channels only
  ChannelCounts counts;
  double milliseconds = 0;  // engine time for this stage (0 where not measured)
  std::string glsl;         // multipass: the stage's generated fragment shader (empty otherwise)
};

struct RunResult {
  int width = 0, height = 0;
  int grid_denominator = 0;         // 0 for float
  std::vector<StageResult> stages;  // live stages in execution order
  RegisterImage r0;                 // final colour register (background where uncovered)
  std::vector<uint8_t> killed;      // 1 where texkill discarded the pixel (empty: none)
  std::vector<float> depth;         // texdepth/texm3x2depth output (empty: not written)
  ChannelCounts totals;
  std::string fused_glsl;  // fused: the generated fragment shader of the whole program
};

}  // namespace ps1x
