// An example planner plugin (docs/planners.md): flies the direct path and
// jams with the MRT beam toward the nominal eve at half power. Built by the
// tests and loaded with `uavsec run --plugin`.
#include "planners/direct_path.hpp"
#include "planners/straight_planner.hpp"
#include "planners/plugin_api.hpp"

namespace {

class ExamplePlanner final : public uavsec::Planner {
 public:
  explicit ExamplePlanner(double beam_norm) : Planner("example"), beam_norm_(beam_norm) {}

 private:
  void DoStart(const uavsec::Scenario& scenario) override {
    plan_ = uavsec::DirectPathPlan(scenario);
    for (int n = 1; n <= plan_.num_slots(); ++n) {
      plan_.rows[n].w = beam_norm_ * uavsec::EveMrtBeam(scenario, plan_.rows[n].q_m, plan_.rows[n].phi_rad);
    }
  }
  uavsec::SlotCommand DoCommand(const uavsec::Observation& obs) override {
    if (fail_at_ == obs.slot) throw std::runtime_error("example failure");
    const uavsec::PlanRow& row = plan_.rows.at(obs.slot);
    return {row.q_m, row.phi_rad, row.w};
  }

 public:
  int fail_at_ = 0;

 private:
  double beam_norm_;
  uavsec::Plan plan_;
};

uavsec::Planner* Create(const uavsec::PlannerOptions* options) {
  double norm = 0.5;
  int fail_at = 0;
  for (const auto& [key, value] : *options) {
    if (key == "beam_norm") {
      norm = std::stod(value);
    } else if (key == "fail_at") {
      fail_at = std::stoi(value);
    } else {
      throw std::invalid_argument("unknown option '" + key + "' (valid: beam_norm, fail_at)");
    }
  }
  auto* p = new ExamplePlanner(norm);
  p->fail_at_ = fail_at;
  return p;
}

void Destroy(uavsec::Planner* planner) { delete planner; }

const UavsecPluginV1 kPlugin = {UAVSEC_PLUGIN_ABI_VERSION, "example",
                                "direct path, MRT beam toward the nominal eve; options beam_norm, fail_at", &Create,
                                &Destroy};

}  // namespace

extern "C" const UavsecPluginV1* uavsec_plugin_v1(void) { return &kPlugin; }
