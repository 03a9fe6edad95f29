// Which engine runs a shader and which GL backend the GL engines draw on: one enum each, for
// every module (the GL contexts, the engine session, `ps1x run`, golden cases, scenes,
// benchmarks), with one name table.
#pragma once

#include <optional>
#include <string_view>

namespace ps1x {

enum class Engine {
  kReference,  // the CPU interpreter (src/reference), the oracle
  kMultipass,  // one quantizing GL pass per live stage
  kFused,      // the whole shader in one GL pass
};

enum class Backend {
  kOsMesa,  // offscreen Mesa (llvmpipe), no display and no GPU: the default
  kEgl,     // EGL: a GPU through EGL_EXT_platform_device, or surfaceless Mesa
};

std::string_view EngineName(Engine e);  // "reference", "multipass", "fused"
std::optional<Engine> ParseEngine(std::string_view name);
std::string_view BackendName(Backend b);  // "osmesa", "egl"
std::optional<Backend> ParseBackend(std::string_view name);

}  // namespace ps1x
