#include "planners/planner.hpp"

#include <stdexcept>
#include <string>

namespace uavsec {

void RecordIteration(int k, const BoundScore& score, const Plan& plan, PlannerIteration& it) {
  it.iteration = k;
  it.see_bound_bit_per_hz_per_j = score.see_bit_per_hz_per_j;
  it.secrecy_bound_bit_per_hz = score.secrecy_bit_per_hz;
  static_cast<EnergyTotals&>(it) = score;
  it.plan = plan;
}

bool IsBug(const std::exception& e) {
  return dynamic_cast<const std::logic_error*>(&e) != nullptr && dynamic_cast<const std::invalid_argument*>(&e) == nullptr;
}

void Planner::SetSeed(std::uint64_t) {}

void Planner::SetInitialPlan(Plan) {
  throw std::logic_error("planner '" + name_ + "' takes no initial plan (TakesInitialPlan() is false)");
}

std::string BlockStatus::ToString() const {
  switch (outcome) {
    case BlockOutcome::kNone: return "";
    case BlockOutcome::kAccepted: return "accepted";
    case BlockOutcome::kNoGain: return "no gain";
    case BlockOutcome::kSkipped: return "skipped";
    case BlockOutcome::kFailed: return "failed: " + detail;
    case BlockOutcome::kInTrajectoryBlock: return "in the trajectory block";
    case BlockOutcome::kNotRun: return "not run (" + detail + ")";
    case BlockOutcome::kReplaced: return "replaced by " + detail + "'s optimum by the bound (higher worst case)";
  }
  return "";
}
namespace {

class Timer {
 public:
  explicit Timer(double& total_s) : total_s_(total_s), start_(std::chrono::steady_clock::now()) {}
  ~Timer() { total_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  double& total_s_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

const std::vector<PlannerIteration>& Planner::iterations() const {
  static const std::vector<PlannerIteration> kNone;
  return kNone;
}

void Planner::Start(const World& world) {
  Timer timer(planning_time_s_);
  num_elements_ = world.scenario().num_ma_elements();
  try {
    DoStart(world);
  } catch (const PlannerError&) {
    throw;  // already names the planner (a forwarding planner)
  } catch (const std::exception& e) {
    if (IsBug(e)) throw;  // not the planner's failure: it ends the command (exit 1)
    throw PlannerError("planner '" + name_ + "' failed to start: " + e.what());
  } catch (...) {  // a plugin may throw anything
    throw PlannerError("planner '" + name_ + "' failed to start: unknown exception");
  }
}

SlotCommand Planner::Command(const Observation& observation) {
  Timer timer(planning_time_s_);
  const std::string where = "planner '" + name_ + "', slot " + std::to_string(observation.slot);
  SlotCommand cmd;
  try {
    cmd = DoCommand(observation);
  } catch (const PlannerError&) {
    throw;
  } catch (const std::exception& e) {
    if (IsBug(e)) throw;
    throw PlannerError(where + ": " + e.what());
  } catch (...) {
    throw PlannerError(where + ": unknown exception");
  }
  if (cmd.w.size() != num_elements_) {
    throw PlannerError(where + ": beam has " + std::to_string(cmd.w.size()) + " entries, the array has " +
                       std::to_string(num_elements_));
  }
  if (!cmd.q_m.allFinite() || !cmd.phi_rad.allFinite() || !cmd.w.allFinite()) {
    throw PlannerError(where + ": command has a NaN or infinite value");
  }
  return cmd;
}

}  // namespace uavsec
