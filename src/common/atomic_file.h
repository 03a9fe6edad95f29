// Outputs are written atomically (design.md decision 7): into a temporary file beside the target,
// then renamed over it, so a reader never sees a half-written file and a failure leaves no file.
#pragma once

#include <functional>
#include <string>

namespace ps1x {

// A path in the same directory as `target`, unique to this process, ending like `target` so that
// extension-driven writers (OpenImageIO) pick the same format: "dir/.name.tmp12345.png".
std::string TempPathFor(const std::string& target);

// Writes `contents` to `path` atomically. Returns an empty string on success, else a one-line
// reason.
std::string WriteFileAtomic(const std::string& path, const std::string& contents);

// Runs `write(temp_path)`, which returns an empty string on success or a reason; on success renames
// temp_path to `path`, on failure removes it. Returns the reason (empty on success).
std::string WriteAtomicWith(const std::string& path,
                            const std::function<std::string(const std::string& temp_path)>& write);

// Reads a whole file; returns false with a reason if missing, unreadable or larger than max_bytes.
bool ReadFileLimited(const std::string& path, size_t max_bytes, std::string* contents,
                     std::string* reason);

}  // namespace ps1x
