#include "planners/detour_path.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "models/validation.hpp"
#include "planners/direct_path.hpp"

namespace uavsec {
namespace {

// A leg exactly at the speed limit must pass despite the rounding of
// len / k; 1e-12 relative is far inside the plan check's 1e-6 m.
constexpr double kStepSlack = 1e-12;

std::string Num(double v) { return FieldChecker::Format(v); }
std::string Pt(const Eigen::Vector2d& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; }

std::string Describe(const KeepOut& k, std::size_t index) {
  const std::string name = "keep-out " + std::to_string(index);
  if (k.kind == KeepOut::Kind::kDisc) {
    return name + " (disc, center " + Pt(k.center_xy_m) + " m, radius " + Num(k.radius_m) + " m)";
  }
  return name + " (rectangle x in [" + Num(k.min_xy_m.x()) + ", " + Num(k.max_xy_m.x()) + "] m, y in [" +
         Num(k.min_xy_m.y()) + ", " + Num(k.max_xy_m.y()) + "] m)";
}

void CheckShape(const KeepOut& k, std::size_t index) {
  const bool ok = k.kind == KeepOut::Kind::kDisc
                      ? k.center_xy_m.allFinite() && std::isfinite(k.radius_m) && k.radius_m >= 0.0
                      : k.min_xy_m.allFinite() && k.max_xy_m.allFinite() && (k.min_xy_m.array() <= k.max_xy_m.array()).all();
  if (!ok) {
    throw std::logic_error("DetourPathPlan: " + Describe(k, index) +
                                " is malformed: values must be finite, a rectangle's min <= max, a radius >= 0");
  }
}

// The graph's nodes around one shape (see the header for why these).
void AppendNodes(const KeepOut& k, std::vector<Eigen::Vector2d>& nodes) {
  if (k.kind == KeepOut::Kind::kDisc) {
    const double sector_rad = 2.0 * std::numbers::pi / kDetourDiscSides;
    const double circumradius_m = k.radius_m / std::cos(sector_rad / 2.0) + kDetourMargin_m;
    for (int j = 0; j < kDetourDiscSides; ++j) {
      const double theta = j * sector_rad;
      nodes.push_back(k.center_xy_m + circumradius_m * Eigen::Vector2d(std::cos(theta), std::sin(theta)));
    }
    return;
  }
  const Eigen::Vector2d lo = k.min_xy_m - Eigen::Vector2d::Constant(kDetourMargin_m);
  const Eigen::Vector2d hi = k.max_xy_m + Eigen::Vector2d::Constant(kDetourMargin_m);
  nodes.emplace_back(lo.x(), lo.y());
  nodes.emplace_back(hi.x(), lo.y());
  nodes.emplace_back(hi.x(), hi.y());
  nodes.emplace_back(lo.x(), hi.y());
}

bool Clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const std::vector<KeepOut>& keep_outs) {
  return std::none_of(keep_outs.begin(), keep_outs.end(), [&](const KeepOut& k) { return k.Intersects(a, b); });
}

}  // namespace

