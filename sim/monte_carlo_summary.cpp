#include "sim/monte_carlo_summary.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "sim/spilled_sort.hpp"

namespace uavsec {

namespace {

// Type 7 percentile (numpy's default: linear between order statistics) at
// positions lo and lo + 1 of n sorted values.
struct PercentileAt {
  double p;
  std::int64_t lo, hi;
  double frac;
  double v_lo{0.0}, v_hi{0.0};
  PercentileAt(double p_, std::int64_t n) : p(p_) {
    const double h = (static_cast<double>(n) - 1.0) * p;
    lo = static_cast<std::int64_t>(std::floor(h));
    hi = std::min(lo + 1, n - 1);
    frac = h - static_cast<double>(lo);
  }
  void See(std::int64_t i, double v) {
    if (i == lo) v_lo = v;
    if (i == hi) v_hi = v;
  }
  double Value() const { return v_lo + frac * (v_hi - v_lo); }
};

}  // namespace

std::vector<std::int64_t> CdfPositions(std::int64_t n) {
  std::vector<std::int64_t> out;
  if (n <= 0) return out;
  if (n + 1 <= kCdfPoints) {
    for (std::int64_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  const std::int64_t m = kCdfPoints - 1;
  // k = ceil(j n / m) without overflow for any n a run can have (n < 2^53 / m).
  for (std::int64_t j = 1; j <= m; ++j) out.push_back((j * n + m - 1) / m - 1);
  return out;
}

struct MonteCarloSummary::Column {
  explicit Column(std::size_t buffer) : see(buffer), secrecy(buffer) {}
  PlannerStatistics s;
  double sum{0.0};
  std::int64_t outage_slots{0}, outage_missions{0};
  SpilledSort see, secrecy;
};

MonteCarloSummary::MonteCarloSummary(std::vector<std::string> names, int num_slots, std::size_t sort_buffer_values)
    : names_(std::move(names)), num_slots_(num_slots) {
  for (const std::string& n : names_) {
    columns_.push_back(std::make_unique<Column>(sort_buffer_values));
    columns_.back()->s.name = n;
  }
}

MonteCarloSummary::~MonteCarloSummary() = default;

void MonteCarloSummary::Add(const Trial& t) {
  if (t.scores.size() != columns_.size()) {
    throw std::logic_error("MonteCarloSummary::Add: trial " + std::to_string(t.index) + " has " +
                           std::to_string(t.scores.size()) + " scores for " + std::to_string(columns_.size()) +
                           " planners");
  }
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    Column& c = *columns_[k];
    const TrialScore& x = t.scores[k];
    if (!x.ok) {
      ++c.s.failed_trials;
      continue;
    }
    if (std::isnan(x.see_bit_per_hz_per_j) || std::isnan(x.secrecy_bit_per_hz)) {
      throw std::runtime_error("Monte Carlo: trial " + std::to_string(t.index) + " of planner '" + c.s.name +
                               "' scored NaN (a completed trial must have numbers)");
    }
    ++c.s.trials;
    c.see.Add(x.see_bit_per_hz_per_j);
    c.secrecy.Add(x.secrecy_bit_per_hz);
    c.sum += x.see_bit_per_hz_per_j;  // index order: the same sum for any run
    c.outage_slots += x.outage_slots;
    if (x.secrecy_bit_per_hz == 0.0) ++c.outage_missions;
    if (c.s.worst_trial < 0 || x.see_bit_per_hz_per_j < c.s.worst_see) {
      c.s.worst_trial = t.index;
      c.s.worst_see = x.see_bit_per_hz_per_j;
      c.s.worst_eve_m = t.eve_m;
    }
  }
}

std::vector<PlannerStatistics> MonteCarloSummary::Finish() {
  std::vector<PlannerStatistics> out;
  for (const std::unique_ptr<Column>& col : columns_) {
    Column& c = *col;
    PlannerStatistics s = c.s;
    if (s.trials == 0) {
      // Nothing to summarize: NaN (null in the JSON), never a fake 0.
      const double nan = std::nan("");
      s.mean_see = s.ci95_low_see = s.ci95_high_see = s.sd_see = nan;
      s.p5_see = s.p50_see = s.p95_see = s.p5_secrecy = s.p50_secrecy = s.p95_secrecy = nan;
      s.outage_slot_probability = s.outage_mission_probability = s.worst_see = nan;
      out.push_back(std::move(s));
      continue;
    }
    const std::int64_t count = s.trials;
    const double n = static_cast<double>(count);
    s.mean_see = c.sum / n;
    // One pass over the sorted SEEs: the spread about the mean (summed in
    // sorted order, which is the same for any run), the percentiles and the
    // CDF's vertices.
    PercentileAt p5(0.05, count), p50(0.50, count), p95(0.95, count);
    const std::vector<std::int64_t> cdf = CdfPositions(count);
    std::size_t next_cdf = 0;
    double ss = 0.0, v = 0.0, first = 0.0;
    SpilledSort::Reader see = c.see.Sorted();
    for (std::int64_t i = 0; see.Next(&v); ++i) {
      if (i == 0) first = v;
      ss += (v - s.mean_see) * (v - s.mean_see);
      p5.See(i, v);
      p50.See(i, v);
      p95.See(i, v);
      if (next_cdf < cdf.size() && cdf[next_cdf] == i) {
        s.cdf_see.push_back(v);
        s.cdf_fraction.push_back(static_cast<double>(i + 1) / n);
        ++next_cdf;
      }
    }
    s.cdf_see.insert(s.cdf_see.begin(), first);
    s.cdf_fraction.insert(s.cdf_fraction.begin(), 0.0);
    s.sd_see = count > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
    const double half = 1.959963984540054 * s.sd_see / std::sqrt(n);
    s.ci95_low_see = s.mean_see - half;
    s.ci95_high_see = s.mean_see + half;
    s.p5_see = p5.Value();
    s.p50_see = p50.Value();
    s.p95_see = p95.Value();
    PercentileAt q5(0.05, count), q50(0.50, count), q95(0.95, count);
    SpilledSort::Reader secrecy = c.secrecy.Sorted();
    for (std::int64_t i = 0; secrecy.Next(&v); ++i) {
      q5.See(i, v);
      q50.See(i, v);
      q95.See(i, v);
    }
    s.p5_secrecy = q5.Value();
    s.p50_secrecy = q50.Value();
    s.p95_secrecy = q95.Value();
    s.outage_slot_probability = static_cast<double>(c.outage_slots) / (n * num_slots_);
    s.outage_mission_probability = static_cast<double>(c.outage_missions) / n;
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<PlannerStatistics> Summarize(const std::vector<std::string>& names, const std::vector<Trial>& trials,
                                         int num_slots) {
  MonteCarloSummary summary(names, num_slots);
  for (const Trial& t : trials) summary.Add(t);
  return summary.Finish();
}

}  // namespace uavsec
