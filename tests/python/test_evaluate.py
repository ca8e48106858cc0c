"""evaluate() against `uavsec eval --json`: the same numbers to the last
digit (both print doubles in round-trip form), bound, worst case and
certificate; an invalid plan raises with the CLI's violations."""

import numpy as np
import pytest

import uavsec
from conftest import SOURCE, cli_json, run_cli


def assert_same_as_cli(ours, cli):
    assert ours["valid"] == cli["valid"] and ours["violations"] == cli["violations"]
    assert ours["totals"] == cli["totals"]  # dict equality of floats: exact
    slots = ours["slots"]
    assert len(slots["n"]) == len(cli["slots"]) and set(slots) == set(cli["slots"][0])
    for key in cli["slots"][0]:
        column = slots[key]
        want = [s[key] for s in cli["slots"]]
        if key == "worst_eve_position_m":
            want = np.array([[np.nan if v is None else v for v in p] for p in want])
            assert np.array_equal(column, want, equal_nan=True)
        else:
            values = [None if (isinstance(v, float) and np.isnan(v)) else v for v in column.tolist()]
            assert values == want, key


@pytest.mark.parametrize("plan_file,scenario_file,flags", [
    ("docs/figures/paper_plans/robust.csv", "scenarios/paper.yaml", ["--certify"]),
    ("docs/figures/paper_plans/robust.csv", "scenarios/paper.yaml", ["--bound-only"]),
    ("docs/figures/urban_plans/proposed.csv", "scenarios/urban.yaml", []),
])
def test_evaluate_equals_cli_eval_json(tmp_path, plan_file, scenario_file, flags):
    scenario = uavsec.Scenario.load(str(SOURCE / scenario_file))
    plan = uavsec.Plan.from_csv(str(SOURCE / plan_file), scenario)
    run_cli("eval", SOURCE / scenario_file, SOURCE / plan_file, "--json", tmp_path / "e.json", *flags)
    cli = cli_json(tmp_path / "e.json")
    ours = uavsec.evaluate(scenario, plan, worst_case="--bound-only" not in flags, certify="--certify" in flags)
    assert_same_as_cli(ours, cli)
    if "--certify" in flags:
        t = ours["totals"]
        assert t["see_certified_bit_per_hz_per_j"] <= t["see_worst_bit_per_hz_per_j"]


def test_a_plan_made_in_numpy_is_scored(paper, direct_plan):
    # The direct plan with half the beam: a valid plan made in numpy (times n dt).
    p = uavsec.Plan(direct_plan.q, direct_plan.phi, direct_plan.w * 0.5)
    r = uavsec.evaluate(paper, p)
    full = uavsec.evaluate(paper, direct_plan)
    assert r["valid"]
    # Half the amplitude is a quarter of the transmit energy, slot by slot.
    assert np.allclose(r["slots"]["transmit_energy_j"], full["slots"]["transmit_energy_j"] / 4, rtol=1e-12)
    assert r["slots"]["worst_eve_position_m"].shape == (40, 3)


def test_an_invalid_plan_raises_with_its_violations(tmp_path, paper, direct_plan):
    q = direct_plan.q.copy()
    q[10] += [40.0, 0.0, 0.0]  # two steps over V_max dt
    bad = uavsec.Plan(q, direct_plan.phi, direct_plan.w)
    with pytest.raises(uavsec.InvalidPlanError) as e:
        uavsec.evaluate(paper, bad)
    assert isinstance(e.value, ValueError)
    bad.to_csv(str(tmp_path / "bad.csv"), paper)
    p = run_cli("eval", tmp_path / "bad.csv", "--json", tmp_path / "bad.json", check=False)
    assert p.returncode == 3
    cli = cli_json(tmp_path / "bad.json")
    assert e.value.violations == cli["violations"] and len(cli["violations"]) >= 2
    # The message lists them as the CLI does.
    for line in str(e.value).splitlines()[1:]:
        assert line in p.stderr


def test_bad_options_raise(paper, direct_plan):
    with pytest.raises(ValueError, match="certify=True needs worst_case=True"):
        uavsec.evaluate(paper, direct_plan, worst_case=False, certify=True)
    with pytest.raises(ValueError, match=r"certify_gap = -1: must be a number > 0"):
        uavsec.evaluate(paper, direct_plan, certify=True, certify_gap=-1.0)
    with pytest.raises(ValueError, match=r"certify_budget = 0: must be >= 1"):
        uavsec.evaluate(paper, direct_plan, certify=True, certify_budget=0)
    with pytest.raises(TypeError):
        uavsec.evaluate(paper, "not a plan")