std::vector<Eigen::Vector2d> ShortestDetourPolyline(const Eigen::Vector2d& q_i_xy, const Eigen::Vector2d& q_f_xy,
                                                    const std::vector<KeepOut>& keep_outs) {
  for (std::size_t i = 0; i < keep_outs.size(); ++i) CheckShape(keep_outs[i], i);
  for (std::size_t i = 0; i < keep_outs.size(); ++i) {
    if (keep_outs[i].Contains(q_i_xy)) {
      throw std::runtime_error("DetourPathPlan: q_I = " + Pt(q_i_xy) + " m lies inside " + Describe(keep_outs[i], i) +
                               ", so no collision-free path starts there: move mission.start_m or the building");
    }
    if (keep_outs[i].Contains(q_f_xy)) {
      throw std::runtime_error("DetourPathPlan: q_F = " + Pt(q_f_xy) + " m lies inside " + Describe(keep_outs[i], i) +
                               ", so no collision-free path ends there: move mission.end_m or the building");
    }
  }
  if (Clear(q_i_xy, q_f_xy, keep_outs)) return {q_i_xy, q_f_xy};

  // Node 0 is q_I, node 1 is q_F.
  std::vector<Eigen::Vector2d> candidates;
  for (const KeepOut& k : keep_outs) AppendNodes(k, candidates);
  std::vector<Eigen::Vector2d> nodes{q_i_xy, q_f_xy};
  for (const Eigen::Vector2d& p : candidates) {
    // A corner pushed into a neighbouring shape (walls, rows of buildings)
    // can never be on a clear path.
    if (std::none_of(keep_outs.begin(), keep_outs.end(), [&](const KeepOut& k) { return k.Contains(p); })) {
      nodes.push_back(p);
    }
  }

  // Dijkstra on costs reduced by the straight-line distance to q_F (A*):
  // the same shortest path, but nodes far off the way to q_F are expanded
  // late or never, and a node's edges are tested only when it expands.
  const int num_nodes = static_cast<int>(nodes.size());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> cost_m(num_nodes, inf);
  std::vector<int> parent(num_nodes, -1);
  std::vector<char> done(num_nodes, 0);
  auto to_goal_m = [&](int v) { return (nodes[v] - q_f_xy).norm(); };
  using Entry = std::pair<double, int>;  // (cost + distance to q_F, node)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  cost_m[0] = 0.0;
  open.push({to_goal_m(0), 0});
  int expanded = 0;
  while (!open.empty()) {
    const int u = open.top().second;
    open.pop();
    if (done[u]) continue;
    done[u] = 1;
    ++expanded;
    if (u == 1) break;
    for (int v = 0; v < num_nodes; ++v) {
      if (done[v]) continue;
      const double through_u_m = cost_m[u] + (nodes[v] - nodes[u]).norm();
      // The cheap comparison first: most segment tests are never needed.
      if (!(through_u_m < cost_m[v]) || !Clear(nodes[u], nodes[v], keep_outs)) continue;
      cost_m[v] = through_u_m;
      parent[v] = u;
      open.push({through_u_m + to_goal_m(v), v});
    }
  }
  if (!done[1]) {
    throw std::runtime_error("DetourPathPlan: no collision-free path from q_I = " + Pt(q_i_xy) + " m to q_F = " +
                             Pt(q_f_xy) + " m: the " + std::to_string(keep_outs.size()) +
                             " keep-outs enclose one of them (the search from q_I reached " +
                             std::to_string(expanded - 1) + " of the " + std::to_string(num_nodes - 2) +
                             " waypoints around the shapes); check the buildings near the endpoints or the "
                             "safety radius");
  }

  std::vector<Eigen::Vector2d> reversed;
  for (int v = 1; v != -1; v = parent[v]) {
    // Coincident nodes (shapes sharing a corner) would make an empty leg.
    if (reversed.empty() || nodes[v] != reversed.back()) reversed.push_back(nodes[v]);
  }
  return {reversed.rbegin(), reversed.rend()};
}

std::vector<int> SplitSlotsAmongLegs(const std::vector<double>& leg_lengths_m, int num_slots, double max_step_m) {
  const std::vector<double>& len = leg_lengths_m;
  const int n_legs = static_cast<int>(len.size());
  // Preconditions of the caller (lengths from the geometry, the step from a
  // validated scenario): bugs, not input.
  if (n_legs == 0) throw std::logic_error("SplitSlotsAmongLegs: no legs");
  for (int i = 0; i < n_legs; ++i) {
    if (!std::isfinite(len[i]) || len[i] < 0.0) {
      throw std::logic_error("SplitSlotsAmongLegs: leg " + std::to_string(i) + " length = " + Num(len[i]) +
                                  " m, must be finite and >= 0");
    }
  }
  if (!std::isfinite(max_step_m) || !(max_step_m > 0.0)) {
    throw std::logic_error("SplitSlotsAmongLegs: max_step_m = " + Num(max_step_m) + ", must be finite and > 0");
  }
  if (n_legs > num_slots) {
    throw std::runtime_error(std::to_string(n_legs) + " legs need at least as many slots (one per leg, so that "
                             "every corner is a waypoint), there are " + std::to_string(num_slots));
  }
  auto fits = [&](int i, int k) { return len[i] <= k * max_step_m * (1.0 + kStepSlack); };
  auto infeasible = [&]() {
    double needed = 0.0;  // double: a long leg may need more slots than an int holds
    for (int i = 0; i < n_legs; ++i) needed += std::max(1.0, std::ceil(len[i] / (max_step_m * (1.0 + kStepSlack))));
    return std::runtime_error("the " + std::to_string(n_legs) + " legs need at least " + Num(needed) +
                              " slots to keep every step within V_max dt = " + Num(max_step_m) +
                              " m (each leg flown at constant speed), there are " + std::to_string(num_slots));
  };

  const double total_m = std::accumulate(len.begin(), len.end(), 0.0);
  std::vector<double> ideal(n_legs);
  std::vector<int> k(n_legs);
  for (int i = 0; i < n_legs; ++i) {
    ideal[i] = total_m > 0.0 ? num_slots * (len[i] / total_m) : static_cast<double>(num_slots) / n_legs;
    k[i] = std::max(1, static_cast<int>(std::floor(ideal[i])));
  }
  int sum = std::accumulate(k.begin(), k.end(), 0);
  // Largest remainder: the legs rounded down the most get the spare slots;
  // the sum of floors is above num_slots - n_legs, so one pass suffices.
  std::vector<int> order(n_legs);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return ideal[a] - k[a] > ideal[b] - k[b]; });
  for (int i : order) {
    if (sum >= num_slots) break;
    ++k[i];
    ++sum;
  }
  // Raising short legs to one slot can overshoot: take back from the legs
  // most above their share.
  while (sum > num_slots) {
    int best = -1;
    for (int i = 0; i < n_legs; ++i) {
      if (k[i] > 1 && (best < 0 || k[i] - ideal[i] > k[best] - ideal[best])) best = i;
    }
    --k[best];  // exists: sum > num_slots >= n_legs means some k > 1
    --sum;
  }

  // Each move gives a slot to a leg over the limit from a leg that stays
  // within it, so the total shortfall drops by one per move; when no leg
  // can spare a slot, no split works.
  for (;;) {
    int fastest = 0;
    for (int i = 1; i < n_legs; ++i) {
      if (len[i] / k[i] > len[fastest] / k[fastest]) fastest = i;
    }
    if (fits(fastest, k[fastest])) return k;
    int donor = -1;
    for (int j = 0; j < n_legs; ++j) {
      if (j == fastest || k[j] < 2 || !fits(j, k[j] - 1)) continue;
      if (donor < 0 || len[j] / (k[j] - 1) < len[donor] / (k[donor] - 1)) donor = j;
    }
    if (donor < 0) throw infeasible();
    ++k[fastest];
    --k[donor];
  }
}

