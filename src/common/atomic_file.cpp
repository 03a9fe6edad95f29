#include "common/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <mutex>

namespace ps1x {

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Temporary paths removed on SIGINT, SIGTERM and SIGXFSZ. The handler may only call
// async-signal-safe functions, so the paths live in fixed buffers, not in std::strings.

constexpr int kMaxTemps = 64;
struct TempSlot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 a file, 3 a folder
  char path[PATH_MAX];
};
TempSlot g_temps[kMaxTemps];

// Removes a folder's files and sub-folders (a dump is at most two levels deep). Best effort from a
// signal handler: openat/unlinkat are async-signal-safe; readdir on a fresh fdopendir is in
// practice (no lock is shared with the interrupted code).
void RemoveTreeSignalSafe(int parent_fd, const char* name, int depth) {
  if (unlinkat(parent_fd, name, 0) == 0 || depth > 4) return;
  int fd = openat(parent_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW);
  if (fd < 0) return;
  DIR* d = fdopendir(fd);
  if (d) {
    while (dirent* e = readdir(d)) {
      if (std::strcmp(e->d_name, ".") == 0 || std::strcmp(e->d_name, "..") == 0) continue;
      RemoveTreeSignalSafe(fd, e->d_name, depth + 1);
    }
    closedir(d);
  } else {
    close(fd);
  }
  unlinkat(parent_fd, name, AT_REMOVEDIR);
}

extern "C" void RemoveTempsAndDie(int sig) {
  for (TempSlot& s : g_temps) {
    int st = s.state.load();
    if (st == 2) unlink(s.path);
    if (st == 3) RemoveTreeSignalSafe(AT_FDCWD, s.path, 0);
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

void InstallHandlersOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : {SIGINT, SIGTERM, SIGXFSZ}) {
      struct sigaction old {};
      sigaction(sig, nullptr, &old);
      // An ignored signal stays ignored: `trap '' XFSZ` asks for EFBIG from write() instead.
      if (old.sa_handler == SIG_IGN) continue;
      struct sigaction sa {};
      sa.sa_handler = RemoveTempsAndDie;
      sigemptyset(&sa.sa_mask);
      sigaction(sig, &sa, nullptr);
    }
  });
}

int RegisterTemp(const std::string& path, bool directory) {
  InstallHandlersOnce();
  std::string abs = fs::absolute(path).string();
  if (abs.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kMaxTemps; ++i) {
    int expected = 0;
    if (g_temps[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_temps[i].path, abs.c_str(), abs.size() + 1);
      g_temps[i].state.store(directory ? 3 : 2);
      return i;
    }
  }
  return -1;  // more than kMaxTemps at once: still removed on every normal path
}

void UnregisterTemp(const std::string& path) {
  std::string abs = fs::absolute(path).string();
  for (TempSlot& s : g_temps) {
    int st = s.state.load();
    if ((st == 2 || st == 3) && abs == s.path) {
      s.state.store(0);
      return;
    }
  }
}

void RemoveTemp(const std::string& path) {
  std::error_code ec;
  fs::remove_all(path, ec);
  UnregisterTemp(path);
}

// A path unique to this process: "dir/.name.tmp12345_0.ext", keeping the extension so that
// extension-driven writers (OpenImageIO) pick the format of `named_as`.
std::string TempPath(const fs::path& dir, const fs::path& named_as) {
  static std::atomic<int> counter{0};
  std::string name =
      fmt::format(".{}.tmp{}_{}{}", named_as.stem().string(), static_cast<long>(getpid()),
                  counter++, named_as.extension().string());
  return (dir / name).string();
}

std::string Errno(int err) {
  return OpenErrorText(err);
}

// What an output path turns out to be once symbolic links are followed.
struct Target {
  std::string path;  // the file to write (a link's final target)
  bool exists = false;
  bool write_through = false;
  mode_t mode = 0;
};

// Follows symbolic links (at most 40, as the kernel does) to the file they name, which may not
// exist yet; a loop or an unusable node is a reason.
std::string Resolve(const std::string& path, Target* t) {
  std::string p = path;
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (lstat(p.c_str(), &st) != 0) {
      if (errno != ENOENT) return fmt::format("cannot write '{}': {}", path, Errno(errno));
      t->path = p;
      return {};
    }
    if (S_ISLNK(st.st_mode)) {
      if (hops >= 40) return fmt::format("cannot write '{}': symbolic link loop", path);
      std::string link(PATH_MAX, '\0');
      ssize_t n = readlink(p.c_str(), link.data(), link.size());
      if (n < 0) return fmt::format("cannot write '{}': {}", path, Errno(errno));
      link.resize(static_cast<size_t>(n));
      fs::path next(link);
      p = next.is_absolute() ? link : (fs::path(p).parent_path() / next).string();
      continue;
    }
    t->path = p;
    t->exists = true;
    t->mode = st.st_mode & 07777;
    if (S_ISREG(st.st_mode)) return {};
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
      t->write_through = true;
      return {};
    }
    if (S_ISDIR(st.st_mode)) return fmt::format("cannot write '{}': is a directory", path);
    return fmt::format("cannot write '{}': not a regular file, device or pipe", path);
  }
}

