"""docs/examples/python/: the examples of docs/python.md run as written and
print what the docs show, number by number to the solvers' accuracy (the
docs were made with the reference BLAS; another BLAS moves the planners'
results by up to 1e-5 relative: README, "BLAS and rounding")."""

import os
import re
import subprocess
import sys

import pytest

from conftest import SOURCE

EXAMPLES = SOURCE / "docs" / "examples" / "python"
DOC = (SOURCE / "docs" / "python.md").read_text()
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e-?\d+)?")


def shown_output(first_line_start):
    """The docs' code block whose first line starts with `first_line_start`."""
    blocks, current = [], None
    for line in DOC.splitlines(keepends=True):
        if line.startswith("```"):
            if current is None:
                current = [] if line.strip() == "```" else ["<" + line.strip("`\n") + ">"]
            else:
                blocks.append("".join(current))
                current = None
        elif current is not None:
            current.append(line)
    for block in blocks:  # the plain ``` blocks (a language's block starts with <its name>)
        if block.startswith(first_line_start):
            return block
    raise AssertionError(f"docs/python.md shows no output starting with {first_line_start!r}")


def assert_same_output(printed, shown):
    # The words must match exactly; each number to 1e-4 relative, plus half
    # a unit of its last printed digit (the printout rounds).
    assert NUMBER.sub("#", printed) == NUMBER.sub("#", shown), (printed, shown)
    for got, want in zip(NUMBER.findall(printed), NUMBER.findall(shown)):
        decimals = len(want.split(".")[1]) if "." in want else 0
        slack = 1e-4 * max(abs(float(got)), abs(float(want))) + 0.5 * 10.0 ** -decimals
        assert abs(float(got) - float(want)) <= slack, (got, want, printed)


@pytest.mark.parametrize("name,shown", [
    ("score_numpy_plan.py", "SEE by the bound"),
    ("python_planner.py", "direct "),
    ("sweep_jammer_power.py", None),
])
def test_example_prints_what_the_docs_show(tmp_path, name, shown):
    out = tmp_path / "figure.png"
    p = subprocess.run([sys.executable, str(EXAMPLES / name), str(out)], capture_output=True, text=True,
                       cwd=tmp_path, env=os.environ)
    assert p.returncode == 0, p.stderr
    if shown:
        assert_same_output(p.stdout, shown_output(shown))
    else:
        assert p.stdout == f"wrote {out}\n" and out.stat().st_size > 0


def test_the_docs_show_the_examples_code():
    # The planner example's class, as the file has it, is the one the docs show.
    text = (EXAMPLES / "python_planner.py").read_text()
    cls = text[text.index("class ScaledDirect"):text.index("\n\n\ns = ")]
    shown = re.sub(r"  +# .*", "", DOC)
    for line in cls.splitlines():
        assert re.sub(r"  +# .*", "", line).rstrip() in shown, line
