// The CPU reference interpreter: the single C++ statement of every hardware rule
// (docs/arithmetic.md, docs/hardware.md sections 4-7 and 11). It is the oracle every GL engine
// is compared against.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "asm/program.h"
#include "common/diagnostic.h"
#include "common/inputs.h"
#include "profile/profile.h"
#include "reference/execution_plan.h"
#include "reference/run_result.h"
#include "validate/plan.h"

namespace ps1x {

// One stage at one pixel, for `ps1x run --trace X,Y`.
struct TraceSource {
  std::string text;                  // the source as written: "1-r0.a"
  std::array<double, 4> raw{};       // register value read (counts; raw floats under `float`)
  std::array<double, 4> modified{};  // after selector and modifiers, in counts (may be .5)
};
// A named real-valued intermediate of a texture stage (coordinates, dot products, the reflection
// vector, the filtered 8-bit texel), for traces.
struct TraceValue {
  std::string name;  // "coord", "dot", "R", "texel8", "luminance", "depth"
  std::array<double, 4> value{};
};
struct TraceInstruction {
  int instruction = 0;  // Program::instructions index
  std::string text;     // asm line
  std::vector<TraceSource> sources;
  std::array<double, 4> exact{};    // the operation's exact result after the shift, in counts
  std::array<double, 4> result{};   // after rounding, _sat and range clamp, in counts
  uint8_t written = 0;              // mask bits written
  uint8_t saturated = 0;            // bits clamped by _sat
  uint8_t clipped = 0;              // bits clamped at the profile range
  std::vector<TraceValue> address;  // texture stages only: the float addressing steps
  bool killed = false;              // texkill: this instruction discarded the pixel
};
struct TraceStage {
  int stage = 0;
  std::vector<TraceInstruction> instructions;
};
struct PixelTrace {
  int x = 0, y = 0;
  bool covered = true;
  bool killed = false;
  std::vector<TraceStage> stages;
  std::array<double, 4> final_counts{};  // r0
  std::array<double, 4> final_real{};    // r0 / D
  std::array<int, 4> final_8bit{};       // as an 8-bit render target holds it
};

struct ReferenceOutput {
  RunResult result;
  std::optional<PixelTrace> trace;
  Diagnostics diagnostics;  // warnings such as undefined alpha after `phase`
};

// What an 8-bit render target holds for a final register value (counts, or reals under
// `float`): clamp to [0,1], then the nearest of 0..255, ties up (exact integers on a grid:
// Round(clamp(k, 0, D) * 255, D)). `-o x.png` and PixelTrace::final_8bit use this.
int RegisterToUnorm8(double value, const Profile& profile);

// Warning X001 for each r#.a read after the ps.1.4 `phase` marker before it is written again
// (docs/hardware.md 2.5; every engine reads that alpha as 0). A property of the text, so all
// engines report it alike.
void CheckPhaseAlpha(const Program& program, Diagnostics* diags);

// Runs a resolved plan (execution_plan.h). Never throws on user input.
ReferenceOutput RunReference(const ExecutionPlan& plan);
// Expects a validated program and its plan: Resolve, then the above.
ReferenceOutput RunReference(const Program& program, const Plan& plan, const Profile& profile,
                             const ShaderInputs& inputs, const ReferenceOptions& options = {});

}  // namespace ps1x
