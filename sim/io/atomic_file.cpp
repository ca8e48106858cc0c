#include "sim/io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include <unistd.h>

#include "sim/io/input_error.hpp"

namespace uavsec {
namespace {

std::mutex written_mutex;
std::vector<std::string>& Written() {
  static std::vector<std::string> written;
  return written;
}

// An output path that cannot be written is bad input (exit status 2).
[[noreturn]] void Fail(const std::string& what, const std::string& path, int err) {
  throw InputError("cannot write '" + path + "': " + what + ": " + std::strerror(err));
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& content) {
  if (path.empty()) throw InputError("cannot write '': empty output path");
  // Same directory as the target, so rename() stays on one file system.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) Fail("open", path, errno);
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const int write_err = errno;
  const bool flushed = written && std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const int flush_err = errno;
  if (std::fclose(f) != 0 || !written || !flushed) {
    const int err = !written ? write_err : flush_err;
    std::remove(tmp.c_str());
    Fail("write", path, err);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    Fail("rename", path, err);
  }
  const std::lock_guard<std::mutex> lock(written_mutex);
  Written().push_back(path);
}

std::vector<std::string> FilesWrittenSince(std::size_t from) {
  const std::lock_guard<std::mutex> lock(written_mutex);
  const std::vector<std::string>& w = Written();
  return from < w.size() ? std::vector<std::string>(w.begin() + static_cast<std::ptrdiff_t>(from), w.end())
                         : std::vector<std::string>{};
}

std::size_t FilesWrittenCount() {
  const std::lock_guard<std::mutex> lock(written_mutex);
  return Written().size();
}

}  // namespace uavsec