Plan DetourPathPlan(const Scenario& scenario, const std::vector<KeepOut>& keep_outs) {
  scenario.Validate();
  const MissionParams& m = scenario.mission;
  const std::vector<Eigen::Vector2d> path = ShortestDetourPolyline(m.start_m.head<2>(), m.end_m.head<2>(), keep_outs);
  // Clear straight segment: the direct plan itself, so that a scenario
  // without buildings in the way plans exactly as before.
  if (path.size() == 2) return DirectPathPlan(scenario);

  const int n_legs = static_cast<int>(path.size()) - 1;
  std::vector<double> len_m(n_legs);
  for (int i = 0; i < n_legs; ++i) len_m[i] = (path[i + 1] - path[i]).norm();
  const double total_m = std::accumulate(len_m.begin(), len_m.end(), 0.0);
  const double reach_m = m.max_speed_mps * m.flight_time_s;
  std::string via;
  for (int i = 1; i < n_legs; ++i) via += (i > 1 ? ", " : "") + Pt(path[i]);
  if (total_m > reach_m * (1.0 + kStepSlack)) {
    throw std::runtime_error("DetourPathPlan: the shortest path around the keep-outs from q_I to q_F (via " + via +
                             " m) is " + Num(total_m) + " m long, longer than V_max T = " + Num(m.max_speed_mps) +
                             " m/s * " + Num(m.flight_time_s) + " s = " + Num(reach_m) +
                             " m: raise mission.max_speed_mps or mission.flight_time_s");
  }
  if (n_legs > m.num_slots) {
    throw std::runtime_error("DetourPathPlan: the shortest path around the keep-outs (via " + via + " m) has " +
                             std::to_string(n_legs) + " legs but the mission has num_slots = " +
                             std::to_string(m.num_slots) + "; each leg needs a slot of its own so that its corners "
                             "are waypoints: raise mission.num_slots to at least " + std::to_string(n_legs));
  }
  const double dt_s = scenario.dt_s();
  std::vector<int> slots;
  try {
    slots = SplitSlotsAmongLegs(len_m, m.num_slots, m.max_speed_mps * dt_s);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("DetourPathPlan: the path around the keep-outs (via " + via + " m, " + Num(total_m) +
                             " m long): " + e.what() +
                             ": raise mission.num_slots (shorter slots fit the legs better), max_speed_mps or "
                             "flight_time_s");
  }

  Plan plan;
  plan.rows.resize(m.num_slots + 1);
  const double z_m = m.start_m.z();
  plan.rows[0].q_m = m.start_m;
  int n = 0;
  for (int i = 0; i < n_legs; ++i) {
    for (int j = 1; j <= slots[i]; ++j) {
      // Interpolate from both ends so that each corner is hit exactly.
      const double s = static_cast<double>(j) / slots[i];
      const Eigen::Vector2d xy = (1.0 - s) * path[i] + s * path[i + 1];
      plan.rows[++n].q_m = Eigen::Vector3d(xy.x(), xy.y(), z_m);
    }
  }
  plan.rows[m.num_slots].q_m = m.end_m;
  for (int r = 0; r <= m.num_slots; ++r) {
    PlanRow& row = plan.rows[r];
    row.t_s = r * dt_s;
    row.phi_rad = scenario.initial_angles_rad;
    row.w = Eigen::VectorXcd::Zero(scenario.num_ma_elements());
  }
  return plan;
}

}  // namespace uavsec
