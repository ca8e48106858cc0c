#pragma once
/// @file
/// Exact order statistics of more values than memory should hold: an
/// external merge sort. Values are collected in a fixed-size buffer; a full
/// buffer is sorted and written as one run to an unnamed temporary file
/// ($TMPDIR, else /tmp); reading back merges the runs and the last buffer.
/// Memory is the buffer plus one small read buffer per run, whatever the
/// count (Monte Carlo percentiles and the CDF at 10^7 - 10^8 trials, issue
/// 15). The order is total (IEEE totalOrder: -0 before +0), so the sorted
/// sequence, and everything computed from it in order, is the same bit for
/// bit whatever order the values came in.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace uavsec {

class SpilledSort {
 public:
  /// `buffer_values`: values held in memory before a run is written (>= 1).
  explicit SpilledSort(std::size_t buffer_values = std::size_t{1} << 16);
  ~SpilledSort();
  SpilledSort(SpilledSort&&) noexcept;
  SpilledSort& operator=(SpilledSort&&) noexcept;

  /// Adds `v` (not NaN: std::invalid_argument).
  /// @throws std::runtime_error naming the temporary file if a run cannot be written.
  void Add(double v);
  std::int64_t size() const { return count_; }
  /// Runs written so far (a test's way to see that values were spilled).
  std::size_t runs() const { return runs_.size(); }

  /// Reads the values back in ascending order. Finishes the collection:
  /// Add() after Sorted() throws std::logic_error; Sorted() may be called
  /// again (each reader starts at the smallest value).
  class Reader {
   public:
    /// The next value into *v; false at the end.
    bool Next(double* v);
    ~Reader();
    Reader(Reader&&) noexcept;

   private:
    friend class SpilledSort;
    struct State;
    explicit Reader(std::unique_ptr<State> s);
    std::unique_ptr<State> s_;
  };
  Reader Sorted();

 private:
  struct Run {
    std::int64_t offset;  // in values
    std::int64_t count;
  };
  void WriteRun();

  std::size_t capacity_;
  std::vector<std::uint64_t> buffer_;  // totalOrder keys
  std::vector<Run> runs_;
  std::int64_t count_{0};
  std::int64_t spilled_{0};
  int fd_{-1};
  bool finished_{false};
};

}  // namespace uavsec
