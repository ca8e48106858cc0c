// An example planner plugin (docs/planners.md): flies the direct path (or
// the positions of a start plan, option init=PLAN.csv) and jams with the
// MRT beam toward the nominal eve at half power, its global phase set by
// the command's --seed (a phase changes no rate: it shows that the seed
// arrives). It records two iterations, without and with the beam, that
// compare shows like a built-in planner's. Built by the tests and loaded
// with `uavsec run --plugin`.
#include <cmath>
#include <complex>
#include <optional>
#include <string>
#include <stdexcept>

#include "models/see_bound.hpp"
#include "models/slot_scorer.hpp"
#include "planners/direct_path.hpp"
#include "planners/plugin_api.hpp"
#include "planners/straight_planner.hpp"

namespace {

class ExamplePlanner final : public uavsec::Planner {
 public:
  explicit ExamplePlanner(double beam_norm) : Planner("example"), beam_norm_(beam_norm) {}

  int fail_at_ = 0;
  // What goes wrong at slot fail_at_ (issue 17: a plugin's bad command is
  // that plugin's error, naming the slot): throw, a NaN position, a command
  // out of range (a gimbal angle past its limit), a beam of the wrong size.
  std::string fault_ = "throw";

  void SetSeed(std::uint64_t seed) override { seed_ = seed; }
  bool TakesInitialPlan() const override { return true; }
  void SetInitialPlan(uavsec::Plan plan) override { init_ = std::move(plan); }
  const std::vector<uavsec::PlannerIteration>& iterations() const override { return iterations_; }

 private:
  void DoStart(const uavsec::World& world) override {
    const uavsec::Scenario& scenario = world.scenario();
    plan_ = init_ ? *init_ : uavsec::DirectPathPlan(scenario);
    for (int n = 1; n <= plan_.num_slots(); ++n) plan_.rows[n].w.setZero();
    const uavsec::SlotScorer scorer(world);
    iterations_.assign(2, {});
    uavsec::RecordIteration(0, uavsec::ScorePlanByBound(scorer, plan_), plan_, iterations_[0]);
    const std::complex<double> phase = std::polar(1.0, 0.1 * static_cast<double>(seed_));
    for (int n = 1; n <= plan_.num_slots(); ++n) {
      plan_.rows[n].w = beam_norm_ * phase * uavsec::EveMrtBeam(scenario, plan_.rows[n].q_m, plan_.rows[n].phi_rad);
    }
    uavsec::RecordIteration(1, uavsec::ScorePlanByBound(scorer, plan_), plan_, iterations_[1]);
    iterations_[1].beam_status.outcome = uavsec::BlockOutcome::kAccepted;
  }
  uavsec::SlotCommand DoCommand(const uavsec::Observation& obs) override {
    const uavsec::PlanRow& row = plan_.rows.at(obs.slot);
    uavsec::SlotCommand c{row.q_m, row.phi_rad, row.w};
    if (fail_at_ == obs.slot) {
      if (fault_ == "throw") throw std::runtime_error("example failure");
      if (fault_ == "nan") c.q_m.z() = std::nan("");
      if (fault_ == "out_of_range") c.phi_rad.x() = 10.0;
      if (fault_ == "beam_size") c.w.resize(c.w.size() + 1);
    }
    return c;
  }

  double beam_norm_;
  std::uint64_t seed_ = 1;
  std::optional<uavsec::Plan> init_;
  uavsec::Plan plan_;
  std::vector<uavsec::PlannerIteration> iterations_;
};

uavsec::Planner* Create(const uavsec::PlannerOptions* options) {
  double norm = 0.5;
  int fail_at = 0;
  std::string fault = "throw";
  for (const auto& [key, value] : *options) {
    if (key == "beam_norm") {
      norm = std::stod(value);
    } else if (key == "fail_at") {
      fail_at = std::stoi(value);
    } else if (key == "fault") {
      if (value != "throw" && value != "nan" && value != "out_of_range" && value != "beam_size") {
        throw std::invalid_argument("option fault: '" + value + "' is not one of throw, nan, out_of_range, beam_size");
      }
      fault = value;
    } else {
      throw std::invalid_argument("unknown option '" + key + "' (valid: beam_norm, fail_at, fault)");
    }
  }
  auto* p = new ExamplePlanner(norm);
  p->fail_at_ = fail_at;
  p->fault_ = fault;
  return p;
}

void Destroy(uavsec::Planner* planner) { delete planner; }

const UavsecPluginV1 kPlugin = {UAVSEC_PLUGIN_ABI_VERSION, "example",
                                "direct path (or init=PLAN.csv's), MRT beam toward the nominal eve, its phase by "
                                "--seed; options beam_norm, fail_at, fault",
                                &Create, &Destroy};

}  // namespace

extern "C" const UavsecPluginV1* uavsec_plugin_v1(void) { return &kPlugin; }
