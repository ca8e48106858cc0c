#include "planners/registry.hpp"

#include <stdexcept>
#include <string>

#include "planners/direct_planner.hpp"

namespace uavsec {
namespace {

// One line per built-in planner, sorted by name (a test checks the order).
constexpr PlannerEntry kPlanners[] = {
    {"direct", "straight line q_I -> q_F at constant speed; options: beam=zero|eve", &DirectPlanner::Make},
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
  for (const PlannerEntry& e : kPlanners) valid += (valid.empty() ? "" : ", ") + std::string(e.name);
  throw std::invalid_argument("unknown planner '" + std::string(name) + "'; built-in planners: " + valid +
                              " (or load one with --plugin LIB.so)");
}

}  // namespace uavsec
