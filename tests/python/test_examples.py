"""docs/examples/python/: the examples of docs/python.md run as written."""

import os
import subprocess
import sys

import pytest

from conftest import SOURCE

EXAMPLES = SOURCE / "docs" / "examples" / "python"


@pytest.mark.parametrize("name,expect", [
    ("score_numpy_plan.py", "SEE by the bound"),
    ("sweep_jammer_power.py", "wrote"),
    ("python_planner.py", "scaled-direct"),
])
def test_example_runs(tmp_path, name, expect):
    out = tmp_path / "figure.png"
    p = subprocess.run([sys.executable, str(EXAMPLES / name), str(out)], capture_output=True, text=True,
                       cwd=tmp_path, env=os.environ)
    assert p.returncode == 0, p.stderr
    assert expect in p.stdout
    if name == "sweep_jammer_power.py":
        assert out.stat().st_size > 0
