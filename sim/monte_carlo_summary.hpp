#pragma once
/// @file
/// Monte Carlo statistics as the trials stream by (docs/outputs.md,
/// montecarlo.json): exact, and without memory that grows with the count.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/monte_carlo.hpp"

namespace uavsec {

/// Statistics per planner as the trials stream by (index order): counts,
/// sums and the worst trial in memory, the SEE and secrecy values in
/// SpilledSort for exact percentiles and the CDF. Memory does not grow with
/// the trial count (the sorts' buffers are fixed; runs go to a temporary file).
class MonteCarloSummary {
 public:
  /// `sort_buffer_values`: each sort's in-memory buffer (a test makes it small).
  MonteCarloSummary(std::vector<std::string> names, int num_slots, std::size_t sort_buffer_values = std::size_t{1} << 16);
  ~MonteCarloSummary();
  /// The next trial, in index order (its scores in the planners' order).
  void Add(const Trial& t);
  /// The statistics; the summary is finished (call once).
  std::vector<PlannerStatistics> Finish();

 private:
  struct Column;
  std::vector<std::string> names_;
  int num_slots_;
  std::vector<std::unique_ptr<Column>> columns_;
};

/// Statistics per planner over `trials` (all trials, sorted by index): a
/// MonteCarloSummary fed with them.
std::vector<PlannerStatistics> Summarize(const std::vector<std::string>& names, const std::vector<Trial>& trials,
                                         int num_slots);

/// The empirical CDF's step vertices that figures draw (plot_compare.py's
/// cdf_vertices): with n sorted values v, (v[0], 0) and (v[k-1], k/n) for
/// k = 1..n, or above kCdfPoints - 1 values only the levels j/(kCdfPoints-1)
/// at k = ceil(j n / (kCdfPoints - 1)). The positions k - 1 needed, ascending.
inline constexpr std::int64_t kCdfPoints = 1001;
std::vector<std::int64_t> CdfPositions(std::int64_t n);

}  // namespace uavsec
