"""Shared fixtures of the Python module's tests (ctest runs each file:
tests/CMakeLists.txt, with PYTHONPATH at the build's python/ folder,
UAVSEC_CLI the uavsec binary of the same build, UAVSEC_SOURCE the tree)."""

import json
import os
import pathlib
import subprocess

import pytest

import uavsec

SOURCE = pathlib.Path(os.environ.get("UAVSEC_SOURCE", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("UAVSEC_CLI", str(SOURCE / "build-ci" / "uavsec"))


def run_cli(*args, cwd=None, check=True):
    """Runs the uavsec CLI; returns the CompletedProcess (text)."""
    p = subprocess.run([CLI, *map(str, args)], cwd=cwd, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"uavsec {' '.join(map(str, args))}: exit {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p


def cli_json(path):
    with open(path) as f:
        return json.load(f)


@pytest.fixture(scope="session")
def paper():
    return uavsec.Scenario.paper()


@pytest.fixture(scope="session")
def direct_plan(paper):
    return uavsec.plan(paper, "direct")["plan"]


@pytest.fixture(scope="session")
def robust_plan_path():
    return SOURCE / "docs" / "figures" / "paper_plans" / "robust.csv"
