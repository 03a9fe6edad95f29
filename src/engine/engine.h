// The engines behind one interface: the CPU reference interpreter, the multipass GL
// engine (one quantizing pass per stage) and the fused GL engine (one pass), all bit-identical.
// A Session owns what is expensive to make - the GL context and its program cache - so that a
// scene with many objects, a golden run or a benchmark makes them once.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "asm/program.h"
#include "common/inputs.h"
#include "common/run_kinds.h"
#include "profile/profile.h"
#include "reference/interpreter.h"
#include "reference/run_result.h"
#include "validate/plan.h"

namespace ps1x::engine {

struct RunRequest {
  const Program* program = nullptr;
  const Plan* plan = nullptr;
  const Profile* profile = nullptr;
  const ShaderInputs* inputs = nullptr;
  ReferenceOptions options;  // trace pixel (reference only), keep stage images
  // Clip/saturate counts and depth (docs/design.md decision 10). false: a plain render; the GL
  // engines write and read back r0 alone (and the kill state, which r0 depends on), and the
  // result's totals, stage counts and depth stay empty. The reference computes them anyway.
  bool statistics = true;
};

// Where a GL run's wall time went (zero for the reference). Draws are finished (glFinish)
// before their time is taken, so `draw` is the GPU's work and `readback` only the copy.
struct GlTimes {
  double inputs_ms = 0;    // CPU: inputs converted to counts (colours, texture coordinates)
  double upload_ms = 0;    // textures uploaded or cleared
  double draw_ms = 0;      // passes drawn and finished
  double readback_ms = 0;  // textures read back
  double counts_ms = 0;    // CPU: flags counted, r0 / killed / depth assembled
};

struct RunOutput {
  RunResult result;
  std::optional<PixelTrace> trace;
  Diagnostics diagnostics;
  double milliseconds = 0;          // wall time of the run, program compiles included
  double compile_milliseconds = 0;  // GL engines: time spent compiling programs in this run
  int programs_compiled = 0;        // GL engines: cache misses in this run
  GlTimes gl_times;                 // GL engines: the run's wall time by kind of work
};

class Session {
 public:
  explicit Session(Backend backend);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  Backend backend() const { return m_backend; }
  // Runs one shader. nullopt and a one-line reason when the engine cannot run here (the GL
  // backend or an extension is missing, a stage cannot be emitted).
  [[nodiscard]] std::optional<RunOutput> Run(Engine engine, const RunRequest& request,
                                             std::string* reason);
  // "Mesa 22.3.6 llvmpipe (LLVM 15, 256 bits)": what rendered, for provenance; empty before
  // the first GL run.
  std::string RendererDescription() const;

  struct Impl;  // the GL state, defined where the GL engines are

 private:
  Backend m_backend;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace ps1x::engine
