"""A planner written in Python: the direct plan with its beams scaled down,
compared with the built-in planners (docs/python.md)."""

import uavsec


class ScaledDirect(uavsec.Planner):
    name = "scaled-direct"

    def __init__(self, scale):
        self.scale = scale

    def start(self, scenario):  # once per mission: plan here
        self.plan = uavsec.plan(scenario, "direct")["plan"]

    def command(self, obs):  # slot obs.slot's (q, phi, w)
        n = obs.slot
        return self.plan.q[n], self.plan.phi[n], self.scale * self.plan.w[n - 1]


s = uavsec.Scenario.paper()
c = uavsec.compare(s, ["direct", ScaledDirect(0.8), "straight"])
t = c["table"]
for i, name in enumerate(t["planner"]):
    print("%-14s SEE bound %.6f  worst case %.6f  transmit %.1f J" % (
        name, t["see_bound_bit_per_hz_per_j"][i], t["see_worst_bit_per_hz_per_j"][i], t["transmit_energy_j"][i]))
