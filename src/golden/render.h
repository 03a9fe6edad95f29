// Renders one golden case with one engine: a `ps1x run` invocation or a scene, into
// what the references hold - the final image as exact reals and as the 8-bit target, and every
// live stage's written registers.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "golden/case.h"
#include "image/image_io.h"
#include "image/register_dump.h"

namespace ps1x::golden {

// One register one stage wrote, over the whole frame. Values are grid counts (reals under
// `float`); pixels the job does not own (scenes) are zero, so only owned pixels can differ.
struct StageImage {
  std::string file;  // "stage03_r0.exr"; scenes with several objects: "o02_stage03_r0.exr"
  int object = -1;   // scene object index; -1 for a run case
  std::string object_name;
  int stage = 0;                  // Plan::stages index
  std::vector<std::string> text;  // the stage's asm lines
  RegisterPlane plane;            // name = register ("r0"), denominator = the grid's
};

struct CaseRender {
  FloatImage exact;                   // 4 channels: r0 as reals (count / D as one float32 division)
  FloatImage unorm8;                  // 4 channels: the 8-bit target's bytes / 255 (exact in float)
  std::vector<StageImage> stages;     // in execution order; empty unless the case keeps stages
  std::vector<std::string> profiles;  // profile names used (one per run; per object for scenes)
  std::string version;                // "ps.1.1" (run cases)
  double milliseconds = 0;            // engine time
  std::vector<InputFile> inputs;      // every file the render read: shader or scene first
};

// Renders `c` with `engine_kind` through `session`. nullopt and a one-line reason when the
// shader, scene or arguments are bad (*input_error = true: exit 2) or the engine cannot run
// (*input_error = false: the case fails).
std::optional<CaseRender> RenderCase(const GoldenCase& c, Engine engine_kind,
                                     engine::Session& session, const RunArgsParser& parse_args,
                                     std::string* reason, bool* input_error);

}  // namespace ps1x::golden
