"""compare, montecarlo and sweep: the same tables as the CLI's files."""

import numpy as np
import pytest

import uavsec
from conftest import cli_json, run_cli

TIMES = {"planning_time_s", "wall_time_s"}  # measured, not computed: they differ run to run


def test_compare_equals_cli_compare_csv(tmp_path, paper):
    planners = ["direct", "straight", "proposed"]
    opts = {"proposed": {"max_iterations": 2}}
    run_cli("compare", "--planners", ",".join(planners), "--option", "proposed:max_iterations=2", "--no-plots",
            "--quiet", "--out", tmp_path / "cli")
    cli = uavsec.columns((tmp_path / "cli" / "compare.csv").read_text())
    ours = uavsec.compare(paper, planners, opts, out=tmp_path / "py")
    assert set(ours["table"]) == set(cli)
    for k in cli:
        if k not in TIMES:
            assert np.array_equal(ours["table"][k], cli[k], equal_nan=cli[k].dtype.kind == "f"), k
    # out= writes the CLI's files too.
    assert (tmp_path / "py" / "compare.json").exists() and (tmp_path / "py" / "proposed" / "iterations.csv").exists()
    py_json = cli_json(tmp_path / "py" / "compare.json")
    assert [p["name"] for p in py_json["planners"]] == planners


def test_montecarlo_equals_cli_and_threads_do_not_matter(tmp_path, paper):
    run_cli("montecarlo", "--planners", "direct,straight", "--samples", "3000", "--no-plots", "--quiet",
            "--threads", "2", "--out", tmp_path / "cli")
    cli_summary = cli_json(tmp_path / "cli" / "montecarlo.json")
    cli_trials = uavsec.columns((tmp_path / "cli" / "trials.csv").read_text())
    for threads in (1, 2):
        m = uavsec.montecarlo(paper, ["direct", "straight"], samples=3000, threads=threads)
        assert m["summary"] == cli_summary
        for k in cli_trials:
            assert np.array_equal(m["trials"][k], cli_trials[k], equal_nan=cli_trials[k].dtype.kind == "f"), k
    none = uavsec.montecarlo(paper, ["direct"], samples=10, trials="none")
    assert none["trials"] is None and none["summary"]["samples"] == 10


def test_montecarlo_bad_input(paper):
    with pytest.raises(ValueError, match="valid: evaluate, replan"):
        uavsec.montecarlo(paper, ["direct"], mode="again")
    with pytest.raises(ValueError) as e:
        uavsec.montecarlo(paper, ["direct"], samples=0)
    p = run_cli("montecarlo", "--planners", "direct", "--samples", "0", "--out", "/nonexistent/x", check=False)
    assert p.returncode == 2 and str(e.value) in p.stderr and "samples" in str(e.value)
    with pytest.raises(ValueError, match="not in planners="):
        uavsec.montecarlo(paper, ["direct"], options={"proposed": {"max_iterations": 2}})
    with pytest.raises(ValueError, match="sigma_m applies to distribution=\"gaussian\" only"):
        uavsec.montecarlo(paper, ["direct"], sigma_m=10.0)
    g = uavsec.montecarlo(paper, ["direct"], samples=5, distribution="gaussian", sigma_m=10.0)
    assert g["summary"]["distribution"] == "gaussian sigma_m=10"


def test_a_planner_listed_twice_is_refused(paper):
    for call in (lambda: uavsec.compare(paper, ["direct", "direct"]),
                 lambda: uavsec.montecarlo(paper, ["direct", "direct"], samples=5),
                 lambda: uavsec.sweep(paper, "jammer.power_w=1,5", planners=["direct", "direct"])):
        with pytest.raises(ValueError, match="planner 'direct' listed twice"):
            call()
    # Options for a planner not listed are refused by all three alike.
    for call in (lambda: uavsec.compare(paper, ["direct"], options={"proposed": {"max_iterations": 2}}),
                 lambda: uavsec.sweep(paper, "jammer.power_w=1,5", planners=["direct"],
                                      options={"proposed": {"max_iterations": 2}})):
        with pytest.raises(ValueError, match="options for 'proposed', which is not in planners="):
            call()


def test_sweep_equals_cli_sweep_csv(tmp_path, paper):
    run_cli("sweep", "--vary", "jammer.power_w=1,5", "--planners", "direct,straight", "--quiet", "--out",
            tmp_path / "cli")
    cli = uavsec.columns((tmp_path / "cli" / "sweep.csv").read_text())
    ours = uavsec.sweep(paper, "jammer.power_w=1,5", planners=["direct", "straight"], threads=1)
    assert set(ours["table"]) == set(cli)
    for k in cli:
        assert np.array_equal(ours["table"][k], cli[k], equal_nan=cli[k].dtype.kind == "f"), k
    assert ours["json"] == {**cli_json(tmp_path / "cli" / "sweep.json")}
