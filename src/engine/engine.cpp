#include "engine/engine.h"

#include <chrono>

namespace ps1x::engine {

namespace {
struct EngineRow {
  EngineKind kind;
  std::string_view name;
};
constexpr EngineRow kEngines[] = {
    {EngineKind::kReference, "reference"},  // CPU oracle (src/reference)
    {EngineKind::kMultipass, "multipass"},  // one quantizing GL pass per stage
    {EngineKind::kFused, "fused"},          // the whole shader in one GL pass
};
struct BackendRow {
  BackendKind kind;
  std::string_view name;
};
constexpr BackendRow kBackends[] = {
    {BackendKind::kOsMesa, "osmesa"},  // offscreen Mesa, no display, no GPU
    {BackendKind::kEgl, "egl"},        // a GPU through EGL, or surfaceless Mesa
};
}  // namespace

std::string_view EngineName(EngineKind e) {
  for (const auto& row : kEngines)
    if (row.kind == e) return row.name;
  return "?";
}
std::optional<EngineKind> ParseEngine(std::string_view name) {
  for (const auto& row : kEngines)
    if (row.name == name) return row.kind;
  return std::nullopt;
}
std::string_view BackendName(BackendKind b) {
  for (const auto& row : kBackends)
    if (row.kind == b) return row.name;
  return "?";
}
std::optional<BackendKind> ParseBackend(std::string_view name) {
  for (const auto& row : kBackends)
    if (row.name == name) return row.kind;
  return std::nullopt;
}

}  // namespace ps1x::engine