// Copies the finished temporary file into a device or FIFO, checking every write.
std::string CopyInto(const std::string& temp, const std::string& target, const std::string& shown) {
  int in = open(temp.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) return fmt::format("cannot write '{}': {}", shown, Errno(errno));
  int out = open(target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
  if (out < 0) {
    int e = errno;
    close(in);
    return fmt::format("cannot write '{}': {}", shown, Errno(e));
  }
  std::string why;
  char buf[1 << 16];
  for (;;) {
    ssize_t n = read(in, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n < 0) why = fmt::format("cannot write '{}': {}", shown, Errno(errno));
      break;
    }
    for (ssize_t off = 0; off < n && why.empty();) {
      ssize_t w = write(out, buf + off, static_cast<size_t>(n - off));
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) why = fmt::format("cannot write '{}': {}", shown, Errno(w < 0 ? errno : ENOSPC));
      off += w > 0 ? w : 0;
    }
    if (!why.empty()) break;
  }
  close(in);
  if (close(out) != 0 && why.empty())
    why = fmt::format("cannot write '{}': {}", shown, Errno(errno));
  return why;
}

// The folders above a claimed output folder are made as `mkdir -p` would (they are not outputs
// of the run and stay when it fails). "" or why not.
std::string MakeParents(const std::string& path) {
  std::error_code ec;
  const fs::path parent = fs::path(path).lexically_normal().parent_path();
  if (parent.empty() || fs::is_directory(parent, ec)) return {};
  if (!fs::create_directories(parent, ec) && ec)
    return fmt::format("cannot create '{}': {}", parent.string(), ec.message());
  return {};
}

}  // namespace

std::string OpenErrorText(int err) {
  switch (err) {
    case ENOENT: return "no such file";
    case ELOOP: return "symbolic link loop";
    case EACCES: return "permission denied";
    case ENOTDIR: return "a component of the path is not a folder";
    case EISDIR: return "is a directory";
    case ENOSPC: return "no space left on the device";
    case EFBIG: return "file too large (the file-size limit, ulimit -f, was reached)";
    case EDQUOT: return "disk quota exceeded";
    case EROFS: return "read-only file system";
    default: return std::strerror(err);
  }
}

// ---------------------------------------------------------------------------------------------

OutputBatch::~OutputBatch() {
  for (const Pending& p : pending_) {
    RemoveTemp(p.temp);
    if (p.directory) {
      std::error_code ec;
      fs::remove(p.target, ec);  // the empty claim
      UnregisterTemp(p.target);
    }
  }
}

std::string OutputBatch::Add(const std::string& path, const WriteFn& write) {
  Target t;
  if (std::string why = Resolve(path, &t); !why.empty()) return why;
  // A device's folder (/dev) is no place for a temporary file: use the system's.
  fs::path dir = t.write_through ? fs::temp_directory_path() : fs::path(t.path).parent_path();
  Pending p{TempPath(dir, path), t.path, t.write_through, false};
  RegisterTemp(p.temp, false);
  std::string why = write(p.temp);
  if (why.empty() && t.exists && !t.write_through && chmod(p.temp.c_str(), t.mode) != 0)
    why = fmt::format("cannot write '{}': {}", path, Errno(errno));
  if (why.empty() && t.write_through) {
    why = CopyInto(p.temp, t.path, path);
    RemoveTemp(p.temp);
    return why;
  }
  if (!why.empty()) {
    RemoveTemp(p.temp);
    return why;
  }
  pending_.push_back(std::move(p));
  return {};
}

