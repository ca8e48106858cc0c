#pragma once
/// @file
/// The detour plan: the shortest path from q_I to q_F at the flight altitude
/// that enters none of the keep-out shapes (models/keep_out.hpp), flown so
/// that every slot's segment lies on that path, the panel held at the
/// scenario's initial orientation, no jamming. It is the initial plan of a
/// city scenario, where the direct path (planners/direct_path.hpp) may cross
/// a building.
///
/// The path is found on a visibility graph. Its nodes are q_I, q_F and, per
/// shape, the vertices of a polygon around it:
///  - a rectangle: its 4 corners, each pushed outward by kDetourMargin_m in
///    x and in y (diagonally), so that a path around the corner passes at
///    least that far from the shape and the rounding of waypoints cannot
///    put it inside;
///  - a disc of radius r: the kDetourDiscSides vertices of a circumscribed
///    regular polygon of circumradius r / cos(pi / sides) + kDetourMargin_m,
///    whose sides all stay outside the disc (the apothem exceeds r).
/// Nodes inside a shape are dropped; edges join the nodes whose segment
/// enters no shape. The shortest polyline on this graph is the shortest
/// path around the polygons (exact for polygons, within the polygon's
/// excess for discs: between the tangent-and-arc path around the disc and
/// that around the circumscribed circle).
///
/// Cost: with V nodes and K shapes, O(V^2 K) segment tests in the worst
/// case; the search expands nodes in A* order and tests a node's edges
/// only when it expands, so a clear corridor costs far less. Pure function,
/// safe to call from several threads.

#include <vector>

#include <Eigen/Core>

#include "models/keep_out.hpp"
#include "models/plan.hpp"
#include "models/scenario.hpp"

namespace uavsec {

/// How far outside each shape the graph's nodes lie, per axis for a
/// rectangle's corners and radially for a disc's polygon.
inline constexpr double kDetourMargin_m = 0.25;
/// Sides of the polygon circumscribed about a disc (16: the part of the path
/// that wraps around the disc grows by at most 1 / cos(pi / 16) - 1 = 2 %).
inline constexpr int kDetourDiscSides = 16;

/// The shortest polyline from q_i_xy to q_f_xy entering none of `keep_outs`
/// (see the file comment), both ends included, no zero-length legs. With a
/// clear straight segment it is {q_i_xy, q_f_xy}.
/// @throws std::logic_error (a caller's bug: FlightKeepOuts makes valid
///   shapes) if a shape is malformed (non-finite, a rectangle with min >
///   max, a negative radius), naming its index.
/// @throws std::runtime_error if q_i_xy or q_f_xy lies inside a shape
///   (naming it and its extent) or if no path exists (one end enclosed).
std::vector<Eigen::Vector2d> ShortestDetourPolyline(const Eigen::Vector2d& q_i_xy, const Eigen::Vector2d& q_f_xy,
                                                    const std::vector<KeepOut>& keep_outs);

/// Slots per leg, k_i >= 1 with sum k_i = num_slots, so that the polyline's
/// vertices fall on slot boundaries: roughly proportional to the leg
/// lengths (largest-remainder rounding), then rebalanced so that no leg's
/// step len_i / k_i exceeds max_step_m (slots move from the legs that can
/// spare one at the smallest step). Proportional alone can overshoot:
/// rounding a short leg down raises its speed.
/// @throws std::logic_error (a caller's bug) if leg_lengths_m is empty or
///   holds a negative or non-finite length, or max_step_m <= 0.
/// @throws std::runtime_error if there are more legs than slots, or if no
///   split keeps every step within max_step_m (giving the slots needed).
std::vector<int> SplitSlotsAmongLegs(const std::vector<double>& leg_lengths_m, int num_slots, double max_step_m);

/// The shortest path from q_I to q_F at altitude that enters none of `keep_outs`, as a plan.
///
/// If the straight segment q_I -> q_F enters no shape the result is exactly
/// DirectPathPlan(scenario). Otherwise each leg i of the detour is flown at
/// the constant speed len_i / (k_i dt) (SplitSlotsAmongLegs), rows at
/// z = q_I's z, row N equal to q_F; angles and beams as DirectPathPlan.
/// `keep_outs` are the shapes at the mission's altitude, already grown by
/// the safety radius (FlightKeepOuts).
/// @throws std::invalid_argument if `scenario` is invalid; std::logic_error
///   if a shape is malformed.
/// @throws std::runtime_error if q_I or q_F lies inside a shape, no path
///   exists, the detour has more legs than the mission has slots, it is
///   longer than V_max T, or its legs cannot be split into slots within V_max.
Plan DetourPathPlan(const Scenario& scenario, const std::vector<KeepOut>& keep_outs);

}  // namespace uavsec
