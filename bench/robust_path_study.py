#!/usr/bin/env python3
"""How high can a plan's worst-case SEE go on this scenario, over ALL paths?
(issue 12, docs/results.md "The price of robustness"). Never run by the tests.

1. A map of what one slot can do at each UAV position: over a grid of
   positions, a one-slot hover mission at that position, planned by `direct`
   with objective=worst (the robust block over the panel angles and the beam,
   from a few starting orientations, the best kept). Its secrecy s(q) by the
   worst case over the disk and its jamming energy e(q).
2. The best path through that map: Dinkelbach on the SEE, each step a
   dynamic programme over paths on an h-metre lattice from q_I to q_F in N
   slots of at most V_max dt, maximizing sum_n [s(q_n) - lam e(q_n)] -
   lam sum_n P(v_n) dt (P the rotary-wing propulsion power, s and e
   bilinear in the map).

The programme treats every slot on its own: it drops the rate limit of the
panel between slots and the rotation energy (both only flatter the result),
and its per-slot optima come from a local solver (a few starts). So its
value is an estimate of the best worst-case SEE any plan has, not a proven
bound: what a global path search on top of the robust block could reach.

    PYTHONPATH=build/python python3 bench/robust_path_study.py            # paper, 20 m map, ~5 min on 2 cores
    PYTHONPATH=build/python python3 bench/robust_path_study.py --map-step 10 --y -20 140 --threads 1
    PYTHONPATH=build/python python3 bench/robust_path_study.py --load map.txt --lattice 2.5
"""

import argparse
import json
import multiprocessing
import sys

import numpy as np

import uavsec

STARTS = [(0.0, 0.0), (1.0, 1.0), (1.0, -1.0)]  # (phi_x, phi_z) the one-slot plans start from [rad]


def propulsion_w(p, v):
    """Paper eq. 9 (models/propulsion.cpp)."""
    v2 = v * v
    x = v2 / (2.0 * p["v0_mps"] ** 2)
    blade = p["p0_w"] * (1.0 + 3.0 * v2 / p["u_tip_sq_m2_per_s2"])
    induced = p["p1_w"] * np.sqrt(1.0 / (np.hypot(1.0, x) + x))
    parasite = 0.5 * p["drag_ratio"] * p["air_density_kg_per_m3"] * p["rotor_solidity"] * p["rotor_disc_area_m2"] * v2 * v
    return blade + induced + parasite


_BASE = None


def _init(base):
    global _BASE
    _BASE = base


def slot_value(q, lam=0.0434):
    """(x, y, s, e, phi_x0, phi_z0): the best one-slot plan at q over STARTS,
    ranked by s - lam e."""
    x, y = q
    best = None
    for px, pz in STARTS:
        d = json.loads(json.dumps(_BASE))
        d["mission"]["start_m"] = [x, y, d["mission"]["altitude_m"]]
        d["mission"]["end_m"] = [x, y, d["mission"]["altitude_m"]]
        d["mission"]["flight_time_s"] = d["mission"]["flight_time_s"] / d["mission"]["num_slots"]
        d["mission"]["num_slots"] = 1
        d.setdefault("ma_rotation", {})["initial_angles_rad"] = [px, 0.0, pz]
        s = uavsec.Scenario.from_dict(d)
        try:
            r = uavsec.plan(s, "direct", {"objective": "worst"})
        except (ValueError, RuntimeError):
            continue  # e.g. a position inside a keep-out
        ev = uavsec.evaluate(s, r["plan"])
        sec = float(ev["slots"]["secrecy_rate_worst_bps_per_hz"][0])
        etx = float(ev["slots"]["transmit_energy_j"][0])
        if best is None or sec - lam * etx > best[2] - lam * best[3]:
            best = (x, y, sec, etx, px, pz)
    return best if best is not None else (x, y, np.nan, np.nan, np.nan, np.nan)


def bilinear(xs, ys, values, X, Y):
    """values (on the grid xs x ys) at the points X, Y inside it."""
    i = np.clip(np.searchsorted(xs, X, side="right") - 1, 0, len(xs) - 2)
    j = np.clip(np.searchsorted(ys, Y, side="right") - 1, 0, len(ys) - 2)
    tx = (X - xs[i]) / (xs[i + 1] - xs[i])
    ty = (Y - ys[j]) / (ys[j + 1] - ys[j])
    return ((1 - tx) * (1 - ty) * values[i, j] + tx * (1 - ty) * values[i + 1, j] + (1 - tx) * ty * values[i, j + 1]
            + tx * ty * values[i + 1, j + 1])


