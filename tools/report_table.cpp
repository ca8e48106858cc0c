#include "tools/report_table.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace uavsec {
namespace {

std::string Line(const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

}  // namespace

void PrintEvaluationTable(std::ostream& os, const Evaluation& ev, const Scenario& s) {
  os << "scenario '" << s.name << "': " << s.mission.num_slots << " slots of " << s.dt_s() << " s, "
     << s.jammer.nx << "x" << s.jammer.ny << " MA array, eve disk radius " << s.eve.radius_m << " m\n\n";
  os << "   n    t_s  v_m/s  P_uav_W   r_u   r_e,bnd  r_e,worst  worst eve (x, y) m    r_sec,bnd  r_sec,wst  E_MA_J  "
        "E_com_J\n";
  for (const SlotMetrics& m : ev.slots) {
    os << Line("%4d %6.2f %6.2f %8.2f %7.4f %8.4f %9.4f  (%8.2f, %8.2f)  %9.4f %10.4f %7.4f %8.3f\n", m.n, m.t_s,
               m.speed_mps, m.propulsion_power_w, m.rate_user_bps_per_hz, m.rate_eve_bound_bps_per_hz,
               m.rate_eve_worst_bps_per_hz, m.worst_eve_position_m.x(), m.worst_eve_position_m.y(),
               m.secrecy_rate_bound_bps_per_hz, m.secrecy_rate_worst_bps_per_hz, m.rotation.energy_j,
               m.transmit_energy_j);
  }
  const EvaluationTotals& t = ev.totals;
  os << "\nenergy      propulsion " << Line("%.3f", t.propulsion_energy_j) << " J, MA rotation "
     << Line("%.4f", t.ma_energy_j) << " J, transmit " << Line("%.3f", t.transmit_energy_j) << " J, total "
     << Line("%.3f", t.total_energy_j) << " J\n";
  os << "secrecy     bound " << Line("%.6f", t.secrecy_bound_bit_per_hz) << " bit/Hz, worst case "
     << Line("%.6f", t.secrecy_worst_bit_per_hz) << " bit/Hz\n";
  os << "SEE         bound " << Line("%.6e", t.see_bound_bit_per_hz_per_j) << " bit/Hz/J, worst case "
     << Line("%.6e", t.see_worst_bit_per_hz_per_j) << " bit/Hz/J\n";
  os << "worst - bound  max over slots of r_e,worst - r_e,bound = "
     << Line("%.6f", t.max_worst_minus_bound_bps_per_hz) << " bit/s/Hz (slot " << t.max_worst_minus_bound_slot
     << ")"
     // Above rounding only: the bound and the worst case agree to ~1e-15 at the nominal point.
     << (t.max_worst_minus_bound_bps_per_hz > 1e-9 ? ": the bound is NOT an upper bound there" : "") << "\n";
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

void PrintComparisonTable(std::ostream& os, const Comparison& c) {
  char line[512];
  std::snprintf(line, sizeof line, "%-14s %11s %11s %6s %6s %8s %9s %7s %7s %9s %7s %11s %4s %7s\n", "planner",
                "SEE bound", "SEE worst", "%ceil", "%ceilW", "secrecy", "E_prop J", "E_MA J", "E_com J", "E_total J",
                "path m", "flown SEE", "AO", "time s");
  os << line;
  const double ceiling = c.ceiling.see_bit_per_hz_per_j;
  for (const ComparedPlanner& p : c.planners) {
    if (!p.run.ok()) {
      os << p.name << ": FAILED: " << p.run.error << "\n";
      continue;
    }
    const EvaluationTotals& t = p.run.planned.totals;
    const int iterations = p.run.iterations.empty() ? 0 : p.run.iterations.back().iteration;
    std::snprintf(line, sizeof line,
                  "%-14s %11.5e %11.5e %6.1f %6.1f %8.3f %9.1f %7.2f %7.1f %9.1f %7.1f %11.5e %4d %7.3f\n",
                  p.name.c_str(), t.see_bound_bit_per_hz_per_j, t.see_worst_bit_per_hz_per_j,
                  100.0 * t.see_bound_bit_per_hz_per_j / ceiling, 100.0 * t.see_worst_bit_per_hz_per_j / ceiling,
                  t.secrecy_bound_bit_per_hz, t.propulsion_energy_j, t.ma_energy_j, t.transmit_energy_j,
                  t.total_energy_j, p.path_length_m, p.run.flown_eval.totals.see_bound_bit_per_hz_per_j, iterations,
                  p.run.planning_time_s);
    os << line;
  }
  std::snprintf(line, sizeof line,
                "ceiling r_u,max / min_v P_UAV(v) = %.4f / %.2f W = %.5e bit/Hz/J (at v = %.2f m/s); "
                "SEE in bit/Hz/J, secrecy in bit/Hz, time = planning wall time\n",
                c.ceiling.rate_user_max_bps_per_hz, c.ceiling.min_power_w, ceiling, c.ceiling.min_power_speed_mps);
  os << line;
}

}  // namespace uavsec
