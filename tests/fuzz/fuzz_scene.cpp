// libFuzzer target: any bytes -> ParseScene (the strict scene JSON reader). Deep nesting, huge
// numbers, wrong types and unknown keys get diagnostics with a key path, never a crash; a scene
// that parses has at least one object and one light, and every diagnostic is one line.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ps1x;
  std::string text(reinterpret_cast<const char*>(data), size);
  Diagnostics d;
  std::optional<scene::Scene> s = scene::ParseScene(text, "fuzz.json", &d);
  if (s && (s->objects.empty() || s->lights.empty())) std::abort();
  if (!s && d.empty()) std::abort();
  for (const Diagnostic& x : d)
    if (FormatDiagnostic(x).find('\n') != std::string::npos) std::abort();
  return 0;
}
