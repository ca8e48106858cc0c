"""plan() and fly() for every registered planner; Python planners beside
them in fly, compare and montecarlo; failures reported with the slot."""

import numpy as np
import pytest

import uavsec
from conftest import cli_json, run_cli

# robust in full takes minutes (docs/performance.md): one short loop here.
QUICK = {"robust": {"worst_iterations": 1, "robust_rounds": 2, "robust_joint_rounds": 1}}


def test_every_registered_planner_plans_and_flies(paper):
    names = list(uavsec.planners())
    assert names == sorted(names) and {"proposed", "robust", "direct", "straight"} <= set(names)
    for name in names:
        r = uavsec.plan(paper, name, QUICK.get(name), worst_case=True)
        plan = r["plan"]
        assert isinstance(plan, uavsec.Plan) and plan.num_slots == 40 and plan.num_elements == 16
        scored = uavsec.evaluate(paper, plan)  # the plan is valid: it is scored
        assert scored["totals"]["see_bound_bit_per_hz_per_j"] == r["totals"]["see_bound_bit_per_hz_per_j"]
        history = r["iterations"]
        if name == "straight":
            assert len(history["iteration"]) == 0
        else:
            assert history["iteration"][0] == 0 and len(history["iteration"]) >= 2
            key = "see_worst_bit_per_hz_per_j" if name == "robust" else "see_bound_bit_per_hz_per_j"
            assert np.all(np.diff(history[key]) >= 0), name  # the AO loop never lowers its objective
        flown = uavsec.fly(paper, plan)
        assert flown["status"] == "ok" and flown["commanded"] == plan
        assert flown["summary"]["planned"] == scored["totals"]


def test_plan_matches_uavsec_run(tmp_path, paper):
    run_cli("run", "--planner", "proposed", "--option", "max_iterations=3", "--quiet", "--bound-only",
            "--out", tmp_path / "run")
    r = uavsec.plan(paper, "proposed", {"max_iterations": 3})
    assert r["plan"] == uavsec.Plan.from_csv(str(tmp_path / "run" / "plan.csv"), paper)
    f = uavsec.fly(paper, "proposed", {"max_iterations": 3}, worst_case=False)
    summary = cli_json(tmp_path / "run" / "summary.json")
    assert f["summary"]["planned"] == summary["planned"] and f["summary"]["flown"] == summary["flown"]
    slots = f["slots"]
    cli = uavsec.columns((tmp_path / "run" / "slots.csv").read_text())
    for k in cli:
        assert np.array_equal(slots[k], cli[k], equal_nan=True), k


def test_init_takes_a_plan(paper, direct_plan):
    a = uavsec.plan(paper, "proposed", {"init": direct_plan, "max_iterations": 1})
    assert a["iterations"]["see_bound_bit_per_hz_per_j"][0] == uavsec.evaluate(
        paper, direct_plan, worst_case=False)["totals"]["see_bound_bit_per_hz_per_j"]


def test_bad_planner_input_raises_the_cli_message(paper, direct_plan):
    with pytest.raises(ValueError) as e:
        uavsec.plan(paper, "propsed")
    p = run_cli("run", "--planner", "propsed", "--out", "/nonexistent/x", check=False)
    assert p.returncode == 2 and str(e.value) in p.stderr
    with pytest.raises(ValueError) as e:
        uavsec.plan(paper, "proposed", {"objective": "best"})
    p = run_cli("run", "--planner", "proposed", "--option", "objective=best", "--out", "/nonexistent/x", check=False)
    assert p.returncode == 2 and str(e.value) in p.stderr and "bound" in str(e.value)
    with pytest.raises(ValueError, match="has no option 'init'"):
        uavsec.plan(paper, "straight", {"init": direct_plan})
    with pytest.raises(ValueError, match="registered planner's name"):
        uavsec.plan(paper, 42)


