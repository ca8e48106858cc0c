#!/usr/bin/python3
"""Markdown tables of a `uavsec sweep` folder, for docs and papers.

Usage:
    sweep_table.py DIR [--reference PLANNER]

Reads DIR/sweep.csv and prints, per point (the varied keys' values), three
tables: the SEE by the paper's bound, by the worst case over the eve disk,
and the Monte Carlo mean (when the sweep ran with --mc-samples), one column
per planner, then the reference planner's gain over each other planner in
percent ((ref - other) / other), and the point's ceiling. Values in
bit/Hz/J to 6 digits. A failed run is shown as "failed".

Example:
    uavsec sweep --vary jammer.power_w=0.1:30:log7 --mc-samples 10000 --out pj
    tools/sweep_table.py pj --reference proposed
"""

import argparse
import csv
import os
import sys

METRICS = [("see_bound_bit_per_hz_per_j", "SEE by the bound"),
           ("see_worst_bit_per_hz_per_j", "SEE, worst case over the disk"),
           ("mc_mean_see_bit_per_hz_per_j", "SEE, Monte Carlo mean")]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir", metavar="DIR", help="a uavsec sweep output folder")
    ap.add_argument("--reference", default="proposed", help="planner whose gain is shown (default proposed)")
    args = ap.parse_args(argv)
    path = os.path.join(args.dir, "sweep.csv")
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print(f"sweep_table.py: error: {path}: {e.strerror}", file=sys.stderr)
        return 2
    if not rows or "point" not in rows[0]:
        print(f"sweep_table.py: error: {path}: not a sweep.csv", file=sys.stderr)
        return 2
    header = list(rows[0].keys())
    keys = header[:header.index("point")]
    planners = []
    points = {}
    for r in rows:
        if r["planner"] not in planners:
            planners.append(r["planner"])
        points.setdefault(int(r["point"]), {})[r["planner"]] = r
    if args.reference not in planners:
        print(f"sweep_table.py: error: planner '{args.reference}' is not in {path}", file=sys.stderr)
        return 2
    others = [p for p in planners if p != args.reference]
    for col, title in METRICS:
        if col not in header:
            continue
        print(f"\n{title} [bit/Hz/J]; gain of {args.reference} in %:\n")
        print("| " + " | ".join(keys + planners + [f"vs {p}" for p in others] + ["ceiling"]) + " |")
        print("|" + "---|" * (len(keys) + len(planners) + len(others) + 1))
        for i in sorted(points):
            by = points[i]
            first = next(iter(by.values()))
            cells = [first[k] for k in keys]

            def value(p):
                r = by.get(p)
                if r is None or r["status"] != "ok" or r[col] == "":
                    return None
                return float(r[col])

            cells += ["failed" if value(p) is None else f"{value(p):.6f}" for p in planners]
            ref = value(args.reference)
            for p in others:
                v = value(p)
                cells.append("" if ref is None or v is None or v == 0 else f"{100 * (ref - v) / v:+.1f}")
            cells.append(f"{float(first['ceiling_bit_per_hz_per_j']):.6f}")
            print("| " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
