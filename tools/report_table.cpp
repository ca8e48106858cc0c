#include "tools/report_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace uavsec {
namespace {

std::string Line(const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

// A terminal table whose every column is explained under it, in the words
// of the file it comes from: label, width, the CSV/JSON key, what it means.
// Without --wide only the essential columns are shown, so that a line fits
// 100 characters.
template <typename Row>
struct Column {
  const char* label;
  int width;
  const char* key;      // the CSV column or JSON key
  const char* meaning;  // one short line
  bool essential;
  std::function<std::string(const Row&)> cell;
};

template <typename Row>
void PrintTable(std::ostream& os, const std::vector<Column<Row>>& columns, const std::vector<const Row*>& rows,
                bool wide, const std::function<std::string(const Row&)>& row_error = {}) {
  std::vector<const Column<Row>*> shown;
  for (const Column<Row>& c : columns) {
    if (wide || c.essential) shown.push_back(&c);
  }
  std::string header;
  for (std::size_t i = 0; i < shown.size(); ++i) {
    header += (i ? " " : "") + Line(i ? "%*s" : "%-*s", shown[i]->width, shown[i]->label);
  }
  os << header << "\n";
  for (const Row* r : rows) {
    if (row_error) {
      if (const std::string e = row_error(*r); !e.empty()) {
        os << e << "\n";
        continue;
      }
    }
    std::string line;
    for (std::size_t i = 0; i < shown.size(); ++i) {
      line += (i ? " " : "") + Line(i ? "%*s" : "%-*s", shown[i]->width, shown[i]->cell(*r).c_str());
    }
    os << line << "\n";
  }
  os << "\n";
  int label_width = 12;  // the footers of all tables line up alike
  for (const Column<Row>* c : shown) label_width = std::max(label_width, static_cast<int>(std::strlen(c->label)));
  for (const Column<Row>* c : shown) {
    if (*c->meaning) os << Line("  %-*s %s: %s", label_width, c->label, c->key, c->meaning) << "\n";
  }
  if (!wide) os << "  (--wide: every column)\n";
}

std::string Fixed(double v, int digits) { return std::isnan(v) ? "-" : Line("%.*f", digits, v); }
std::string Sci(double v, int digits) { return std::isnan(v) ? "-" : Line("%.*e", digits, v); }

// The one sentence that separates the two worst cases (docs/results.md).
constexpr const char* kWorstCasePerSlot =
    "worst case (per slot): the eve at the worst point of its disk in every slot, a bound on any eve";

}  // namespace

void PrintEvaluationTable(std::ostream& os, const Evaluation& ev, const Scenario& s, bool wide) {
  os << "scenario '" << s.name << "': " << s.mission.num_slots << " slots of " << s.dt_s() << " s, "
     << s.jammer.nx << "x" << s.jammer.ny << " MA array, eve disk radius " << s.eve.radius_m << " m\n\n";
  using M = SlotMetrics;
  const std::vector<Column<M>> columns = {
      {"n", 4, "n", "", true, [](const M& m) { return std::to_string(m.n); }},
      {"t s", 6, "t_s", "end of the slot [s]", false, [](const M& m) { return Fixed(m.t_s, 2); }},
      {"v m/s", 6, "speed_mps", "planned speed [m/s]", true, [](const M& m) { return Fixed(m.speed_mps, 2); }},
      {"P_UAV W", 8, "propulsion_power_w", "propulsion power [W]", true,
       [](const M& m) { return Fixed(m.propulsion_power_w, 2); }},
      {"r_u", 7, "rate_user_bps_per_hz", "the user's rate [bit/s/Hz]", true,
       [](const M& m) { return Fixed(m.rate_user_bps_per_hz, 4); }},
      {"r_e bound", 9, "rate_eve_bound_bps_per_hz", "the eve's rate by the paper's bound (eq. 8)", true,
       [](const M& m) { return Fixed(m.rate_eve_bound_bps_per_hz, 4); }},
      {"r_e worst", 9, "rate_eve_worst_bps_per_hz", "the eve's rate, worst case (per slot) over the disk", true,
       [](const M& m) { return Fixed(m.rate_eve_worst_bps_per_hz, 4); }},
      {"worst x m", 9, "worst_eve_position_m[0]", "x of the eve in the worst case (per slot) [m]", true,
       [](const M& m) { return Fixed(m.worst_eve_position_m.x(), 2); }},
      {"worst y m", 9, "worst_eve_position_m[1]", "y of the eve in the worst case (per slot) [m]", true,
       [](const M& m) { return Fixed(m.worst_eve_position_m.y(), 2); }},
      {"sec bound", 9, "secrecy_rate_bound_bps_per_hz", "[r_u - r_e bound]^+ [bit/s/Hz]", true,
       [](const M& m) { return Fixed(m.secrecy_rate_bound_bps_per_hz, 4); }},
      {"sec worst", 9, "secrecy_rate_worst_bps_per_hz", "[r_u - r_e worst]^+ [bit/s/Hz]", true,
       [](const M& m) { return Fixed(m.secrecy_rate_worst_bps_per_hz, 4); }},
      {"E_MA J", 7, "ma_energy_j", "panel rotation energy [J]", false,
       [](const M& m) { return Fixed(m.rotation.energy_j, 4); }},
      {"E_transmit J", 12, "transmit_energy_j", "jamming (transmit) energy [J]", false,
       [](const M& m) { return Fixed(m.transmit_energy_j, 3); }},
  };
  std::vector<const M*> rows;
  for (const M& m : ev.slots) rows.push_back(&m);
  PrintTable(os, columns, rows, wide);

  const EvaluationTotals& t = ev.totals;
  os << "\nenergy      propulsion " << Line("%.3f", t.propulsion_energy_j) << " J, MA rotation "
     << Line("%.4f", t.ma_energy_j) << " J, transmit " << Line("%.3f", t.transmit_energy_j) << " J, total "
     << Line("%.3f", t.total_energy_j) << " J\n";
  const bool worst = !std::isnan(t.see_worst_bit_per_hz_per_j);  // not with --bound-only
  os << "secrecy     bound " << Line("%.6f", t.secrecy_bound_bit_per_hz) << " bit/Hz"
     << (worst ? ", worst case (per slot) " + Line("%.6f", t.secrecy_worst_bit_per_hz) + " bit/Hz" : "") << "\n";
  os << "SEE         bound " << Line("%.6e", t.see_bound_bit_per_hz_per_j) << " bit/Hz/J"
     << (worst ? ", worst case (per slot) " + Line("%.6e", t.see_worst_bit_per_hz_per_j) + " bit/Hz/J"
               : " (worst case not searched: --bound-only)")
     << "\n";
  // Above rounding only: the bound and the worst case agree to ~1e-15 at the nominal point.
  if (t.max_worst_minus_bound_bps_per_hz > 1e-9) {
    os << "bound       understates the eve's rate by up to "
       << Line("%.4f", t.max_worst_minus_bound_bps_per_hz) << " bit/s/Hz (slot " << t.max_worst_minus_bound_slot
       << "): docs/results.md\n";
  } else if (!std::isnan(t.max_worst_minus_bound_bps_per_hz)) {
    os << "bound       holds: no point of the disk beats it in any slot\n";
  }
  if (std::isnan(t.see_certified_bit_per_hz_per_j)) return;
  os << "\ncertified   slot  r_e,worst  r_e,cert.  gap       cells  (a proven bound of r_e over the whole disk)\n";
  for (const SlotMetrics& m : ev.slots) {
    os << Line("           %4d %9.4f %10.4f %9.2e %9ld%s\n", m.n, m.rate_eve_worst_bps_per_hz,
               m.rate_eve_certified_bps_per_hz, m.rate_eve_certified_bps_per_hz - m.rate_eve_worst_bps_per_hz,
               m.certificate_cells, m.certified ? "" : "  NOT within the gap: work budget exhausted");
  }
  os << "SEE         certified lower bound of the worst case " << Line("%.6e", t.see_certified_bit_per_hz_per_j)
     << " bit/Hz/J (secrecy " << Line("%.6f", t.secrecy_certified_bit_per_hz) << " bit/Hz)";
  if (t.uncertified_slots > 0) {
    os << "; " << t.uncertified_slots << " slot" << (t.uncertified_slots == 1 ? "" : "s")
       << " NOT certified to the gap (the bound is valid but looser; raise --certify-budget)";
  }
  os << "\n";
}

void PrintComparisonTable(std::ostream& os, const Comparison& c, bool wide) {
  const double ceiling = c.ceiling.see_bit_per_hz_per_j;
  using P = ComparedPlanner;
  auto totals = [](const P& p) -> const EvaluationTotals& { return p.run.planned.totals; };
  const std::vector<Column<P>> columns = {
      {"planner", 14, "planner", "", true, [](const P& p) { return p.name; }},
      {"SEE bound", 11, "see_bound_bit_per_hz_per_j", "secure bit/Hz per J, the eve's rate by the paper's bound",
       true, [&](const P& p) { return Sci(totals(p).see_bound_bit_per_hz_per_j, 5); }},
      {"SEE worst", 11, "see_worst_bit_per_hz_per_j", "the same, worst case (per slot)", true,
       [&](const P& p) { return Sci(totals(p).see_worst_bit_per_hz_per_j, 5); }},
      {"bound %", 7, "fraction_of_ceiling_bound", "SEE bound as a share of the ceiling (below), in %", true,
       [&](const P& p) { return Fixed(100.0 * totals(p).see_bound_bit_per_hz_per_j / ceiling, 1); }},
      {"worst %", 7, "fraction_of_ceiling_worst", "SEE worst as a share of the ceiling, in %", true,
       [&](const P& p) { return Fixed(100.0 * totals(p).see_worst_bit_per_hz_per_j / ceiling, 1); }},
      {"secrecy", 8, "secrecy_bound_bit_per_hz", "secure bit/Hz over the mission, by the bound", true,
       [&](const P& p) { return Fixed(totals(p).secrecy_bound_bit_per_hz, 3); }},
      {"sec. worst", 10, "secrecy_worst_bit_per_hz", "the same, worst case (per slot)", false,
       [&](const P& p) { return Fixed(totals(p).secrecy_worst_bit_per_hz, 3); }},
      {"E_prop J", 9, "propulsion_energy_j", "propulsion energy [J]", false,
       [&](const P& p) { return Fixed(totals(p).propulsion_energy_j, 1); }},
      {"E_MA J", 7, "ma_energy_j", "panel rotation energy [J]", false,
       [&](const P& p) { return Fixed(totals(p).ma_energy_j, 2); }},
      {"E_transmit J", 12, "transmit_energy_j", "jamming (transmit) energy [J]", false,
       [&](const P& p) { return Fixed(totals(p).transmit_energy_j, 1); }},
      {"E_total J", 9, "total_energy_j", "propulsion + rotation + transmit [J]", true,
       [&](const P& p) { return Fixed(totals(p).total_energy_j, 1); }},
      {"path m", 7, "path_length_m", "length of the planned path [m]", false,
       [](const P& p) { return Fixed(p.path_length_m, 1); }},
      {"flown bound", 11, "flown_see_bound_bit_per_hz_per_j", "SEE bound of the path flown (dynamics)", false,
       [](const P& p) { return Sci(p.run.flown_eval.totals.see_bound_bit_per_hz_per_j, 5); }},
      {"flown worst", 11, "flown_see_worst_bit_per_hz_per_j", "SEE worst of the path flown", false,
       [](const P& p) { return Sci(p.run.flown_eval.totals.see_worst_bit_per_hz_per_j, 5); }},
      {"iter", 4, "ao_iterations", "AO iterations (0: not iterative)", true,
       [](const P& p) { return std::to_string(p.run.iterations.empty() ? 0 : p.run.iterations.back().iteration); }},
      {"time s", 7, "planning_time_s", "planning wall time [s]", true,
       [](const P& p) { return Fixed(p.run.planning_time_s, 3); }},
  };
  std::vector<const P*> rows;
  for (const P& p : c.planners) rows.push_back(&p);
  PrintTable(os, columns, rows, wide, std::function<std::string(const P&)>([](const P& p) {
               return p.run.ok() ? std::string() : p.name + ": FAILED: " + p.run.error;
             }));
  os << "  " << kWorstCasePerSlot << "\n";
  os << Line("  ceiling      r_u,max / min_v P_UAV(v) = %.4f / %.2f W = %.5e bit/Hz/J (v = %.2f m/s)\n",
             c.ceiling.rate_user_max_bps_per_hz, c.ceiling.min_power_w, ceiling, c.ceiling.min_power_speed_mps);
}

void PrintMonteCarloTable(std::ostream& os, const std::vector<PlannerStatistics>& stats, bool wide) {
  using S = PlannerStatistics;
  const std::vector<Column<S>> columns = {
      {"planner", 14, "name", "", true, [](const S& s) { return s.name; }},
      {"mean SEE", 10, "mean_see_bit_per_hz_per_j", "SEE over the trials' eves [bit/Hz/J]", true,
       [](const S& s) { return Sci(s.mean_see, 4); }},
      {"95% CI of mean", 24, "ci95_see_bit_per_hz_per_j", "mean +- 1.96 sd / sqrt(trials)", true,
       [](const S& s) { return "[" + Sci(s.ci95_low_see, 4) + ", " + Sci(s.ci95_high_see, 4) + "]"; }},
      {"p5 SEE", 10, "see_percentiles_bit_per_hz_per_j", "5th percentile of SEE", true,
       [](const S& s) { return Sci(s.p5_see, 4); }},
      {"p50 SEE", 10, "see_percentiles_bit_per_hz_per_j", "the median", false,
       [](const S& s) { return Sci(s.p50_see, 4); }},
      {"p95 SEE", 10, "see_percentiles_bit_per_hz_per_j", "the 95th percentile", false,
       [](const S& s) { return Sci(s.p95_see, 4); }},
      {"p5 sec", 8, "secrecy_percentiles_bit_per_hz", "5th percentile of secrecy [bit/Hz]", false,
       [](const S& s) { return Fixed(s.p5_secrecy, 2); }},
      {"p50 sec", 8, "secrecy_percentiles_bit_per_hz", "its median", false,
       [](const S& s) { return Fixed(s.p50_secrecy, 2); }},
      {"p95 sec", 8, "secrecy_percentiles_bit_per_hz", "its 95th percentile", false,
       [](const S& s) { return Fixed(s.p95_secrecy, 2); }},
      {"outage", 7, "outage_probability_slot", "share of (trial, slot) with zero secrecy rate", true,
       [](const S& s) { return Fixed(s.outage_slot_probability, 4); }},
      {"outage msn", 10, "outage_probability_mission", "share of trials with zero secrecy", false,
       [](const S& s) { return Fixed(s.outage_mission_probability, 4); }},
      {"worst trial", 11, "worst_trial", "SEE of the worst trial: the worst of the sampled static eves", true,
       [](const S& s) { return Sci(s.worst_see, 4); }},
      {"bound SEE", 10, "bound_see_bit_per_hz_per_j", "the plan's SEE by the paper's bound (evaluate mode)", true,
       [](const S& s) { return Sci(s.bound_see, 4); }},
  };
  std::vector<const S*> rows;
  for (const S& s : stats) rows.push_back(&s);
  PrintTable(os, columns, rows, wide);
  for (const S& s : stats) {
    if (s.failed_trials > 0) os << "  " << s.name << " failed in " << s.failed_trials << " trials\n";
  }
  os << "  worst trial: the worst of the sampled static eves, not the worst case (per slot) of compare\n";
}

}  // namespace uavsec