class Nudge(uavsec.Planner):
    """The direct plan, its beams scaled: a planner written in Python."""
    name = "nudge"

    def __init__(self, scale):
        self.scale = scale
        self.starts = 0

    def start(self, scenario):
        self.starts += 1
        self.base = uavsec.plan(scenario, "direct")["plan"]

    def command(self, obs):
        n = obs.slot
        return self.base.q[n], self.base.phi[n], self.base.w[n - 1] * self.scale


def test_a_python_planner_flies_and_compares(paper, direct_plan):
    nudge = Nudge(1.0)
    f = uavsec.fly(paper, nudge)
    assert f["commanded"] == direct_plan and nudge.starts == 1
    c = uavsec.compare(paper, ["direct", Nudge(0.5)], worst_case=True)
    table = c["table"]
    assert list(table["planner"]) == ["direct", "nudge"] and list(table["status"]) == ["ok", "ok"]
    # Half the amplitude: a quarter of direct's transmit energy.
    assert table["transmit_energy_j"][1] == pytest.approx(table["transmit_energy_j"][0] / 4, rel=1e-12)
    assert c["runs"]["nudge"]["summary"]["planner"]["plugin"] == "<python>"


def test_a_python_planners_exception_is_reported_with_the_slot(paper, direct_plan):
    class Failing(uavsec.Planner):
        def command(self, obs):
            if obs.slot == 3:
                raise ZeroDivisionError("no beam in slot three")
            return direct_plan.q[obs.slot], direct_plan.phi[obs.slot], direct_plan.w[obs.slot - 1]

    with pytest.raises(uavsec.PlannerError) as e:
        uavsec.fly(paper, Failing())
    assert "planner 'Failing', slot 3: ZeroDivisionError: no beam in slot three" in str(e.value)
    assert e.value.result["failed_slot"] == 3 and e.value.result["commanded"].num_slots == 2
    c = uavsec.compare(paper, ["direct", Failing()])  # recorded; the others still run
    assert not c["all_ok"] and list(c["table"]["status"]) == ["ok", "failed"]

    class WrongShape(uavsec.Planner):
        def command(self, obs):
            return direct_plan.q[obs.slot], direct_plan.phi[obs.slot], np.zeros(3)

    with pytest.raises(uavsec.PlannerError, match="slot 1"):
        uavsec.fly(paper, WrongShape())


def test_a_python_planner_replans_in_montecarlo(paper):
    m = uavsec.montecarlo(paper, ["direct", Nudge(1.0)], samples=4, mode="replan", threads=0)
    trials = m["trials"]
    # The same plan as direct in every trial (Nudge replans direct against the estimate).
    assert np.array_equal(trials["see_bit_per_hz_per_j.direct"], trials["see_bit_per_hz_per_j.nudge"])
    with pytest.raises(ValueError, match="threads=1"):
        uavsec.montecarlo(paper, [Nudge(1.0)], samples=4, mode="replan", threads=2)


def test_an_infeasible_command_is_the_planners_failure(paper, direct_plan):
    class TooFar(uavsec.Planner):
        def command(self, obs):  # 100 m off the line in slot 1: over V_max dt
            return direct_plan.q[obs.slot] + [0.0, 100.0, 0.0], direct_plan.phi[obs.slot], direct_plan.w[obs.slot - 1]

    with pytest.raises(uavsec.PlannerError) as e:
        uavsec.fly(paper, TooFar())
    assert e.value.result["status"] == "infeasible command" and e.value.result["failed_slot"] == 1
    assert "speed" in str(e.value)


def test_ctrl_c_in_a_python_planner_ends_the_whole_call(paper):
    class Interrupted(uavsec.Planner):
        calls = 0

        def command(self, obs):
            Interrupted.calls += 1
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        uavsec.fly(paper, Interrupted())
    # 50 replanned trials: the first one's interrupt ends them all.
    with pytest.raises(KeyboardInterrupt):
        uavsec.montecarlo(paper, [Interrupted()], samples=50, mode="replan")
    with pytest.raises(KeyboardInterrupt):
        uavsec.compare(paper, [Interrupted(), "straight"])
    assert Interrupted.calls == 3
