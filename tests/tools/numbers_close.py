#!/usr/bin/python3
"""Compare two result files number by number, to the solvers' accuracy.

Usage: numbers_close.py EXPECTED ACTUAL [--skip-suffix SUFFIX ...] [--rtol R]
                        [--atol SUFFIX=A ...] [--series]

EXPECTED and ACTUAL are both CSV (a header row, then data rows) or both JSON.
They must have the same shape: the same columns and row count, the same
keys, lists of the same length.  Then, value by value:
  - text (names, statuses), booleans, nulls and integers (iteration and
    trial counts, trial indices) must be equal;
  - a floating-point number x must be within RTOL of the expected e:
    |x - e| <= RTOL * max(|x|, |e|) (so an exact zero must stay zero);
  - in a JSON list of numbers (a figure's series, e.g. a trajectory's y
    that passes through 0), the scale is the list's largest magnitude:
    |x_i - e_i| <= RTOL * max_j max(|x_j|, |e_j|).
  - with --series, a CSV column is a series too (a plan: positions, angles
    that pass through 0): its scale is the column's largest magnitude.
Columns or keys ending in a SKIP suffix (wall times) are not compared.
--skip-name NAME leaves out, in both files, the CSV rows whose first cell is
NAME and the JSON list entries that are objects with "name" or "planner"
NAME (a planner whose result is not a continuous function of rounding: the
robust planner's cutting planes; its caller checks properties instead);
both files must hold the same number of such entries.
--rtol replaces RTOL for a comparison whose caller derives a tighter one;
--atol SUFFIX=A also allows an absolute deviation A for the values whose
key or column ends in SUFFIX (for a count share, whose caller derives how
many counts may flip).
Exit 0 if everything holds, 1 naming every value that does not (path,
expected, actual, deviation), 2 on unusable input.

Why RTOL = 1e-4.  Every number these files hold is a function of plans
that IPOPT (tol 1e-8, 1e-9 in the trajectory block) and CSDP (axtol, atytol,
objtol 1e-8) produced; another BLAS, compiler or optimization level rounds
differently and each solver then stops at another point inside its
stopping region.  A solver stops within its tolerance of the optimal
*value*, but where the objective is flat to first order (at the optimum,
f(x) - f* ~ (x - x*)^2) the *point* is pinned only to the square root of
that: sqrt(1e-8) = 1e-4 relative.  The numbers compared here (energies,
rates, the worst case, Monte Carlo statistics, figure series) are smooth
functions of that point, so they agree to the same 1e-4.  The AO loop's own
stopping rule gives the same scale for the SEE: it stops once an iteration
gains less than tolerance = 1e-4 of the SEE.  Measured (docs/performance.md,
"BLAS and rounding"): reference BLAS vs OpenBLAS and Release vs Debug builds
differ by at most 1e-5 relative in any compared number (most by 1e-9 -
1e-7; the MA energy, a sum of small angle differences, by up to 1.6e-4 of
itself since issue 15: cli_test.sh compares it with an absolute tolerance
derived from the angles' pinning), so the bound holds with room, and any model
or code change that moves a result by more than 1e-4 of itself fails. Count
shares (a Monte Carlo outage probability) step by one count: the caller
allows for flips with --atol.

What this does not cover, on purpose: a solver that stops only at its
looser "acceptable" level (IPOPT's Solved_To_Acceptable_Level, CSDP's
partial success within 1000x of its tolerances), a discrete branch taken
differently (the AO's stop test, the beam block's rank-one test and
randomization), or a different iteration count: each of those is a real
change of the computation, and the comparison is meant to fail on it (the
closest case measured: urban eve-oriented's last continuing AO iteration
gained 1.08e-4 of the SEE against the stop at 1e-4).
"""
import argparse
import csv
import json
import math
import re
import sys

RTOL = 1e-4
INTEGER = re.compile(r"^[+-]?[0-9]+$")


