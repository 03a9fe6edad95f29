#include "common/atomic_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace ps1x {

namespace fs = std::filesystem;

std::string TempPathFor(const std::string& target) {
  fs::path p(target);
  static int counter = 0;
  std::string name = fmt::format(".{}.tmp{}_{}{}", p.stem().string(), static_cast<long>(getpid()),
                                 counter++, p.extension().string());
  return (p.parent_path() / name).string();
}

std::string WriteAtomicWith(const std::string& path,
                            const std::function<std::string(const std::string&)>& write) {
  std::string tmp = TempPathFor(path);
  std::string why = write(tmp);
  if (!why.empty()) {
    std::error_code ec;
    fs::remove(tmp, ec);
    return why;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return fmt::format("cannot write '{}': {}", path, ec.message());
  }
  return {};
}

std::string WriteFileAtomic(const std::string& path, const std::string& contents) {
  return WriteAtomicWith(path, [&](const std::string& tmp) -> std::string {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return fmt::format("cannot write '{}': {}", path, std::strerror(errno));
    f.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    f.close();
    if (!f) return fmt::format("cannot write '{}': write failed", path);
    return {};
  });
}

bool ReadFileLimited(const std::string& path, size_t max_bytes, std::string* contents,
                     std::string* reason) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    *reason = fmt::format("cannot read '{}': no such file", path);
    return false;
  }
  if (fs::is_directory(path, ec)) {
    *reason = fmt::format("cannot read '{}': is a directory", path);
    return false;
  }
  auto size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) {
    *reason = fmt::format("cannot read '{}': {} bytes is larger than the limit of {} bytes", path,
                          size, max_bytes);
    return false;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    *reason = fmt::format("cannot read '{}': {}", path, std::strerror(errno));
    return false;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  *contents = ss.str();
  if (contents->size() > max_bytes) {
    *reason = fmt::format("cannot read '{}': larger than the limit of {} bytes", path, max_bytes);
    return false;
  }
  return true;
}

}  // namespace ps1x
