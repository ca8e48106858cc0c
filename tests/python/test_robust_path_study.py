"""bench/robust_path_study.py (docs/results.md, "Over all paths, slot by
slot"): its dynamic programme finds the best path through a map, and its
one-slot values are the module's own numbers."""

import importlib.util
import math

import numpy as np
import pytest

import uavsec
from conftest import SOURCE

spec = importlib.util.spec_from_file_location("robust_path_study", SOURCE / "bench" / "robust_path_study.py")
study = importlib.util.module_from_spec(spec)
spec.loader.exec_module(study)

MAP = SOURCE / "docs" / "figures" / "robust_path_study" / "paper_map_20m.txt"


def path_see(table, scenario, q):
    """The SEE the programme's model gives a path q (q_I first): its map
    values bilinear, propulsion exact, no rotation energy."""
    xs, ys = np.unique(table[:, 0]), np.unique(table[:, 1])
    grid = {}
    for col in (2, 3):
        g = np.full((len(xs), len(ys)), np.nan)
        for r in table:
            g[np.searchsorted(xs, r[0]), np.searchsorted(ys, r[1])] = r[col]
        grid[col] = g
    m = scenario["mission"]
    dt = m["flight_time_s"] / m["num_slots"]
    sec = study.bilinear(xs, ys, grid[2], q[1:, 0], q[1:, 1])
    etx = study.bilinear(xs, ys, grid[3], q[1:, 0], q[1:, 1])
    v = np.linalg.norm(np.diff(q, axis=0), axis=1) / dt
    return sec.sum() * dt / (study.propulsion_w(scenario["propulsion"], v).sum() * dt + etx.sum())


def test_the_best_path_is_a_flyable_path_no_worse_than_the_straight_line():
    table = np.loadtxt(MAP)
    scenario = uavsec.Scenario.paper().to_dict()
    m = scenario["mission"]
    see, secrecy, energy, q = study.best_path(table, scenario, 5.0)
    assert q.shape == (m["num_slots"] + 1, 2)
    assert np.allclose(q[0], m["start_m"][:2]) and np.allclose(q[-1], m["end_m"][:2])
    dt = m["flight_time_s"] / m["num_slots"]
    assert np.all(np.linalg.norm(np.diff(q, axis=0), axis=1) <= m["max_speed_mps"] * dt + 1e-9)
    # Its reported SEE is the SEE of its path, recomputed here.
    assert see == pytest.approx(path_see(table, scenario, q), rel=1e-12)
    assert see == pytest.approx(secrecy / energy, rel=1e-12)
    # The straight line at constant speed is one of the paths it searched.
    straight = np.linspace(m["start_m"][:2], m["end_m"][:2], m["num_slots"] + 1)
    assert see > path_see(table, scenario, straight)
    # And every path one lattice step off its own at one slot is no better.
    for n in range(1, m["num_slots"]):
        for d in ((5, 0), (-5, 0), (0, 5), (0, -5)):
            moved = q.copy()
            moved[n] += d
            steps = np.linalg.norm(np.diff(moved, axis=0), axis=1)
            if np.all(steps <= m["max_speed_mps"] * dt + 1e-9) and -60 <= moved[n, 1] <= 160:
                assert path_see(table, scenario, moved) <= see * (1 + 1e-12)
    # docs/results.md's figure for this map and lattice.
    assert see == pytest.approx(0.043313, abs=5e-7)


def test_a_map_value_is_the_one_slot_plan_of_the_module():
    scenario = uavsec.Scenario.paper().to_dict()
    study._init(scenario)
    x, y, sec, etx, px, pz = study.slot_value((300.0, 0.0))
    assert (x, y) == (300.0, 0.0)
    # At q_F the robust block keeps the eve at 4.90 bit/s/Hz of the user's 9.79
    # (docs/results.md), with the full jamming power for the slot.
    assert sec == pytest.approx(4.90, abs=0.02)
    assert etx == pytest.approx(scenario["jammer"]["power_w"] * 1.0, rel=1e-3)
    assert (px, pz) in study.STARTS
    # The committed 20 m map holds the same number at q_F.
    table = np.loadtxt(MAP)
    row = table[(table[:, 0] == 300.0) & (table[:, 1] == 0.0)][0]
    assert row[2] == pytest.approx(sec, abs=1e-4)
    assert not math.isnan(row[3])
