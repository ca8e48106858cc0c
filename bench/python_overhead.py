#!/usr/bin/env python3
"""What a call from Python costs on top of the C++ (docs/performance.md,
"Python"): uavsec.evaluate with the bound only on the paper scenario (40
slots, 4 x 4, random unit beams: the values do not change the bound's
arithmetic) against BM_EvaluateBoundOnlyNewEvaluator, the same evaluation
called from C++ (an Evaluator made per plan, as evaluate() does; and
BM_EvaluateBoundOnly, with one Evaluator kept), run here one after the other. Never run by the tests.

    PYTHONPATH=build/python python3 bench/python_overhead.py build/bench/uavsec_bench
"""

import json
import subprocess
import sys
import timeit

import numpy as np

import uavsec


def per_call_us(fn, seconds=1.0):
    """Median of 5 repeats of a loop of about `seconds`, per call [us]."""
    n = max(1, int(seconds / max(timeit.timeit(fn, number=3) / 3, 1e-7)))
    return 1e6 * float(np.median(timeit.repeat(fn, number=n, repeat=5))) / n


def main():
    s = uavsec.Scenario.paper()
    base = uavsec.plan(s, "straight")["plan"]
    rng = np.random.default_rng(1)
    w = rng.normal(size=(s.num_slots, s.num_elements)) + 1j * rng.normal(size=(s.num_slots, s.num_elements))
    w /= np.linalg.norm(w, axis=1, keepdims=True)
    plan = uavsec.Plan(base.q, base.phi, w)
    uavsec.evaluate(s, plan, worst_case=False)  # the world built, the module warm
    rows = {
        "uavsec.evaluate(worst_case=False)": lambda: uavsec.evaluate(s, plan, worst_case=False),
        "uavsec.evaluate(worst_case=True)": lambda: uavsec.evaluate(s, plan),
        "uavsec.Plan(q, phi, w) from numpy": lambda: uavsec.Plan(base.q, base.phi, w),
        "a property (scenario.num_slots)": lambda: s.num_slots,
    }
    results = {name: per_call_us(fn) for name, fn in rows.items()}
    cpp = None
    if len(sys.argv) > 1:
        out = subprocess.run([sys.argv[1], "--benchmark_filter=^BM_EvaluateBoundOnly(NewEvaluator)?$", "--benchmark_format=json",
                              "--benchmark_min_time=1", "--benchmark_repetitions=5"],
                             capture_output=True, text=True, check=True).stdout
        runs = {b["run_name"]: b["real_time"] for b in json.loads(out)["benchmarks"]
                if b.get("aggregate_name") == "median"}  # microseconds (the benchmark's unit)
        cpp = runs["BM_EvaluateBoundOnlyNewEvaluator"]
    for name, us in results.items():
        bound_only = "worst_case=False" in name
        print(f"{name:45s} {us:10.2f} us" + (f"   {us / cpp:6.2f} x C++" if cpp and bound_only else ""))
    if cpp:
        print(f"{'C++: Evaluator made and Evaluate, bound only':45s} {cpp:10.2f} us")
        print(f"{'C++: Evaluate alone (Evaluator kept)':45s} {runs['BM_EvaluateBoundOnly']:10.2f} us")


if __name__ == "__main__":
    main()
