"""Score a plan made in numpy: the straight line, the panel fixed, a
broadside jamming beam at full power (docs/python.md)."""

import numpy as np

import uavsec

s = uavsec.Scenario.paper()
d = s.to_dict()
n, k = s.num_slots, s.num_elements
t = np.linspace(0.0, 1.0, n + 1)[:, None]
q = (1 - t) * np.array(d["mission"]["start_m"]) + t * np.array(d["mission"]["end_m"])  # (N+1) x 3
phi = np.zeros((n + 1, 3))
w = np.full((n, k), 1 / np.sqrt(k), dtype=complex)  # |w| = 1: full power, broadside
r = uavsec.evaluate(s, uavsec.Plan(q, phi, w))
print("SEE by the bound %.6f, worst case %.6f bit/Hz/J" % (r["totals"]["see_bound_bit_per_hz_per_j"],
                                                          r["totals"]["see_worst_bit_per_hz_per_j"]))
worst = r["slots"]["rate_eve_worst_bps_per_hz"]
x, y, _ = r["slots"]["worst_eve_position_m"][worst.argmax()]
print("the eve hears most in slot %d: %.3f bit/s/Hz at (%.1f, %.1f)" % (worst.argmax() + 1, worst.max(), x, y))
