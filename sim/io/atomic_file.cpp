#include "sim/io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

#include "sim/io/input_error.hpp"
#include "sim/io/output_error.hpp"

namespace uavsec {
namespace {

std::mutex written_mutex;
std::vector<std::string>& Written() {
  static std::vector<std::string> written;
  return written;
}

// A path that does not exist is bad input (exit status 2); a full disk, an
// I/O error or a folder the run may not write is the run's failure (1).
[[noreturn]] void Fail(const std::string& what, const std::string& path, int err) {
  ThrowCannotWrite(path, what, err);
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& content) {
  AtomicFileWriter w(path);
  w.Append(content);
  w.Commit();
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw InputError("cannot write '': empty output path");
  // Same directory as the target, so rename() stays on one file system.
  tmp_ = path_ + ".tmp." + std::to_string(::getpid());
  // An unnamed file (O_TMPFILE) while it is written: a run killed on the
  // way (a large trials.csv takes minutes) leaves nothing behind. It gets
  // its name only at Commit(). File systems without O_TMPFILE get the
  // named temporary.
  std::string dir = std::filesystem::path(path_).parent_path().string();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666 /* less the umask, as fopen */);
  if (fd >= 0) {
    f_ = ::fdopen(fd, "wb");
    if (f_ == nullptr) {
      const int err = errno;
      ::close(fd);
      Fail("open", path_, err);
    }
    unnamed_ = true;
    return;
  }
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (f_ == nullptr) Fail("open", path_, errno);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (f_ != nullptr) {
    std::fclose(f_);
    if (!unnamed_) std::remove(tmp_.c_str());
  }
}

void AtomicFileWriter::Append(std::string_view piece) {
  if (f_ == nullptr) throw std::logic_error("AtomicFileWriter::Append after Commit: " + path_);
  if (std::fwrite(piece.data(), 1, piece.size(), f_) != piece.size()) Fail("write", path_, errno);
}

void AtomicFileWriter::Commit() {
  if (f_ == nullptr) throw std::logic_error("AtomicFileWriter::Commit twice: " + path_);
  const bool flushed = std::fflush(f_) == 0 && ::fsync(::fileno(f_)) == 0;
  const int flush_err = errno;
  if (flushed && unnamed_) {
    // Named next to the target first (linkat cannot replace a file), then
    // renamed over it like the named temporary.
    const std::string self = "/proc/self/fd/" + std::to_string(::fileno(f_));
    if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, tmp_.c_str(), AT_SYMLINK_FOLLOW) != 0) {
      const int err = errno;
      std::fclose(f_);
      f_ = nullptr;
      Fail("link", path_, err);
    }
  }
  const bool closed = std::fclose(f_) == 0;
  const int close_err = errno;
  f_ = nullptr;
  if (!flushed || !closed) {
    std::remove(tmp_.c_str());
    Fail("write", path_, !flushed ? flush_err : close_err);
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp_.c_str());
    Fail("rename", path_, err);
  }
  const std::lock_guard<std::mutex> lock(written_mutex);
  Written().push_back(path_);
}

void RecordFileWritten(const std::string& path) {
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
