// A full disk, a failing disk or a read-only folder for one folder only, for
// the fault tests (tests/tools/fault_test.sh; issue 17): LD_PRELOADed into
// uavsec (and so into the plotting tool it starts), it makes the C library's
// file calls fail for the files under UAVSEC_WRITE_FAULT_DIR (an absolute
// path) as the kernel would, and leaves every other file alone:
//   UAVSEC_WRITE_FAULT=enospc  write/fwrite fail with ENOSPC once
//                              UAVSEC_WRITE_FAULT_AFTER bytes (default 0)
//                              went to files there (a disk that fills up)
//   UAVSEC_WRITE_FAULT=eio     fsync/fdatasync fail with EIO (the writes
//                              seemed to work; the disk lost them)
//   UAVSEC_WRITE_FAULT=erofs   opening for writing, creating, renaming,
//                              linking or removing there fails with EROFS
// Why a preload rather than a small tmpfs or chmod: mounting needs
// privileges the suite should not, and root writes through chmod a-w.
// Built without sanitizers: it is loaded into Python too.
#include <dlfcn.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

enum class Fault { kNone, kEnospc, kEio, kErofs };

struct Config {
  Fault fault{Fault::kNone};
  std::string dir;  // with a trailing '/'
  long long after{0};
  long long written{0};
};

Config& Get() {
  static Config c = [] {
    Config k;
    const char* f = std::getenv("UAVSEC_WRITE_FAULT");
    const char* d = std::getenv("UAVSEC_WRITE_FAULT_DIR");
    const char* a = std::getenv("UAVSEC_WRITE_FAULT_AFTER");
    if (f == nullptr || d == nullptr || d[0] != '/') return k;
    if (std::strcmp(f, "enospc") == 0) k.fault = Fault::kEnospc;
    if (std::strcmp(f, "eio") == 0) k.fault = Fault::kEio;
    if (std::strcmp(f, "erofs") == 0) k.fault = Fault::kErofs;
    k.dir = d;
    if (k.dir.back() != '/') k.dir += '/';
    if (a != nullptr) k.after = std::atoll(a);
    return k;
  }();
  return c;
}

template <typename F>
F Next(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

bool Under(const std::string& path) {
  const std::string& dir = Get().dir;
  return path.compare(0, dir.size(), dir) == 0 || path + "/" == dir;
}

// A path as the process names it, made absolute (not resolved: the tests
// name their folders plainly).
bool PathUnder(const char* path) {
  if (Get().fault == Fault::kNone || path == nullptr) return false;
  if (path[0] == '/') return Under(path);
  char cwd[4096];
  if (::getcwd(cwd, sizeof cwd) == nullptr) return false;
  return Under(std::string(cwd) + "/" + path);
}

// The file an fd is open on ("/dir/#123 (deleted)" for an O_TMPFILE file).
bool FdUnder(int fd) {
  if (Get().fault == Fault::kNone || fd < 0) return false;
  char link[64], target[4096];
  std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = ::readlink(link, target, sizeof target - 1);
  if (n <= 0) return false;
  target[n] = '\0';
  return Under(target);
}

bool FailWrite(int fd, std::size_t n) {
  Config& c = Get();
  if (c.fault != Fault::kEnospc || !FdUnder(fd)) return false;
  if (c.written + static_cast<long long>(n) <= c.after) {
    c.written += static_cast<long long>(n);
    return false;
  }
  return true;
}

bool ReadOnly(const char* path) { return Get().fault == Fault::kErofs && PathUnder(path); }

// Sets errno to `err` when `fail`: the call then returns its error value.
bool Fails(bool fail, int err) {
  if (fail) errno = err;
  return fail;
}

bool Writes(int flags) { return (flags & (O_WRONLY | O_RDWR | O_CREAT | O_TRUNC | O_APPEND)) != 0; }

// An open for writing of a path under the folder (a path relative to
// another folder's fd is not followed: uavsec and the plotting tool name
// theirs from the working folder).
bool OpenFails(int dirfd, const char* path, int flags) {
  return Writes(flags) && (dirfd == AT_FDCWD || path[0] == '/') && ReadOnly(path);
}

}  // namespace

