"""uavsec from Python: scenarios, plans, planners, evaluation, Monte Carlo.

The C++ core does the work (uavsec._core, pybind11); this package turns its
tables into dicts of numpy arrays and adds Python planners. Names follow the
CLI (docs/python.md):

    import uavsec
    s = uavsec.Scenario.paper()
    p = uavsec.plan(s, "proposed")["plan"]
    r = uavsec.evaluate(s, p)
    r["totals"]["see_worst_bit_per_hz_per_j"], r["slots"]["rate_eve_worst_bps_per_hz"]

Bad input raises ValueError with the CLI's message; a plan that breaks the
scenario's rules raises InvalidPlanError (a ValueError) listing every
violation; a planner that fails raises PlannerError (a RuntimeError) naming
the planner and the slot. Long calls release the GIL.
"""

import csv as _csv
import io as _io
import json as _json

import numpy as _np

from ._core import (  # noqa: F401  (the public names)
    InvalidPlanError,
    Observation,
    Plan,
    PlannerError,
    Scenario,
    __version__,
    planners,
)
from . import _core

__all__ = [
    "Scenario", "Plan", "Planner", "Observation", "InvalidPlanError", "PlannerError",
    "planners", "evaluate", "plan", "fly", "compare", "montecarlo", "sweep", "columns",
]

DEFAULT_COMPARE_PLANNERS = ("proposed", "eve-oriented", "direct", "fixed-antenna", "robust")


class Planner:
    """Base of a planner written in Python.

    Subclass it and define ``start(self, scenario)`` (called once per
    mission, before slot 1: plan there, or reset) and ``command(self,
    observation)``, which returns slot n's ``(q, phi, w)``: the position to
    reach at the end of the slot [m], the panel angles [rad] and the beam
    (K complex numbers). ``observation`` has ``slot``, ``t_s``, ``q``,
    ``v`` and ``phi``: the state reached at the end of slot n - 1. Hand an
    instance to fly, plan, compare or montecarlo (replan mode too) wherever
    a planner's name goes. An exception raised in start or command is
    reported as a failure of this planner in that slot.
    """

    name = ""  # empty: the class's name

    def start(self, scenario):
        pass

    def command(self, observation):
        raise NotImplementedError("a uavsec.Planner defines command(observation) -> (q, phi, w)")


def _number(text):
    if text == "":
        return float("nan")
    try:
        return int(text)
    except ValueError:
        return float(text)


def columns(csv_text):
    """A CSV table the CLI writes (compare.csv, slots.csv, trials.csv, ...)
    as {column: numpy array}: numbers as float64 (int64 where every cell
    is an integer; an empty cell is NaN), text as str arrays."""
    rows = list(_csv.reader(_io.StringIO(csv_text)))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    out = {}
    for i, name in enumerate(header):
        cells = [r[i] for r in body]
        try:
            values = [_number(c) for c in cells]
        except ValueError:
            out[name] = _np.array(cells, dtype=str)
            continue
        if all(isinstance(v, int) for v in values):
            out[name] = _np.array(values, dtype=_np.int64)
        else:
            out[name] = _np.array(values, dtype=_np.float64)
    return out


def _jsonable(value):
    if isinstance(value, _np.ndarray):
        return value.tolist()
    if isinstance(value, _np.generic):
        return value.item()
    raise TypeError(f"Scenario.from_dict: {value!r} is not a number, string, list or dict")


def _from_dict(d):
    """A scenario from a dict nested as the YAML file (Scenario.to_dict()'s
    layout), validated as a file would be: unknown, missing or mistyped keys
    raise ValueError naming them (the line numbers count in
    json.dumps(d, indent=1))."""
    if not isinstance(d, dict):
        raise ValueError(f"Scenario.from_dict: a dict is expected, got {type(d).__name__}")
    return Scenario._from_text(_json.dumps(d, indent=1, default=_jsonable), "Scenario.from_dict")


Scenario.from_dict = staticmethod(_from_dict)


def evaluate(scenario, plan, worst_case=True, certify=False, certify_gap=1e-3, certify_budget=200000):
    """Scores a plan as ``uavsec eval --json`` does, the same numbers to the
    last digit: {"valid", "violations", "slots": {column: array}, "totals":
    {...}}. slots holds per slot n = 1..N the user's rate, the eve's rate by
    the bound and in the worst case over the disk (with worst_case=True),
    where the worst eve stands (worst_eve_position_m, N x 3), the energies;
    certify=True adds a proven upper bound of each slot's eve rate and a
    certified lower bound of the worst-case SEE (totals). A value not
    computed is NaN in slots and None in totals (null in the file). An
    invalid plan raises InvalidPlanError."""
    return _core._evaluate(scenario, plan, worst_case, certify, certify_gap, certify_budget)


