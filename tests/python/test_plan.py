"""Plan: numpy and plan-file round trips, exact; shapes checked."""

import numpy as np
import pytest

import uavsec
from conftest import run_cli


def random_arrays(rng, n=40, k=16):
    q = rng.normal(size=(n + 1, 3)) * 100
    phi = rng.normal(size=(n + 1, 3))
    w = rng.normal(size=(n, k)) + 1j * rng.normal(size=(n, k))
    t = np.arange(n + 1) * 0.7
    return q, phi, w, t


def test_numpy_round_trip_is_exact():
    rng = np.random.default_rng(7)
    for _ in range(20):
        q, phi, w, t = random_arrays(rng, n=int(rng.integers(1, 60)), k=int(rng.integers(1, 20)))
        p = uavsec.Plan(q, phi, w, t)
        assert np.array_equal(p.q, q) and np.array_equal(p.phi, phi)
        assert np.array_equal(p.w, w) and np.array_equal(p.t, t)
        assert p.num_slots == q.shape[0] - 1 and p.num_elements == w.shape[1]
    # Lists and other dtypes are taken as numbers; no times means n dt later.
    p = uavsec.Plan([[0, 0, 50], [1, 0, 50]], [[0, 0, 0], [0, 0, 0]], [[1, 0]])
    assert p.t is None and p.w.dtype == np.complex128


def test_csv_round_trip_is_exact(tmp_path, paper):
    rng = np.random.default_rng(3)
    q, phi, w, t = random_arrays(rng)
    p = uavsec.Plan(q, phi, w, t)
    p.to_csv(str(tmp_path / "a.csv"))
    back = uavsec.Plan.from_csv(str(tmp_path / "a.csv"))
    assert back == p
    assert np.array_equal(back.q, q) and np.array_equal(back.w, w) and np.array_equal(back.t, t)
    # A file the CLI wrote comes back byte for byte (its origin line with the scenario).
    run_cli("run", "--planner", "direct", "--quiet", "--bound-only", "--out", tmp_path / "run")
    text = (tmp_path / "run" / "plan.csv").read_text()
    (tmp_path / "cli.csv").write_text(text)
    plan = uavsec.Plan.from_csv(str(tmp_path / "cli.csv"), paper)
    assert np.abs(plan.w).max() > 0
    assert plan.to_csv_text(paper) == text
    plan.to_csv(str(tmp_path / "again.csv"), paper)
    assert (tmp_path / "again.csv").read_text() == text
    assert uavsec.Plan.from_csv(str(tmp_path / "cli.csv")) == plan  # the shape read from the file


def test_times_default_to_n_dt(paper, direct_plan):
    p = uavsec.Plan(direct_plan.q, direct_plan.phi, direct_plan.w)
    assert p.t is None
    assert p.to_csv_text(paper) == direct_plan.to_csv_text(paper)
    with pytest.raises(ValueError, match="give the scenario"):
        p.to_csv_text()


@pytest.mark.parametrize("q,phi,w,message", [
    (np.zeros((41, 2)), np.zeros((41, 3)), np.zeros((40, 16)), r"q must be \(N\+1\) x 3.*\(41, 2\)"),
    (np.zeros((41, 3)), np.zeros((40, 3)), np.zeros((40, 16)), r"phi must be \(N\+1\) x 3 = \(41, 3\).*\(40, 3\)"),
    (np.zeros((41, 3)), np.zeros((41, 3)), np.zeros((41, 16)), r"w must be N x K = \(40, K\).*\(41, 16\)"),
    (np.zeros((1, 3)), np.zeros((1, 3)), np.zeros((0, 16)), r"N >= 1"),
])
def test_shapes_are_checked(q, phi, w, message):
    with pytest.raises(ValueError, match=message):
        uavsec.Plan(q, phi, w)


def test_times_given_must_be_numbers(direct_plan):
    t = np.arange(41.0)
    t[7] = np.nan  # NaN is not "no time": it is refused, not replaced by n dt
    with pytest.raises(ValueError, match=r"t\[7\] = nan: times must be finite"):
        uavsec.Plan(direct_plan.q, direct_plan.phi, direct_plan.w, t)


def test_paths_may_be_pathlib(tmp_path, paper, direct_plan):
    direct_plan.to_csv(tmp_path / "p.csv", paper)
    assert uavsec.Plan.from_csv(tmp_path / "p.csv", paper) == direct_plan
    (tmp_path / "s.yaml").write_text(paper.to_yaml())
    assert uavsec.Scenario.load(tmp_path / "s.yaml") == paper


def test_bad_plan_files_raise_the_cli_message(tmp_path, paper, direct_plan):
    text = direct_plan.to_csv_text(paper).replace("phi_x", "phix")
    (tmp_path / "bad.csv").write_text(text)
    with pytest.raises(ValueError) as e:
        uavsec.Plan.from_csv(str(tmp_path / "bad.csv"), paper)
    p = run_cli("eval", tmp_path / "bad.csv", check=False)
    assert p.returncode == 2
    assert str(e.value).splitlines()[0] in p.stderr
    assert "phix" in str(e.value)