std::string OutputBatch::AddDirectory(const std::string& dir, bool reuse, std::string* write_into) {
  std::error_code ec;
  if (reuse && fs::is_directory(dir, ec)) {
    *write_into = dir;
    return {};
  }
  if (std::string why = MakeParents(dir); !why.empty()) return why;
  // mkdir is atomic: of concurrent runs exactly one creates the name.
  if (mkdir(dir.c_str(), 0777) != 0) {
    if (errno == EEXIST)
      return fmt::format("'{}' already exists (use --force to write into it)", dir);
    return fmt::format("cannot create '{}': {}", dir, Errno(errno));
  }
  RegisterTemp(dir, true);
  fs::path claim = fs::path(dir).lexically_normal();
  if (claim.filename().empty()) claim = claim.parent_path();
  Pending p{TempPath(claim.parent_path(), claim.filename()), dir, false, true};
  if (mkdir(p.temp.c_str(), 0777) != 0) {
    int e = errno;
    fs::remove(dir, ec);
    UnregisterTemp(dir);
    return fmt::format("cannot create '{}': {}", dir, Errno(e));
  }
  RegisterTemp(p.temp, true);
  *write_into = p.temp;
  pending_.push_back(std::move(p));
  return {};
}

std::string OutputBatch::Commit() {
  std::string why;
  for (const Pending& p : pending_) {
    // rename(2) replaces a regular file, and an empty folder (the claim) by a folder, atomically.
    if (why.empty() && rename(p.temp.c_str(), p.target.c_str()) != 0)
      why = fmt::format("cannot write '{}': {}", p.target, Errno(errno));
    if (!why.empty()) RemoveTemp(p.temp);
    std::error_code ec;
    if (!why.empty() && p.directory) fs::remove(p.target, ec);
    UnregisterTemp(p.temp);
    if (p.directory) UnregisterTemp(p.target);
  }
  pending_.clear();
  return why;
}

std::string WriteAtomicWith(const std::string& path, const WriteFn& write) {
  OutputBatch batch;
  if (std::string why = batch.Add(path, write); !why.empty()) return why;
  return batch.Commit();
}

std::string WriteBytes(const std::string& path, const void* data, size_t size) {
  int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) return Errno(errno);
  const char* p = static_cast<const char*>(data);
  std::string why;
  for (size_t off = 0; off < size;) {
    ssize_t w = write(fd, p + off, size - off);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      why = Errno(w < 0 ? errno : ENOSPC);
      break;
    }
    off += static_cast<size_t>(w);
  }
  if (close(fd) != 0 && why.empty()) why = Errno(errno);
  return why;
}

std::string WriteFileAtomic(const std::string& path, const std::string& contents) {
  return WriteAtomicWith(path, [&](const std::string& tmp) -> std::string {
    std::string why = WriteBytes(tmp, contents.data(), contents.size());
    return why.empty() ? why : fmt::format("cannot write '{}': {}", path, why);
  });
}

bool ReadFileLimited(const std::string& path, size_t max_bytes, std::string* contents,
                     std::string* reason) {
  int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    *reason = fmt::format("cannot read '{}': {}", path, Errno(errno));
    return false;
  }
  struct stat st {};
  if (fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    close(fd);
    *reason = fmt::format("cannot read '{}': is a directory", path);
    return false;
  }
  // O_NONBLOCK only kept open() of a FIFO without a writer from hanging; reads may block.
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  if (S_ISREG(st.st_mode) && static_cast<unsigned long long>(st.st_size) > max_bytes) {
    close(fd);
    *reason = fmt::format("cannot read '{}': {} bytes is larger than the limit of {} bytes", path,
                          static_cast<long long>(st.st_size), max_bytes);
    return false;
  }
  contents->clear();
  char buf[1 << 16];
  for (;;) {
    // Never more than max_bytes + 1: enough to tell "too large" for a pipe or a device.
    size_t want = std::min(sizeof buf, max_bytes + 1 - contents->size());
    ssize_t n = read(fd, buf, want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      *reason = fmt::format("cannot read '{}': {}", path, Errno(errno));
      close(fd);
      return false;
    }
    if (n == 0) break;
    contents->append(buf, static_cast<size_t>(n));
    if (contents->size() > max_bytes) {
      close(fd);
      *reason = fmt::format("cannot read '{}': larger than the limit of {} bytes", path, max_bytes);
      contents->clear();
      return false;
    }
  }
  close(fd);
  return true;
}

std::string CheckRegularInput(const std::string& path, size_t max_bytes) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return fmt::format("cannot read '{}': {}", path, Errno(errno));
  if (S_ISDIR(st.st_mode)) return fmt::format("cannot read '{}': is a directory", path);
  if (!S_ISREG(st.st_mode))
    return fmt::format("cannot read '{}': not a regular file (images are read from files)", path);
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    return fmt::format("cannot read '{}': {} bytes is larger than the limit of {} bytes", path,
                       static_cast<long long>(st.st_size), max_bytes);
  if (access(path.c_str(), R_OK) != 0)
    return fmt::format("cannot read '{}': {}", path, Errno(errno));
  return {};
}

}  // namespace ps1x
