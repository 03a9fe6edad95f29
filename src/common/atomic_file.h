// Outputs are written atomically (docs/design.md decision 7): into a temporary file beside the
// target, then renamed over it, so a reader never sees a half-written file and a failure leaves
// the old file as it was. What the target is decides how it is written:
//   - a regular file (or a new name): temporary file, then rename; an existing file keeps its mode;
//   - a symbolic link: the file it points to is written that way (the link stays a link);
//   - a character device or FIFO (/dev/null, a named pipe): the finished bytes are written through
//     to it, never replacing the node;
//   - a directory, block device or socket: refused with a one-line reason.
// Temporary files and folders are removed when the process gets SIGINT, SIGTERM or SIGXFSZ.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace ps1x {

// Writes the temporary file `temp_path`; returns "" or a one-line reason.
using WriteFn = std::function<std::string(const std::string& temp_path)>;

// Writes `contents` to `path` atomically. Returns an empty string on success, else a one-line
// reason.
std::string WriteFileAtomic(const std::string& path, const std::string& contents);

// Runs `write(temp_path)`; on success moves the result to `path` as described above, on failure
// removes it. Returns the reason (empty on success).
std::string WriteAtomicWith(const std::string& path, const WriteFn& write);

// Writes `size` bytes to the file `path` (created or truncated), checking every write and the
// close: a full disk or a file-size limit is a reason, never a short file reported as written.
std::string WriteBytes(const std::string& path, const void* data, size_t size);

// Outputs of one run that appear all together or not at all: Add writes each into its temporary
// file, AddDirectory claims a folder, Commit moves everything into place. Whatever was not
// committed (an error, an early return) is removed by the destructor.
class OutputBatch {
 public:
  OutputBatch() = default;
  OutputBatch(const OutputBatch&) = delete;
  OutputBatch& operator=(const OutputBatch&) = delete;
  ~OutputBatch();

  // Writes what will become `path` now (`write` gets the temporary path). "" or a reason.
  std::string Add(const std::string& path, const WriteFn& write);

  // A folder for many outputs. Without `reuse`, `dir` must not exist: it is created at once (of
  // several runs racing for one name, exactly one wins; the others get "already exists"), filled
  // under a temporary name, and swapped in by Commit. With `reuse`, an existing folder is written
  // into directly. *write_into receives the folder to write into. "" or a reason.
  std::string AddDirectory(const std::string& dir, bool reuse, std::string* write_into);

  // Moves every output into place. "" or a reason (outputs already moved stay).
  std::string Commit();

 private:
  struct Pending {
    std::string temp, target;
    bool write_through = false;  // device or FIFO: copy the bytes into it
    bool directory = false;      // a claimed folder: rename temp onto the empty claim
  };
  std::vector<Pending> pending_;
};

// Reads a whole file, device or pipe, never more than max_bytes + 1 bytes; returns false with a
// one-line reason if missing, unreadable, a directory or larger than max_bytes.
bool ReadFileLimited(const std::string& path, size_t max_bytes, std::string* contents,
                     std::string* reason);

// Checks that `path` names something an image reader may open: an existing regular file (or a
// link to one) of at most max_bytes. "" or a one-line reason.
std::string CheckRegularInput(const std::string& path, size_t max_bytes);

// The reason an input cannot be opened, from errno after a failed open/stat: "no such file",
// "symbolic link loop", "permission denied", ...
std::string OpenErrorText(int err);

}  // namespace ps1x