def plan(scenario, planner, options=None, seed=1, worst_case=False):
    """Plans with a registered planner (its name; ``options`` as
    ``--option key=value``, e.g. {"max_iterations": 5}, ``init`` a path or a
    Plan) or a Python planner: {"plan": Plan, "iterations": {column: array}
    (the AO planners' history, iterations.csv's columns; empty for others),
    "planning_time_s", "totals" (the plan's score by the bound, and the worst
    case with worst_case=True, which also scores every iteration)}."""
    r = _core._plan(scenario, planner, options, seed, worst_case)
    r["iterations"] = columns(r["iterations"])
    return r


def _run_tables(r):
    r["slots"] = columns(r["slots"])
    r["iterations"] = columns(r["iterations"])
    return r


def fly(scenario, what, options=None, seed=1, worst_case=True, certify=False, from_hover=False):
    """Flies a Plan, or a planner's commands, through the rotor dynamics as
    ``uavsec run`` does: {"commanded": Plan, "flown": Plan, "slots": slots.csv
    as columns, "iterations", "summary": summary.json, "status", ...}. A
    failed run raises PlannerError (RuntimeError if the integrator failed) with
    what was completed in the exception's ``result`` (a command that breaks
    the scenario's rules is the planner's failure too)."""
    return _run_tables(_core._fly(scenario, what, options, seed, worst_case, certify, from_hover))


def compare(scenario, planners=DEFAULT_COMPARE_PLANNERS, options=None, seed=1, worst_case=True, certify=False,
            out=None, force=False):
    """Runs planners head to head as ``uavsec compare`` does (no figures):
    {"table": compare.csv as columns, "runs": {name: fly()'s result},
    "ceiling_see_bit_per_hz_per_j", "all_ok"}. ``planners``: names and Python
    planners; ``options``: {name: {key: value}}; ``out``: also write the
    CLI's files there (compare.csv, compare.json, one folder per planner). A
    planner that fails is recorded in its row, the others still run."""
    r = _core._compare(scenario, list(planners), options, seed, worst_case, certify, "" if out is None else str(out),
                       force)
    r["table"] = columns(r["table"])
    r["runs"] = {k: _run_tables(v) for k, v in r["runs"].items()}
    return r


DEFAULT_MONTECARLO_PLANNERS = ("proposed", "eve-oriented", "direct", "fixed-antenna")


def montecarlo(scenario, planners=DEFAULT_MONTECARLO_PLANNERS, options=None, samples=1000, seed=1, mode="evaluate",
               distribution="uniform", sigma_m=None, threads=0, trials="csv", out=None, force=False):
    """Monte Carlo over where the eve really is, as ``uavsec montecarlo``
    (one process): {"summary": montecarlo.json, "trials": trials.csv as
    columns (None with trials="none")}. mode "evaluate" scores each plan at
    every drawn eve; "replan" plans again per trial against a drawn estimate
    (a Python planner then runs in this process: threads=1). sigma_m: the
    gaussian's standard deviation [m] (default 25; only with
    distribution="gaussian"). ``out``: keep the CLI's files there. Results
    are identical for every thread count. In evaluate mode a planner that
    fails to plan raises (RuntimeError); in replan mode its failed trials
    are recorded."""
    r = _core._montecarlo(scenario, list(planners), options, samples, seed, mode, distribution, sigma_m, threads,
                          trials, "" if out is None else str(out), force)
    if r["trials"] is not None:
        r["trials"] = columns(r["trials"])
    return r


DEFAULT_SWEEP_PLANNERS = ("proposed", "eve-oriented", "direct", "fixed-antenna")


def sweep(scenario, vary, planners=DEFAULT_SWEEP_PLANNERS, options=None, seed=1, mc_samples=0, threads=0,
          worst_case=True, certify=False):
    """The planners at every point of a parameter grid, as ``uavsec sweep``:
    ``vary`` is a list of --vary axes ("jammer.power_w=0.1:30:log7",
    "eve.radius_m=20,50,80"); {"table": sweep.csv as columns, "json":
    sweep.json, "failed_runs"}. Results are identical for every thread
    count (a Python planner runs in this process: threads=1)."""
    if isinstance(vary, str):
        vary = [vary]
    r = _core._sweep(scenario, list(vary), list(planners), options, seed, mc_samples, threads, worst_case, certify)
    r["table"] = columns(r["table"])
    return r
