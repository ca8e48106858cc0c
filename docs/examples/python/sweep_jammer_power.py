"""SEE against the jamming power, two planners, with a plot (docs/python.md)."""

import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import uavsec

out = sys.argv[1] if len(sys.argv) > 1 else "sweep_jammer_power.png"
s = uavsec.Scenario.paper()
r = uavsec.sweep(s, "jammer.power_w=1:30:log5", planners=["direct", "straight"], worst_case=False)
t = r["table"]
for name in ("direct", "straight"):
    rows = t["planner"] == name
    plt.semilogx(t["jammer.power_w"][rows], t["see_bound_bit_per_hz_per_j"][rows], "o-", label=name)
plt.xlabel("P_J [W]"), plt.ylabel("SEE by the bound [bit/Hz/J]"), plt.legend()
plt.savefig(out)
print("wrote", out)
