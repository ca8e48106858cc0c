#include "planners/registry.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "models/nearest_name.hpp"
#include "planners/ao/ao_planner.hpp"
#include "planners/straight_planner.hpp"

namespace uavsec {
namespace {

// One line per built-in planner, sorted by name (a test checks the order).
constexpr PlannerEntry kPlanners[] = {
    {"direct", "baseline: the straight line, angles and beam optimized (AO without the trajectory block)",
     &AoPlanner::MakeDirect},
    {"eve-oriented", "baseline: boresight at the nominal eve in every slot; trajectory and beam optimized",
     &AoPlanner::MakeEveOriented},
    {"fixed-antenna", "baseline: no rotation (initial orientation); trajectory and beam optimized",
     &AoPlanner::MakeFixedAntenna},
    {"proposed", "the paper's alternating optimization of trajectory, angles and beam (Algorithm 1)",
     &AoPlanner::MakeProposed},
    {"robust",
     "the proposed AO against the true worst case over the eve's disk (objective=worst): "
     "cutting planes, joint trajectory, angles and beam",
     &AoPlanner::MakeRobust},
    {"straight", "straight line q_I -> q_F at constant speed, no optimization; options: beam=zero|eve",
     &StraightPlanner::Make},
};

}  // namespace

std::span<const PlannerEntry> BuiltInPlanners() { return kPlanners; }

std::unique_ptr<Planner> MakeBuiltInPlanner(std::string_view name, const PlannerOptions& options) {
  for (const PlannerEntry& e : kPlanners) {
    if (e.name != name) continue;
    try {
      return e.make(options);
    } catch (const std::invalid_argument& err) {
      throw std::invalid_argument("planner '" + std::string(name) + "': " + err.what());
    }
  }
  std::string valid;
  std::vector<std::string> names;
  for (const PlannerEntry& e : kPlanners) {
    valid += (valid.empty() ? "" : ", ") + std::string(e.name);
    names.emplace_back(e.name);
  }
  const std::string nearest = NearestName(std::string(name), names);
  throw std::invalid_argument("unknown planner '" + std::string(name) + "'" +
                              (nearest.empty() ? "" : "; did you mean '" + nearest + "'?") +
                              "; built-in planners: " + valid + " (or load one with --plugin LIB.so)");
}

}  // namespace uavsec
