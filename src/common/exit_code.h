// Exit codes of every ps1x command (the CLI convention in README).
#pragma once

namespace ps1x {
enum ExitCode : int {
  kExitOk = 0,           // success
  kExitCheckFailed = 1,  // the check failed: invalid shader, failed comparison, changed golden
  kExitUsage = 2,  // usage or input error: bad flags, missing/corrupt file, impossible parameter
};
}  // namespace ps1x