class Checker:
    def __init__(self, skip, rtol=RTOL, atol=(), series=False):
        self.series = series
        self.skip = tuple(skip)
        self.rtol = rtol
        self.atol = list(atol)  # (suffix, absolute tolerance)
        self.bad = []
        self.count = 0
        self.worst = (0.0, None)  # largest deviation / scale seen (beyond an --atol), and where
        self.within_atol = 0      # values that differ by no more than their --atol

    def number(self, path, e, x, scale):
        self.count += 1
        d = abs(x - e)
        extra = max([a for suffix, a in self.atol if path.endswith(suffix)], default=0.0)
        rel = d / scale if scale > 0 else (0.0 if d == 0 else math.inf)
        if d > extra and rel > self.worst[0]:
            self.worst = (rel, path)
        if 0 < d <= extra:
            self.within_atol += 1
        if not (d <= self.rtol * scale or d <= extra):
            self.bad.append(f"{path}: expected {e!r}, got {x!r} (deviation {rel:.3g} of the scale "
                            f"{scale:.6g}, allowed {self.rtol:g}" + (f" or {extra:g} absolute)" if extra else ")"))

    def exact(self, path, e, x):
        self.count += 1
        if isinstance(e, float) and isinstance(x, float) and math.isnan(e) and math.isnan(x):
            return
        if e != x or type(e) is not type(x):
            self.bad.append(f"{path}: expected {e!r}, got {x!r} (must be equal)")

    # --- JSON ---
    def json(self, path, e, x):
        if isinstance(e, dict) and isinstance(x, dict):
            keys_e = {k for k in e if not k.endswith(self.skip)}  # endswith(()) is False
            keys_x = {k for k in x if not k.endswith(self.skip)}
            if keys_e != keys_x:
                self.bad.append(f"{path}: keys differ: only expected {sorted(keys_e - keys_x)}, "
                                f"only actual {sorted(keys_x - keys_e)}")
            for k in sorted(keys_e & keys_x):
                self.json(f"{path}.{k}", e[k], x[k])
        elif isinstance(e, list) and isinstance(x, list):
            if len(e) != len(x):
                self.bad.append(f"{path}: {len(e)} entries expected, got {len(x)}")
                return
            if self.is_series(e) and self.is_series(x):
                mags = [abs(v) for v in e + x if isinstance(v, float) and math.isfinite(v)]
                scale = max(mags, default=0.0)
                for i, (u, v) in enumerate(zip(e, x)):
                    if isinstance(u, float) and isinstance(v, float) and math.isfinite(u) and math.isfinite(v):
                        self.number(f"{path}[{i}]", u, v, scale)
                    else:
                        self.exact(f"{path}[{i}]", u, v)
            else:
                for i, (u, v) in enumerate(zip(e, x)):
                    self.json(f"{path}[{i}]", u, v)
        elif isinstance(e, float) and isinstance(x, float) and math.isfinite(e) and math.isfinite(x):
            self.number(path, e, x, max(abs(e), abs(x)))
        else:
            self.exact(path, e, x)

    @staticmethod
    def is_series(values):
        """A list of numbers (nulls allowed) with at least one float."""
        return (any(isinstance(v, float) for v in values) and
                all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool))
                    for v in values))

    # --- CSV ---
    def csv(self, name, e_rows, x_rows):
        he, hx = e_rows[0], x_rows[0]
        if he != hx:
            self.bad.append(f"{name}: columns differ: expected {he}, got {hx}")
            return
        if len(e_rows) != len(x_rows):
            self.bad.append(f"{name}: {len(e_rows) - 1} data rows expected, got {len(x_rows) - 1}")
            return
        scale = {}
        if self.series:
            # Each column's largest finite magnitude, over both files.
            for row in e_rows[1:] + x_rows[1:]:
                for col, cell in zip(he, row):
                    try:
                        v = abs(float(cell))
                    except ValueError:
                        continue
                    if math.isfinite(v):
                        scale[col] = max(scale.get(col, 0.0), v)
        for r, (re_, rx) in enumerate(zip(e_rows[1:], x_rows[1:]), start=2):
            if len(re_) != len(he) or len(rx) != len(he):
                self.bad.append(f"{name}:{r}: row has {len(rx)} cells, expected {len(re_)} of {len(he)}")
                continue
            for col, u, v in zip(he, re_, rx):
                if col.endswith(self.skip):
                    continue
                where = f"{name}:{r}:{col}"
                if INTEGER.match(u) and INTEGER.match(v):
                    self.exact(where, int(u), int(v))
                    continue
                try:
                    fu, fv = float(u), float(v)
                except ValueError:
                    self.exact(where, u, v)
                    continue
                if math.isfinite(fu) and math.isfinite(fv):
                    self.number(where, fu, fv, scale[col] if self.series else max(abs(fu), abs(fv)))
                else:
                    self.exact(where, u, v)


