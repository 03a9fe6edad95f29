// The GL engines of a Session: multipass (one quantizing pass per live stage, every
// stage's registers and counters read back) and fused (the whole shader in one pass). Both
// take their inputs converted once on the CPU with the reference's own functions
// (docs/arithmetic.md "Inputs") and return the RunResult the reference returns, bit for bit.
//
// What fused cannot report: per-stage images and per-stage counters. Its RunResult has no
// stages; r0, killed, depth and the totals are exact (each pixel counts how many stages clipped
// or saturated each channel, summed on the CPU).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "engine/engine.h"

namespace ps1x::engine {

// The memory a run of `engine` at width x height needs, estimated before anything is
// allocated: the caller's `input_planes` full-frame planes (16 bytes a pixel each), the
// engine's frame-sized buffers and, for the GL engines, its RGBA32F textures (llvmpipe keeps
// them in host memory), above kEstimatedBaseBytes for the process itself. An upper bound, for
// refusing a size the machine cannot hold.
inline constexpr uint64_t kEstimatedBaseBytes = uint64_t{160} << 20;
uint64_t EstimatedRunBytes(Engine engine, const RunRequest& request, int input_planes);
// What this machine can give a process now (MemAvailable of /proc/meminfo); 0 when unknown.
uint64_t AvailableBytes();

class GlEngines {
 public:
  explicit GlEngines(Backend backend);
  ~GlEngines();
  GlEngines(const GlEngines&) = delete;
  GlEngines& operator=(const GlEngines&) = delete;

  // The context is created on the first call (the session's backend); nullopt and a reason
  // naming what is missing when it cannot be.
  [[nodiscard]] std::optional<RunOutput> Run(Engine engine, const ExecutionPlan& plan,
                                             std::string* reason);
  // GL_RENDERER and GL_VERSION; empty before the first run.
  std::string RendererDescription() const;

  struct State;

 private:
  Backend m_backend;
  std::unique_ptr<State> m_state;
};

}  // namespace ps1x::engine
