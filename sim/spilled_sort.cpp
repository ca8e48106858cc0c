#include "sim/spilled_sort.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace uavsec {
namespace {

// IEEE totalOrder as unsigned integers: positive values get the sign bit
// set, negative ones are inverted, so integer order is value order.
std::uint64_t Key(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  return (u >> 63) ? ~u : u | (std::uint64_t{1} << 63);
}

double Value(std::uint64_t k) {
  const std::uint64_t u = (k >> 63) ? k & ~(std::uint64_t{1} << 63) : ~k;
  double v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

std::string TempDir() {
  const char* t = std::getenv("TMPDIR");
  return t && *t ? t : "/tmp";
}

[[noreturn]] void Fail(const std::string& what, const std::string& where, int err) {
  throw std::runtime_error("temporary sort file in " + where + ": " + what + ": " + std::strerror(err));
}

// All n keys read from (write = false) or written to the file at value
// offset `offset_values`, across short transfers; a failure throws.
void Transfer(int fd, std::uint64_t* keys, std::size_t n, std::int64_t offset_values, bool write) {
  char* p = reinterpret_cast<char*>(keys);
  std::size_t left = n * sizeof(std::uint64_t);
  off_t at = static_cast<off_t>(offset_values) * static_cast<off_t>(sizeof(std::uint64_t));
  while (left > 0) {
    const ssize_t done = write ? ::pwrite(fd, p, left, at) : ::pread(fd, p, left, at);
    if (done < 0 && errno == EINTR) continue;
    if (done <= 0) Fail(write ? "write" : "read", TempDir(), done == 0 ? (write ? ENOSPC : EIO) : errno);
    p += done;
    at += done;
    left -= static_cast<std::size_t>(done);
  }
}

}  // namespace

SpilledSort::SpilledSort(std::size_t buffer_values) : capacity_(buffer_values) {
  if (capacity_ == 0) throw std::invalid_argument("SpilledSort: buffer_values must be >= 1");
}

SpilledSort::~SpilledSort() {
  if (fd_ >= 0) ::close(fd_);
}

SpilledSort::SpilledSort(SpilledSort&& o) noexcept
    : capacity_(o.capacity_),
      buffer_(std::move(o.buffer_)),
      runs_(std::move(o.runs_)),
      count_(o.count_),
      spilled_(o.spilled_),
      fd_(std::exchange(o.fd_, -1)),
      finished_(o.finished_) {}

SpilledSort& SpilledSort::operator=(SpilledSort&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    capacity_ = o.capacity_;
    buffer_ = std::move(o.buffer_);
    runs_ = std::move(o.runs_);
    count_ = o.count_;
    spilled_ = o.spilled_;
    fd_ = std::exchange(o.fd_, -1);
    finished_ = o.finished_;
  }
  return *this;
}

void SpilledSort::Add(double v) {
  if (finished_) throw std::logic_error("SpilledSort::Add after Sorted()");
  if (std::isnan(v)) throw std::invalid_argument("SpilledSort::Add: NaN has no place in the order");
  if (buffer_.capacity() < std::min<std::size_t>(capacity_, 1024)) buffer_.reserve(std::min<std::size_t>(capacity_, 1024));
  buffer_.push_back(Key(v));
  ++count_;
  if (buffer_.size() >= capacity_) WriteRun();
}

void SpilledSort::WriteRun() {
  if (fd_ < 0) {
    // Unnamed: unlinked at once, so nothing is left behind by a kill.
    std::string name = TempDir() + "/uavsec-sort-XXXXXX";
    fd_ = ::mkostemp(name.data(), O_CLOEXEC);  // not left open in the plotting tool uavsec starts
    if (fd_ < 0) Fail("create", TempDir(), errno);
    ::unlink(name.c_str());
  }
  std::sort(buffer_.begin(), buffer_.end());
  Transfer(fd_, buffer_.data(), buffer_.size(), spilled_, true);
  runs_.push_back({spilled_, static_cast<std::int64_t>(buffer_.size())});
  spilled_ += static_cast<std::int64_t>(buffer_.size());
  buffer_.clear();
}

struct SpilledSort::Reader::State {
  static constexpr std::size_t kBlock = 512;  // keys per run read at once (4 KiB)
  struct Source {
    std::int64_t next_offset;  // in the file, values
    std::int64_t left;         // not yet read from the file
    std::vector<std::uint64_t> block;
    std::size_t at{0};
  };
  int fd{-1};
  const std::vector<std::uint64_t>* memory{nullptr};  // the last, sorted buffer
  std::size_t memory_at{0};
  std::vector<Source> sources;
  using Head = std::pair<std::uint64_t, std::size_t>;  // key, source (sources.size(): memory)
  std::priority_queue<Head, std::vector<Head>, std::greater<Head>> heap;

  bool Refill(std::size_t i) {
    Source& s = sources[i];
    if (s.at < s.block.size()) return true;
    if (s.left == 0) return false;
    const std::size_t n = static_cast<std::size_t>(std::min<std::int64_t>(s.left, kBlock));
    s.block.resize(n);
    Transfer(fd, s.block.data(), n, s.next_offset, false);
    s.next_offset += static_cast<std::int64_t>(n);
    s.left -= static_cast<std::int64_t>(n);
    s.at = 0;
    return true;
  }
  void Push(std::size_t i) {
    if (i == sources.size()) {
      if (memory_at < memory->size()) heap.push({(*memory)[memory_at], i});
    } else if (Refill(i)) {
      heap.push({sources[i].block[sources[i].at], i});
    }
  }
};

SpilledSort::Reader::Reader(std::unique_ptr<State> s) : s_(std::move(s)) {}
SpilledSort::Reader::~Reader() = default;
SpilledSort::Reader::Reader(Reader&&) noexcept = default;

bool SpilledSort::Reader::Next(double* v) {
  State& s = *s_;
  if (s.sources.empty()) {  // nothing spilled: the buffer alone, no heap
    if (s.memory_at >= s.memory->size()) return false;
    *v = Value((*s.memory)[s.memory_at++]);
    return true;
  }
  if (s.heap.empty()) return false;
  const auto [key, i] = s.heap.top();
  s.heap.pop();
  *v = Value(key);
  if (i == s.sources.size()) {
    ++s.memory_at;
  } else {
    ++s.sources[i].at;
  }
  s.Push(i);
  return true;
}

SpilledSort::Reader SpilledSort::Sorted() {
  if (!finished_) {
    std::sort(buffer_.begin(), buffer_.end());
    finished_ = true;
  }
  auto s = std::make_unique<Reader::State>();
  s->fd = fd_;
  s->memory = &buffer_;
  for (const Run& r : runs_) s->sources.push_back({r.offset, r.count, {}, 0});
  if (!s->sources.empty()) {
    for (std::size_t i = 0; i <= s->sources.size(); ++i) s->Push(i);
  }
  return Reader(std::move(s));
}

}  // namespace uavsec