extern "C" {

ssize_t write(int fd, const void* buf, size_t n) {
  static auto real = Next<ssize_t (*)(int, const void*, size_t)>("write");
  return Fails(FailWrite(fd, n), ENOSPC) ? -1 : real(fd, buf, n);
}

size_t fwrite(const void* buf, size_t size, size_t count, FILE* f) {
  static auto real = Next<size_t (*)(const void*, size_t, size_t, FILE*)>("fwrite");
  return Fails(FailWrite(::fileno(f), size * count), ENOSPC) ? 0 : real(buf, size, count, f);
}

int fsync(int fd) {
  static auto real = Next<int (*)(int)>("fsync");
  return Fails(Get().fault == Fault::kEio && FdUnder(fd), EIO) ? -1 : real(fd);
}

int fdatasync(int fd) {
  static auto real = Next<int (*)(int)>("fdatasync");
  return Fails(Get().fault == Fault::kEio && FdUnder(fd), EIO) ? -1 : real(fd);
}

// open's and openat's optional mode argument: there only with O_CREAT or
// O_TMPFILE.
#define UAVSEC_MODE_ARGUMENT(flags)                                   \
  mode_t mode = 0;                                                    \
  if (((flags) & O_CREAT) != 0 || ((flags) & O_TMPFILE) == O_TMPFILE) { \
    va_list ap;                                                       \
    va_start(ap, flags);                                              \
    mode = static_cast<mode_t>(va_arg(ap, unsigned));                 \
    va_end(ap);                                                       \
  }

#define UAVSEC_OPEN(name)                                                       \
  int name(const char* path, int flags, ...) {                                  \
    UAVSEC_MODE_ARGUMENT(flags)                                                 \
    static auto real = Next<int (*)(const char*, int, ...)>(#name);             \
    return Fails(OpenFails(AT_FDCWD, path, flags), EROFS) ? -1 : real(path, flags, mode); \
  }
UAVSEC_OPEN(open)
UAVSEC_OPEN(open64)
#undef UAVSEC_OPEN

#define UAVSEC_OPENAT(name)                                                            \
  int name(int dirfd, const char* path, int flags, ...) {                              \
    UAVSEC_MODE_ARGUMENT(flags)                                                        \
    static auto real = Next<int (*)(int, const char*, int, ...)>(#name);               \
    return Fails(OpenFails(dirfd, path, flags), EROFS) ? -1 : real(dirfd, path, flags, mode); \
  }
UAVSEC_OPENAT(openat)
UAVSEC_OPENAT(openat64)
#undef UAVSEC_OPENAT
#undef UAVSEC_MODE_ARGUMENT

#define UAVSEC_FOPEN(name)                                                 \
  FILE* name(const char* path, const char* how) {                          \
    static auto real = Next<FILE* (*)(const char*, const char*)>(#name);   \
    return Fails(std::strpbrk(how, "wa+") != nullptr && ReadOnly(path), EROFS) ? nullptr : real(path, how); \
  }
UAVSEC_FOPEN(fopen)
UAVSEC_FOPEN(fopen64)
#undef UAVSEC_FOPEN

int mkdir(const char* path, mode_t mode) {
  static auto real = Next<int (*)(const char*, mode_t)>("mkdir");
  return Fails(ReadOnly(path), EROFS) ? -1 : real(path, mode);
}

int rename(const char* from, const char* to) {
  static auto real = Next<int (*)(const char*, const char*)>("rename");
  return Fails(ReadOnly(from) || ReadOnly(to), EROFS) ? -1 : real(from, to);
}

int linkat(int olddirfd, const char* from, int newdirfd, const char* to, int flags) {
  static auto real = Next<int (*)(int, const char*, int, const char*, int)>("linkat");
  return Fails((newdirfd == AT_FDCWD || to[0] == '/') && ReadOnly(to), EROFS) ? -1
                                                                              : real(olddirfd, from, newdirfd, to, flags);
}

int unlink(const char* path) {
  static auto real = Next<int (*)(const char*)>("unlink");
  return Fails(ReadOnly(path), EROFS) ? -1 : real(path);
}

int remove(const char* path) {
  static auto real = Next<int (*)(const char*)>("remove");
  return Fails(ReadOnly(path), EROFS) ? -1 : real(path);
}

}  // extern "C"
