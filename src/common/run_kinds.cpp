#include "common/run_kinds.h"

namespace ps1x {

namespace {
struct EngineRow {
  Engine engine;
  std::string_view name;
};
constexpr EngineRow kEngines[] = {
    {Engine::kReference, "reference"},
    {Engine::kMultipass, "multipass"},
    {Engine::kFused, "fused"},
};
struct BackendRow {
  Backend backend;
  std::string_view name;
};
constexpr BackendRow kBackends[] = {
    {Backend::kOsMesa, "osmesa"},
    {Backend::kEgl, "egl"},
};
}  // namespace

std::string_view EngineName(Engine e) {
  for (const auto& row : kEngines)
    if (row.engine == e) return row.name;
  return "?";
}

std::optional<Engine> ParseEngine(std::string_view name) {
  for (const auto& row : kEngines)
    if (row.name == name) return row.engine;
  return std::nullopt;
}

std::string_view BackendName(Backend b) {
  for (const auto& row : kBackends)
    if (row.backend == b) return row.name;
  return "?";
}

std::optional<Backend> ParseBackend(std::string_view name) {
  for (const auto& row : kBackends)
    if (row.name == name) return row.backend;
  return std::nullopt;
}

}  // namespace ps1x