def drop_named(kind, data, names):
    """Returns (data without the entries named in names, how many were dropped)."""
    if not names:
        return data, 0
    if kind == "csv":
        kept = [data[0]] + [r for r in data[1:] if not (r and r[0] in names)]
        return kept, len(data) - len(kept)
    dropped = 0

    def walk(o):
        nonlocal dropped
        if isinstance(o, dict):
            return {k: walk(v) for k, v in o.items()}
        if isinstance(o, list):
            out = []
            for v in o:
                if isinstance(v, dict) and (v.get("name") in names or v.get("planner") in names):
                    dropped += 1
                else:
                    out.append(walk(v))
            return out
        return o

    return walk(data), dropped


def load(path):
    try:
        with open(path, newline="", encoding="utf-8") as f:
            if path.endswith(".json"):
                return "json", json.load(f)
            # '#' lines are comments (a plan file's scenario line).
            rows = [r for r in csv.reader(line for line in f if not line.startswith("#")) if r]
            if not rows:
                raise ValueError("empty CSV")
            return "csv", rows
    except (OSError, ValueError) as err:
        print(f"numbers_close: {path}: {err}", file=sys.stderr)
        sys.exit(2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("expected")
    ap.add_argument("actual")
    ap.add_argument("--skip-suffix", action="append", default=[], metavar="SUFFIX")
    ap.add_argument("--skip-name", action="append", default=[], metavar="NAME",
                    help="leave out the rows / list entries of this planner (in both files)")
    ap.add_argument("--rtol", type=float, default=RTOL, help=f"relative tolerance (default {RTOL:g})")
    ap.add_argument("--series", action="store_true",
                    help="scale each CSV column by its largest magnitude (a plan's columns)")
    ap.add_argument("--atol", action="append", default=[], metavar="SUFFIX=A",
                    help="absolute tolerance for the keys/columns ending in SUFFIX")
    args = ap.parse_args()
    if not args.rtol >= 0:
        ap.error("--rtol must be >= 0")
    atol = []
    for item in args.atol:
        suffix, _, value = item.partition("=")
        try:
            atol.append((suffix, float(value)))
        except ValueError:
            ap.error(f"--atol {item}: expected SUFFIX=NUMBER")
        if not suffix or not atol[-1][1] >= 0:
            ap.error(f"--atol {item}: expected SUFFIX=NUMBER >= 0")
    (ke, de), (kx, dx) = load(args.expected), load(args.actual)
    if ke != kx:
        print(f"numbers_close: {args.expected} and {args.actual} are not the same kind", file=sys.stderr)
        return 2
    de, ne = drop_named(ke, de, set(args.skip_name))
    dx, nx = drop_named(kx, dx, set(args.skip_name))
    if ne != nx:
        print(f"numbers_close: {args.actual} differs from {args.expected}: {ne} entries named "
              f"{', '.join(args.skip_name)} expected, got {nx}")
        return 1
    c = Checker(args.skip_suffix, args.rtol, atol, args.series)
    if ke == "json":
        c.json("$", de, dx)
    else:
        c.csv(args.actual, de, dx)
    if c.bad:
        print(f"numbers_close: {args.actual} differs from {args.expected} "
              f"in {len(c.bad)} of {c.count} values:")
        for line in c.bad[:30]:
            print("  " + line)
        return 1
    rel, where = c.worst
    print(f"numbers_close: {c.count} values of {args.actual} within {c.rtol:g} of {args.expected}"
          + (f" (largest deviation {rel:.3g}, at {where})" if where else
             " (all equal)" if not c.within_atol else "")
          + (f"; {c.within_atol} within their absolute tolerance" if c.within_atol else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
