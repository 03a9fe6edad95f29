// libFuzzer target: any bytes as a profile .json file -> LoadProfileFile. Every failure is a
// diagnostic, never a crash; a loaded profile has a name.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_util.h"
#include "profile/profile.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ps1x;
  const std::string path = fuzz::WriteInput(data, size, "profile.json");
  Diagnostics d;
  std::optional<Profile> p = LoadProfileFile(path, &d);
  if (!p && d.empty()) std::abort();
  if (p && p->name.empty()) std::abort();
  return 0;
}
