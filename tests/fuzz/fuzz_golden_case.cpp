// libFuzzer target: any bytes as a golden case.json -> LoadCase. A corrupt case is a one-line
// reason, never a crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>

#include "fuzz_util.h"
#include "golden/case.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ps1x;
  const std::string path = fuzz::WriteInput(data, size, "case.json");
  // LoadCase reads <root>/<name>/case.json: the scratch folder is <root>/<name>.
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::string reason;
  auto c = golden::LoadCase(dir.parent_path().string(), dir.filename().string(), &reason);
  if (!c && reason.empty()) std::abort();
  if (reason.find('\n') != std::string::npos) std::abort();
  return 0;
}
