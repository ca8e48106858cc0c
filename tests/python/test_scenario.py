"""Scenario: load, paper, from_dict, to_dict, replace; the CLI's validation and messages."""

import pytest

import uavsec
from conftest import SOURCE, run_cli


def test_paper_equals_the_committed_file(paper):
    # scenarios/paper.yaml is the built-in scenario written out (its test in the CLI suite).
    assert uavsec.Scenario.load(str(SOURCE / "scenarios" / "paper.yaml")) == paper
    assert paper.num_slots == 40 and paper.num_elements == 16 and paper.dt_s == 1.0


def test_dict_round_trip_is_exact(paper):
    d = paper.to_dict()
    assert d["jammer"]["power_w"] == 10.0 and d["mission"]["end_m"] == [300.0, 0.0, 50.0]
    again = uavsec.Scenario.from_dict(d)
    assert again == paper
    assert again.to_yaml() == paper.to_yaml()
    assert again.fingerprint == paper.fingerprint


def test_from_dict_takes_numpy_values(paper):
    import numpy as np
    d = paper.to_dict()
    d["user"]["position_m"] = np.array([90.0, 150.0, 0.0])
    d["jammer"]["nx"] = np.int64(3)
    s = uavsec.Scenario.from_dict(d)
    assert s.to_dict()["user"]["position_m"] == [90.0, 150.0, 0.0] and s.num_elements == 12


def test_replace_matches_the_cli_set(paper, tmp_path):
    s = paper.replace(**{"jammer.power_w": 5, "eve.nominal_position_m[0]": 120.5})
    assert s.to_dict()["jammer"]["power_w"] == 5.0
    assert s.to_dict()["eve"]["nominal_position_m"][0] == 120.5
    assert paper.to_dict()["jammer"]["power_w"] == 10.0  # the original is unchanged
    shown = run_cli("scenario", "show", "--set", "jammer.power_w=5", "--set", "eve.nominal_position_m[0]=120.5").stdout
    assert uavsec.Scenario._from_text(shown, "uavsec scenario show").fingerprint == s.fingerprint  # every key but the name
    assert paper.replace({"mission.num_slots": 20}).num_slots == 20
    assert paper.replace(**{"mission.start_m": [-90, 0, 50]}).to_dict()["mission"]["start_m"] == [-90.0, 0.0, 50.0]


@pytest.mark.parametrize("key,value,cli_value", [
    ("jammer.power_w", -5, "-5"),
    ("jammer.powr_w", 5, "5"),
    ("jammer.nx", 2.5, "2.5"),
    ("mission.flight_time_s", 5, "5"),
])
def test_replace_errors_carry_the_cli_message(paper, key, value, cli_value):
    with pytest.raises(ValueError) as e:
        paper.replace(**{key: value})
    p = run_cli("scenario", "show", "--set", f"{key}={cli_value}", check=False)
    assert p.returncode == 2
    # "uavsec: <source>: --set K=V: <detail>" from the CLI, "<source>: replace K=V: <detail>" here.
    setting = f"{key}={cli_value}: "
    assert str(e.value).split(setting, 1)[1] == p.stderr.strip().split(setting, 1)[1]
    assert str(e.value).startswith(f"{paper.source}: replace {setting}")


def test_bad_files_raise_the_cli_message(tmp_path, paper):
    bad = tmp_path / "bad.yaml"
    bad.write_text(paper.to_yaml().replace("nx: 4", "nxx: 4"))
    with pytest.raises(ValueError) as e:
        uavsec.Scenario.load(str(bad))
    p = run_cli("scenario", "check", bad, check=False)
    assert p.returncode == 2
    first = str(e.value).splitlines()[0]
    assert first.startswith(f"{bad}:") and "unknown key 'jammer.nxx'; did you mean 'jammer.nx'?" in first
    assert first in p.stderr
    with pytest.raises(ValueError, match="cannot open scenario file"):
        uavsec.Scenario.load(str(tmp_path / "missing.yaml"))


def test_from_dict_errors_name_the_key(paper):
    d = paper.to_dict()
    del d["radio"]["frequency_hz"]
    with pytest.raises(ValueError, match="frequency_hz"):
        uavsec.Scenario.from_dict(d)
    with pytest.raises(ValueError, match="a dict is expected"):
        uavsec.Scenario.from_dict([1, 2])
