// Pass-by-pass dumps (`--dump DIR`): for every stage, each register it wrote as an EXR
// of exact values plus an 8-bit PNG preview, a manifest.json (stage, asm line, registers,
// per-channel min/max, clip and saturate counts, time, preview mapping) and a labelled contact
// sheet of every stage. Shared by `ps1x run`, `ps1x render` (one folder per object) and golden.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "asm/program.h"
#include "profile/profile.h"
#include "reference/run_result.h"

namespace ps1x::engine {

struct DumpRequest {
  const Program* program = nullptr;
  const Profile* profile = nullptr;
  const RunResult* run = nullptr;
  nlohmann::json extra = nlohmann::json::object();  // merged into the manifest (shader, engine...)
};

// Writes into `dir` (created if missing; the caller decides whether an existing one may be
// written into). Every file is written atomically. Returns "" or a one-line reason; on success
// *manifest holds what manifest.json holds.
std::string WriteDump(const std::string& dir, const DumpRequest& request, nlohmann::json* manifest);

// JSON of clip/saturate counters: {"clipped": [r,g,b,a], "saturated": [...]}.
nlohmann::json CountsJson(const ChannelCounts& counts);

// "rgba", "rgb", "a"...
std::string MaskLetters(uint8_t mask);

}  // namespace ps1x::engine
