#!/usr/bin/python3
"""Per-slot eve rate of one or more plans: by the paper's bound, by the
worst-case search, and the certified upper bound.

Usage:
    plot_eve_rates.py LABEL=EVAL.json [LABEL=EVAL.json ...] --out FIGURE.png

Each EVAL.json is the output of `uavsec eval PLAN.csv --certify --json
EVAL.json` (docs/outputs.md). One colour per plan; per slot the eve rate
by the bound (dotted), by the search (solid) and the certificate's proven
upper bound (dashed, with a cross on slots the budget left uncertified),
and the user's rate (thin grey), in bit/s/Hz. The figure shows where the
bound says the eve hears little while it stands, somewhere in its disk,
at a null of the jamming.
"""
import argparse
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = ["tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange"]
KEYS = ("n", "rate_user_bps_per_hz", "rate_eve_bound_bps_per_hz", "rate_eve_worst_bps_per_hz",
        "rate_eve_certified_bps_per_hz", "certified")


def load(spec):
    label, sep, path = spec.partition("=")
    if not sep or not label or not path:
        sys.exit(f"plot_eve_rates.py: '{spec}' is not LABEL=EVAL.json")
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"plot_eve_rates.py: cannot read {path}: {e}")
    slots = data.get("slots")
    if not isinstance(slots, list) or not slots:
        sys.exit(f"plot_eve_rates.py: {path} has no 'slots' list (an `uavsec eval --json` file?)")
    for m in slots:
        missing = [k for k in KEYS if k not in m]
        if missing:
            sys.exit(f"plot_eve_rates.py: {path} slot {m.get('n', '?')} lacks {', '.join(missing)} "
                     "(made without --certify?)")
    return label, slots


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("plans", nargs="+", metavar="LABEL=EVAL.json")
    ap.add_argument("--out", required=True, metavar="FIGURE.png")
    args = ap.parse_args()
    plans = [load(p) for p in args.plans]
    if len(plans) > len(COLOURS):
        sys.exit(f"plot_eve_rates.py: at most {len(COLOURS)} plans")
    fig, ax = plt.subplots(figsize=(9, 4.8))
    for (label, slots), colour in zip(plans, COLOURS):
        n = [m["n"] for m in slots]
        ax.plot(n, [m["rate_eve_bound_bps_per_hz"] for m in slots], ":", color=colour, label=f"{label}: bound")
        ax.plot(n, [m["rate_eve_worst_bps_per_hz"] for m in slots], "-", color=colour, label=f"{label}: worst (search)")
        ax.plot(n, [m["rate_eve_certified_bps_per_hz"] for m in slots], "--", color=colour, lw=1,
                label=f"{label}: certified upper bound")
        bad = [m for m in slots if not m["certified"]]
        if bad:
            ax.plot([m["n"] for m in bad], [m["rate_eve_certified_bps_per_hz"] for m in bad], "x", color=colour,
                    label=f"{label}: not certified to the gap")
    user = plans[0][1]
    if all(math.isfinite(m["rate_user_bps_per_hz"]) for m in user):
        ax.plot([m["n"] for m in user], [m["rate_user_bps_per_hz"] for m in user], "-", color="0.6", lw=0.8,
                label=f"{plans[0][0]}: user")
    ax.set_xlabel("slot n")
    ax.set_ylabel("rate [bit/s/Hz]")
    ax.set_title("Eve rate per slot: the bound, the worst case over the disk, and its certificate")
    ax.grid(alpha=0.3)
    # Outside the axes: the curves fill the plot.
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    fig.tight_layout()
    try:
        fig.savefig(args.out, dpi=120)
    except OSError as e:
        sys.exit(f"plot_eve_rates.py: cannot write {args.out}: {e}")


if __name__ == "__main__":
    main()