def best_path(table, scenario, lattice_m):
    """Dinkelbach + dynamic programming over lattice paths (see the file comment)."""
    m = scenario["mission"]
    xs, ys = np.unique(table[:, 0]), np.unique(table[:, 1])

    def grid(col):
        g = np.full((len(xs), len(ys)), np.nan)
        for r in table:
            g[np.searchsorted(xs, r[0]), np.searchsorted(ys, r[1])] = r[col]
        return g

    sec_map, etx_map = grid(2), grid(3)
    gx = np.arange(xs[0], xs[-1] + 1e-9, lattice_m)
    gy = np.arange(ys[0], ys[-1] + 1e-9, lattice_m)
    X, Y = np.meshgrid(gx, gy, indexing="ij")
    sec = bilinear(xs, ys, sec_map, X, Y)
    etx = bilinear(xs, ys, etx_map, X, Y)
    sec[np.isnan(sec)] = -1e9  # unplannable positions are never visited
    etx[np.isnan(etx)] = 0.0
    n_slots = m["num_slots"]
    dt = m["flight_time_s"] / n_slots
    reach = m["max_speed_mps"] * dt
    k = int(reach // lattice_m)
    steps = [(i, j) for i in range(-k, k + 1) for j in range(-k, k + 1) if np.hypot(i, j) * lattice_m <= reach + 1e-9]
    cost = {o: propulsion_w(scenario["propulsion"], np.hypot(*o) * lattice_m / dt) * dt for o in steps}

    def at(q):
        i, j = int(round((q[0] - gx[0]) / lattice_m)), int(round((q[1] - gy[0]) / lattice_m))
        if abs(gx[i] - q[0]) > 1e-6 or abs(gy[j] - q[1]) > 1e-6:
            sys.exit(f"q = {q} is not on the {lattice_m} m lattice from ({gx[0]}, {gy[0]}): choose --lattice to fit")
        return i, j

    start, end = at(m["start_m"]), at(m["end_m"])
    lam = 0.0
    for _ in range(8):
        gain = sec - lam * etx
        value = np.full(X.shape, -np.inf)
        value[start] = 0.0
        back = []
        for _n in range(n_slots):
            best = np.full(X.shape, -np.inf)
            arg = np.zeros(X.shape, dtype=np.int32)
            for o, (di, dj) in enumerate(steps):
                a0, a1 = max(0, di), X.shape[0] + min(0, di)
                b0, b1 = max(0, dj), X.shape[1] + min(0, dj)
                cand = np.full(X.shape, -np.inf)
                cand[a0:a1, b0:b1] = value[a0 - di:a1 - di, b0 - dj:b1 - dj] - lam * cost[(di, dj)]
                better = cand > best
                best[better] = cand[better]
                arg[better] = o
            value = best + gain
            back.append(arg)
        path = [end]
        for n in range(n_slots, 0, -1):
            di, dj = steps[back[n - 1][path[-1]]]
            path.append((path[-1][0] - di, path[-1][1] - dj))
        path = path[::-1]
        secrecy = sum(sec[p] for p in path[1:]) * dt
        energy = sum(cost[(b[0] - a[0], b[1] - a[1])] for a, b in zip(path, path[1:])) + sum(etx[p] for p in path[1:])
        new = secrecy / energy
        if abs(new - lam) <= 1e-9 * new:
            lam = new
            break
        lam = new
    q = np.array([[gx[i], gy[j]] for i, j in path])
    return lam, secrecy, energy, q


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario", nargs="?", help="scenario YAML (default: the built-in paper scenario)")
    ap.add_argument("--map-step", type=float, default=20.0, help="map grid step [m] (default 20)")
    ap.add_argument("--x", type=float, nargs=2, default=None, help="map x range [m] (default: q_I.x to q_F.x)")
    ap.add_argument("--y", type=float, nargs=2, default=(-60.0, 160.0), help="map y range [m] (default -60 160)")
    ap.add_argument("--lattice", type=float, default=5.0, help="path lattice step [m] (default 5)")
    ap.add_argument("--threads", type=int, default=2, help="processes for the map (default 2)")
    ap.add_argument("--save", help="write the map (x y s e phi_x0 phi_z0 per line) to this file")
    ap.add_argument("--load", help="read a map written by --save instead of computing it")
    ap.add_argument("--path", help="write the best path (x y per slot, q_I first) to this file")
    a = ap.parse_args()
    s = uavsec.Scenario.load(a.scenario) if a.scenario else uavsec.Scenario.paper()
    base = s.to_dict()
    m = base["mission"]
    if a.load:
        table = np.loadtxt(a.load)
    else:
        x0, x1 = a.x if a.x else (m["start_m"][0], m["end_m"][0])
        pts = [(x, y) for x in np.arange(x0, x1 + 1e-9, a.map_step) for y in np.arange(a.y[0], a.y[1] + 1e-9, a.map_step)]
        with multiprocessing.Pool(a.threads, initializer=_init, initargs=(base,)) as pool:
            table = np.array(pool.map(slot_value, pts, chunksize=4))
    if a.save:
        np.savetxt(a.save, table, fmt="%.6f")
    see, secrecy, energy, q = best_path(table, base, a.lattice)
    if a.path:
        np.savetxt(a.path, q, fmt="%.3f")
    print(f"map: {len(table)} positions; best path on a {a.lattice:g} m lattice: worst-case SEE {see:.6f} bit/Hz/J "
          f"(secrecy {secrecy:.3f} bit/Hz, energy {energy:.1f} J without rotation)")
    print("path every 5 slots:", " ".join(f"({x:.0f}, {y:.0f})" for x, y in q[::5]))


if __name__ == "__main__":
    main()
