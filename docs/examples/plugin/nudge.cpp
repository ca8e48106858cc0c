// A planner plugin built outside uavsec's tree (docs/planners.md,
// "Plugins"): the direct path, jamming toward the eve's nominal position
// with the MRT beam at a share of the power budget (option power_share,
// default 0.5).
#include <cmath>
#include <stdexcept>
#include <string>

#include "planners/direct_path.hpp"
#include "planners/plugin_api.hpp"
#include "planners/straight_planner.hpp"

namespace {

class NudgePlanner final : public uavsec::Planner {
 public:
  explicit NudgePlanner(double power_share) : Planner("nudge"), power_share_(power_share) {}

 private:
  void DoStart(const uavsec::World& world) override {
    const uavsec::Scenario& s = world.scenario();
    plan_ = uavsec::DirectPathPlan(s);
    // EveMrtBeam has unit norm, the whole budget (transmit power P_J |w|^2).
    for (int n = 1; n <= plan_.num_slots(); ++n) {
      plan_.rows[n].w = std::sqrt(power_share_) * uavsec::EveMrtBeam(s, plan_.rows[n].q_m, plan_.rows[n].phi_rad);
    }
  }
  uavsec::SlotCommand DoCommand(const uavsec::Observation& o) override {
    const uavsec::PlanRow& r = plan_.rows.at(o.slot);
    return {r.q_m, r.phi_rad, r.w};
  }

  double power_share_;
  uavsec::Plan plan_;
};

uavsec::Planner* Create(const uavsec::PlannerOptions* options) {
  double share = 0.5;
  for (const auto& [key, value] : *options) {
    if (key != "power_share") throw std::invalid_argument("unknown option '" + key + "' (valid: power_share)");
    share = std::stod(value);
    if (!(share >= 0.0 && share <= 1.0)) throw std::invalid_argument("power_share=" + value + ": must be in [0, 1]");
  }
  return new NudgePlanner(share);
}

void Destroy(uavsec::Planner* p) { delete p; }

const UavsecPluginV1 kPlugin = {UAVSEC_PLUGIN_ABI_VERSION, "nudge",
                                "direct path, MRT jamming toward the nominal eve at a share of P_J (power_share)",
                                &Create, &Destroy};

}  // namespace

extern "C" const UavsecPluginV1* uavsec_plugin_v1(void) { return &kPlugin; }
