#!/usr/bin/python3
# Over 500 lines: one script so that a compare or montecarlo folder can be
# redrawn with nothing but this file and matplotlib (README, "Using it").
"""Plot the output folder of `uavsec compare`, `uavsec montecarlo` or `uavsec sweep`.

Usage:
    plot_compare.py DIR [--out OUTDIR]
    plot_compare.py FIGURES.json [--out OUTDIR]

If DIR holds compare.json (a `uavsec compare` folder), reads it and, for
every planner listed there, DIR/<dir>/iterations.csv and DIR/<dir>/plan.csv,
and writes the paper's three figures into OUTDIR (default DIR):
    energy_per_iteration.png  total energy [J] vs AO iteration
    see_per_iteration.png     SEE by the bound (solid) and worst case per slot
                              (dashed) vs AO iteration, with the SEE ceiling
    (both per-iteration figures start at iteration 1, where the planners
    differ: iteration 0 is the common straight start, far below)
    trajectories.png          x-y trajectories with the nodes and eve disk

If DIR holds montecarlo.json (a `uavsec montecarlo` folder), reads it (its
per-planner see_cdf: the CDF's vertices, below) or, for a montecarlo.json
without them (uavsec before 2026-12-20), DIR/trials.csv (column
see_bit_per_hz_per_j.<name> for every planner listed) and writes:
    see_cdf.png               empirical CDF of SEE over the trials, per
                              planner, with its mean (dashed) and, where
                              montecarlo.json gives it, its SEE by the bound
                              (dotted)
Empty cells (failed trials) are left out of the CDF; a planner without any
finite SEE is left out of the figure with a note on stderr.

If DIR holds sweep.json (a `uavsec sweep` folder), writes per varied key
(each --vary) sweep_<key>.png: SEE by the bound (dashed), by the worst case
(solid) and the Monte Carlo mean with its 95 % interval (dotted, with
--mc-samples) against the key, one colour per planner, the ceiling in
black, and the total energy below; for a grid, one column of panels per
value of the other key(s). A log x axis where the values are positive and
span 30x or more.

A folder with several of these files gets all their figures; one with none
is an error.

Next to the PNGs it writes figures.json: every number, name and colour the
figures show (for see_cdf.png the CDF's step vertices, at most 1001 per
planner: from 0 at the smallest SEE, then the order statistics where the
fraction first reaches j/1000, j = 1..1000).  The PNGs are drawn
from that data alone, so two runs' figures are compared by comparing their
figures.json numbers, and `plot_compare.py figures.json` redraws them.

Examples:
    uavsec compare --out results/cmp && tools/plot_compare.py results/cmp
    uavsec montecarlo --out results/mc && tools/plot_compare.py results/mc
    tools/plot_compare.py results/cmp/figures.json --out restyled/

On a bad input (missing folder, file or column; invalid compare.json or
montecarlo.json) it prints one line naming the file on stderr, exits with
code 2 and writes no PNG.  The same input gives byte-identical PNGs (on
one machine: the rasterizer's rounding is not part of the data).
"""

import argparse
import csv
import io
import json
import math
import os
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")  # headless: never needs a display
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

DPI = 150
FIGSIZE = (6.4, 4.8)
# No "Software" entry (it carries the matplotlib version) and no creation
# time, so the PNG bytes depend only on the input.
PNG_METADATA = {"Software": None}


class InputError(Exception):
    """A problem with the input; the message names the file (and column)."""


def load_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except FileNotFoundError:
        raise InputError(f"{path}: file not found") from None
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: invalid JSON ({e})") from None
    if not isinstance(doc, dict):
        raise InputError(f"{path}: invalid {os.path.basename(path)} (not an object)")
    return doc


def require(doc, key, path, kind=None):
    """doc[key], or an InputError naming the file and key."""
    if not isinstance(doc, dict) or key not in doc:
        raise InputError(f"{path}: missing key '{key}'")
    value = doc[key]
    if kind is not None and not isinstance(value, kind):
        raise InputError(f"{path}: key '{key}' has the wrong type")
    return value


def point(nodes, key, path):
    """An [x, y, ...] node position as (x, y)."""
    p = require(nodes, key, path, list)
    try:
        return float(p[0]), float(p[1])
    except (IndexError, TypeError, ValueError):
        raise InputError(f"{path}: key '{key}' is not a position") from None


def read_csv(path):
    """(header, data rows) of a CSV file; blank lines are dropped."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            # '#' lines are comments (the scenario line of a plan file),
            # dropped before the CSV parser sees a quote in one.
            rows = list(csv.reader(line for line in f if not line.startswith("#")))
    except FileNotFoundError:
        raise InputError(f"{path}: file not found") from None
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror})") from None
    except (csv.Error, UnicodeDecodeError) as e:
        raise InputError(f"{path}: not a CSV file ({e})") from None
    if not rows:
        raise InputError(f"{path}: empty file (no header)")
    header = [h.strip() for h in rows[0]]
    data = [r for r in rows[1:] if r]
    if not data:
        raise InputError(f"{path}: no data rows")
    return header, data


def read_columns(path, names, optional=()):
    """The named columns of a CSV file as lists of floats.

    Empty cells (e.g. no worst-case SEE) become NaN.  Optional columns that
    are absent are returned as all-NaN.
    """
    header, data = read_csv(path)
    out = {}
    for name in list(names) + list(optional):
        if name not in header:
            if name in optional:
                out[name] = [math.nan] * len(data)
                continue
            raise InputError(f"{path}: missing column '{name}'")
        i = header.index(name)
        col = []
        for line, r in enumerate(data, start=2):
            cell = r[i].strip() if i < len(r) else ""
            try:
                col.append(float(cell) if cell else math.nan)
            except ValueError:
                raise InputError(f"{path}: line {line}: column '{name}' "
                                 f"is not a number: {cell!r}") from None
        out[name] = col
    return out


def read_arrays(path, names):
    """The named columns of a (large) CSV file as float64 numpy arrays.

    Like read_columns (empty cells become NaN, a missing column or a cell
    that is not a number is an InputError), but converts whole columns at
    once so that 100 000 rows take a fraction of a second.
    """
    header, data = read_csv(path)
    out = {}
    for name in names:
        if name not in header:
            raise InputError(f"{path}: missing column '{name}'")
        i = header.index(name)
        # Short rows (a truncated failed trial) count as empty cells.
        cells = [(r[i].strip() or "nan") if i < len(r) else "nan" for r in data]
        try:
            out[name] = np.array(cells).astype(np.float64)
        except ValueError:
            # Find the first offending cell for the message.
            for line, cell in enumerate(cells, start=2):
                try:
                    float(cell)
                except ValueError:
                    raise InputError(f"{path}: line {line}: column '{name}' "
                                     f"is not a number: {cell!r}") from None
            raise InputError(f"{path}: column '{name}' is not numeric") from None
    return out, len(data)


def load(dir_):
    """Everything the figures need, read and checked up front.

    {"compare": ... or None, "montecarlo": ... or None}; at least one is set.
    """
    if not os.path.isdir(dir_):
        raise InputError(f"{dir_}: no such folder")
    cpath = os.path.join(dir_, "compare.json")
    mpath = os.path.join(dir_, "montecarlo.json")
    spath = os.path.join(dir_, "sweep.json")
    has_compare, has_mc, has_sweep = os.path.exists(cpath), os.path.exists(mpath), os.path.exists(spath)
    if not has_compare and not has_mc and not has_sweep:
        raise InputError(f"{dir_}: none of compare.json, montecarlo.json, sweep.json found")
    return {"compare": load_compare(dir_) if has_compare else None,
            "montecarlo": load_montecarlo(dir_) if has_mc else None,
            "sweep": load_sweep(spath) if has_sweep else None}


def sweep_figure_name(keys):
    """sweep_<first key>.png, as uavsec names it (SweepFigureName)."""
    name = "".join(c if (c.isascii() and (c.isalnum() or c in ".-_")) else "_" for c in "sweep_" + keys[0])
    return name.rstrip("_") + ".png"


def load_sweep(path):
    """sweep.json: the axes and, per point and planner, what the sweep
    figures draw (SEE by the bound and the worst case, the Monte Carlo mean
    and its 95 % interval, the total energy, the ceiling)."""
    doc = load_json(path)
    axes = require(doc, "axes", path, list)
    points = require(doc, "points", path, list)
    out_axes = []
    for a in axes:
        keys = require(a, "keys", path, list)
        values = require(a, "values", path, list)
        if not keys or not values:
            raise InputError(f"{path}: an axis without keys or values")
        out_axes.append({"keys": keys, "values": [v[0] for v in values], "figure": sweep_figure_name(keys)})
    names = []
    rows = []
    for pt in points:
        settings = require(pt, "settings", path, dict)
        row = {"settings": settings, "ceiling": json_number(require(pt, "ceiling_bit_per_hz_per_j", path)),
               "planners": {}}
        for q in require(pt, "planners", path, list):
            name = require(q, "name", path, str)
            if name not in names:
                names.append(name)
            mc = q.get("mc")
            row["planners"][name] = {
                "see_bound": json_number(q.get("see_bound_bit_per_hz_per_j")),
                "see_worst": json_number(q.get("see_worst_bit_per_hz_per_j")),
                "total_energy": json_number(q.get("total_energy_j")),
                "mc_mean": json_number(mc.get("mean_see")) if mc else None,
                "mc_low": json_number(mc.get("ci95_low_see")) if mc else None,
                "mc_high": json_number(mc.get("ci95_high_see")) if mc else None}
        rows.append(row)
    return {"axes": out_axes, "planners": names, "points": rows}


def finite_number(value):
    """value as a finite float, or None (absent, null, NaN, not a number)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def load_montecarlo(dir_):
    """The see_cdf figure's input: montecarlo.json, whose see_cdf holds the
    CDF's vertices (uavsec montecarlo computes them from every trial, also
    with --trials none); trials.csv only for an older montecarlo.json."""
    mpath = os.path.join(dir_, "montecarlo.json")
    doc = load_json(mpath)
    planners = require(doc, "planners", mpath, list)
    if not planners:
        raise InputError(f"{mpath}: 'planners' is empty")
    names = [str(require(p, "name", mpath)) for p in planners]
    from_json = all("see_cdf" in p for p in planners)
    if from_json:
        rows = int(require(doc, "samples", mpath))
        source = mpath
    else:
        tpath = os.path.join(dir_, "trials.csv")
        cols, rows = read_arrays(tpath, [f"see_bit_per_hz_per_j.{n}" for n in names])
        source = tpath
    info = {"trials": rows, "planners": [], "notes": []}
    for index, (p, name) in enumerate(zip(planners, names)):
        if from_json:
            cdf = require(p, "see_cdf", mpath, dict)
            x = np.asarray(require(cdf, "see_bit_per_hz_per_j", mpath, list), dtype=np.float64)
            y = np.asarray(require(cdf, "fraction", mpath, list), dtype=np.float64)
            if x.shape != y.shape or not np.all(np.isfinite(x)) or not np.all(np.isfinite(y)):
                raise InputError(f"{mpath}: planner '{name}': see_cdf's arrays differ in length or "
                                 f"hold non-numbers")
        else:
            see = cols[f"see_bit_per_hz_per_j.{name}"]
            see = np.sort(see[np.isfinite(see)])
            x, y = cdf_vertices(see) if see.size else (see, see)
        if x.size == 0:
            info["notes"].append(f"{source}: planner '{name}' has no finite SEE; "
                                 f"left out of see_cdf.png")
            continue
        # The mean montecarlo.json reports (over the completed trials); the
        # trials' own mean if it gives none.
        mean = finite_number(p.get("mean_see_bit_per_hz_per_j"))
        if mean is None:
            if from_json:
                raise InputError(f"{mpath}: planner '{name}' has a CDF but no mean")
            mean = float(np.mean(see))
        # The colour follows the planner's place in montecarlo.json.
        info["planners"].append({
            "name": name, "cdf": (x, y), "mean": mean,
            "bound": finite_number(p.get("bound_see_bit_per_hz_per_j")),
            "colour": colour(index)})
    return info


def load_buildings(doc, cpath):
    """Footprints from compare.json's optional 'buildings' (older folders have none)."""
    b = doc.get("buildings") or {}
    out = {"boxes": [], "cylinders": []}
    try:
        for box in b.get("boxes", []):
            out["boxes"].append((tuple(map(float, box["min_xy_m"])), tuple(map(float, box["max_xy_m"])),
                                 float(box["height_m"]), bool(box["in_flight_level"])))
        for cyl in b.get("cylinders", []):
            out["cylinders"].append((tuple(map(float, cyl["center_xy_m"])), float(cyl["radius_m"]),
                                     float(cyl["height_m"]), bool(cyl["in_flight_level"])))
    except (KeyError, TypeError, ValueError):
        raise InputError(f"{cpath}: 'buildings' is malformed") from None
    return out


def load_compare(dir_):
    """The three compare figures' input: compare.json and the planner folders."""
    cpath = os.path.join(dir_, "compare.json")
    doc = load_json(cpath)
    planners = require(doc, "planners", cpath, list)
    if not planners:
        raise InputError(f"{cpath}: 'planners' is empty")
    nodes = require(doc, "nodes", cpath, dict)
    try:
        ceiling = float(require(doc, "ceiling_bit_per_hz_per_j", cpath))
        radius = float(require(nodes, "eve_radius_m", cpath))
    except (TypeError, ValueError):
        raise InputError(f"{cpath}: ceiling or eve_radius_m is not a number") from None
    info = {
        "ceiling": ceiling,
        "eve_radius": radius,
        "nodes": {k: point(nodes, k, cpath) for k in
                  ("base_station_m", "user_m", "eve_nominal_m", "start_m", "end_m")},
        "planners": [],
        "buildings": load_buildings(doc, cpath),
    }
    for index, p in enumerate(planners):
        name = str(require(p, "name", cpath))
        # A planner that failed has no complete plan to draw (compare.json
        # and the table report it).
        if p.get("status") == "failed":
            continue
        pdir = os.path.join(dir_, str(require(p, "dir", cpath)))
        if not os.path.isdir(pdir):
            raise InputError(f"{pdir}: planner folder not found")
        # Only iterative (AO) planners write iterations.csv; the others appear
        # in the trajectory figure only.
        ipath = os.path.join(pdir, "iterations.csv")
        it = None
        if os.path.exists(ipath):
            it = read_columns(ipath, ["iteration", "see_bound_bit_per_hz_per_j", "total_energy_j"],
                              optional=["see_worst_bit_per_hz_per_j"])
            for line, v in enumerate(it["iteration"], start=2):
                if not (math.isfinite(v) and v == int(v)):
                    raise InputError(f"{ipath}: line {line}: column 'iteration' is not a whole number")
        plan = read_columns(os.path.join(pdir, "plan.csv"), ["x", "y"])
        # The colour follows the planner's place in compare.json, so it is the
        # same in all three figures.
        info["planners"].append({"name": name, "it": it, "plan": plan, "colour": colour(index)})
    return info


# The figures are drawn from one plain dictionary, written next to the PNGs
# as figures.json: every number, name and colour a figure shows is in it,
# so two runs can be compared by their figures' data to a tolerance (PNG
# bytes also depend on the rasterizer), and the figures can be redrawn or
# restyled from figures.json alone.
FIGURE_DATA_FORMAT = "uavsec-figures-1"
# At most this many points of a CDF are drawn (and kept in figures.json):
# finer than the figure's pixels, small enough to keep the data of a
# 100 000-trial run in docs/figures.
CDF_POINTS = 1001


def json_number(v):
    """A float for JSON: NaN (a value that is absent) becomes null."""
    v = float(v)
    return v if math.isfinite(v) else None


def json_list(values):
    return [json_number(v) for v in values]


def cdf_vertices(see):
    """(SEE, fraction) vertices of the empirical CDF's step path: the value
    rises to k/n at the k-th smallest SEE.  Above CDF_POINTS trials, only
    the steps at fractions j/(CDF_POINTS-1) are kept: the smallest SEE whose
    fraction reaches that level (an order statistic, not an interpolation)."""
    n = see.size
    if n + 1 <= CDF_POINTS:
        x = np.concatenate(([see[0]], see))
        y = np.arange(n + 1, dtype=np.float64) / n
        return x, y
    # Level j/m (j = 1..m, m = CDF_POINTS - 1): the k-th smallest SEE with
    # k = ceil(j n / m), the first whose fraction k/n reaches it (integer
    # arithmetic: exact for any n). The path starts at 0 like the full one.
    m = CDF_POINTS - 1
    k = -(-np.arange(1, m + 1, dtype=np.int64) * n // m)
    x = np.concatenate(([see[0]], see[k - 1]))
    y = np.concatenate(([0.0], k / n))
    return x, y


def figure_data(info):
    """The JSON-ready data every figure is drawn from (see figures.json in
    docs/outputs.md)."""
    data = {"format": FIGURE_DATA_FORMAT}
    c = info["compare"]
    if c is not None:
        b = c["buildings"]
        data["compare"] = {
            "ceiling_bit_per_hz_per_j": c["ceiling"],
            "eve_radius_m": c["eve_radius"],
            "nodes": {k: list(v) for k, v in c["nodes"].items()},
            "buildings": {
                "boxes": [{"min_xy_m": list(lo), "max_xy_m": list(hi), "height_m": h,
                           "in_flight_level": tall} for lo, hi, h, tall in b["boxes"]],
                "cylinders": [{"center_xy_m": list(ctr), "radius_m": r, "height_m": h,
                               "in_flight_level": tall} for ctr, r, h, tall in b["cylinders"]]},
            "planners": [{
                "name": p["name"], "colour": p["colour"],
                "iterations": None if p["it"] is None else {
                    "iteration": [int(v) for v in p["it"]["iteration"]],
                    "see_bound_bit_per_hz_per_j": json_list(p["it"]["see_bound_bit_per_hz_per_j"]),
                    "see_worst_bit_per_hz_per_j": json_list(p["it"]["see_worst_bit_per_hz_per_j"]),
                    "total_energy_j": json_list(p["it"]["total_energy_j"])},
                "x_m": json_list(p["plan"]["x"]), "y_m": json_list(p["plan"]["y"]),
            } for p in c["planners"]]}
    sw = info.get("sweep")
    if sw is not None:
        data["sweep"] = {
            "axes": sw["axes"],
            "planners": [{"name": n, "colour": colour(i)} for i, n in enumerate(sw["planners"])],
            "points": [{"settings": r["settings"], "ceiling_bit_per_hz_per_j": r["ceiling"],
                        "planners": {n: {k + ("_see_bit_per_hz_per_j" if k.startswith("mc") else
                                              "_bit_per_hz_per_j" if k.startswith("see") else "_j"): v
                                         for k, v in q.items()} for n, q in r["planners"].items()}}
                       for r in sw["points"]]}
    m = info["montecarlo"]
    if m is not None:
        planners = []
        for p in m["planners"]:
            x, y = p["cdf"]
            planners.append({"name": p["name"], "colour": p["colour"],
                             "mean_see_bit_per_hz_per_j": p["mean"],
                             "bound_see_bit_per_hz_per_j": p["bound"],
                             "cdf": {"see_bit_per_hz_per_j": json_list(x), "fraction": json_list(y)}})
        data["montecarlo"] = {"trials": m["trials"], "planners": planners}
    return data


FIGURE_DATA_FILE = "figures.json"


def load_figure_data(path):
    """A figures.json written by this tool, checked for what the figures read."""
    data = load_json(path)
    if data.get("format") != FIGURE_DATA_FORMAT:
        raise InputError(f"{path}: not a figures.json of this tool (format is not '{FIGURE_DATA_FORMAT}')")
    if "compare" not in data and "montecarlo" not in data and "sweep" not in data:
        raise InputError(f"{path}: holds no 'compare', 'montecarlo' or 'sweep' figures")
    return data


def series(values):
    """A figures.json list as floats (null -> NaN)."""
    return [math.nan if v is None else float(v) for v in values]


def new_axes():
    fig, ax = plt.subplots(figsize=FIGSIZE)
    ax.grid(True, alpha=0.3)
    return fig, ax


def colour(i):
    return f"C{i % 10}"


def legend_outside(ax, handles=None, title=None):
    """The legend right of the axes, never over a curve (savefig crops to
    what is drawn: bbox_inches="tight")."""
    kw = dict(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize="small", title=title)
    if handles is not None:
        kw["handles"] = handles
    ax.legend(**kw)


def from_first_iteration(it, key):
    """(iterations, values) from iteration 1 on when there are any: iteration
    0 is every AO planner's straight start, far below where they differ."""
    pairs = [(i, v) for i, v in zip(it["iteration"], series(it[key]))]
    if any(i >= 1 for i, _ in pairs):
        pairs = [(i, v) for i, v in pairs if i >= 1]
    return [i for i, _ in pairs], [v for _, v in pairs]


def fig_energy(data):
    data = data["compare"]
    fig, ax = new_axes()
    for p in data["planners"]:
        it = p["iterations"]
        if it is None:
            continue
        ax.plot(*from_first_iteration(it, "total_energy_j"), marker="o", color=p["colour"], label=p["name"])
    ax.set_xlabel("AO iteration [-] (from 1; 0 is the straight start)")
    ax.set_ylabel("total energy [J]")
    ax.set_title("Total energy per iteration (bound's slot model)")
    ax.xaxis.get_major_locator().set_params(integer=True)
    legend_outside(ax)
    return fig


def fig_see(data):
    data = data["compare"]
    fig, ax = new_axes()
    for p in data["planners"]:
        it = p["iterations"]
        if it is None:
            continue
        ax.plot(*from_first_iteration(it, "see_bound_bit_per_hz_per_j"), marker="o", color=p["colour"])
        worst = it["see_worst_bit_per_hz_per_j"]
        # The worst case is not always evaluated; skip it when absent.
        if any(v is not None for v in worst):
            ax.plot(*from_first_iteration(it, "see_worst_bit_per_hz_per_j"), linestyle="--", marker="s",
                    color=p["colour"])
    ax.axhline(data["ceiling_bit_per_hz_per_j"], linestyle=":", color="black")
    ax.set_xlabel("AO iteration [-] (from 1; 0 is the straight start)")
    ax.set_ylabel("SEE [bit/Hz/J]")
    ax.set_title("Secrecy energy efficiency per iteration")
    ax.xaxis.get_major_locator().set_params(integer=True)
    # One entry per planner (its colour) and one per line style, instead of
    # one per curve.
    handles = [Line2D([], [], color=p["colour"], marker="o", label=p["name"])
               for p in data["planners"] if p["iterations"] is not None]
    handles += [Line2D([], [], color="0.3", linestyle="-", label="by the bound"),
                Line2D([], [], color="0.3", linestyle="--", label="worst case (per slot)"),
                Line2D([], [], color="black", linestyle=":", label="ceiling r_u,max / min P_UAV")]
    legend_outside(ax, handles)
    return fig


def draw_buildings(ax, buildings):
    """Building footprints: dark when they reach the flight level (the UAV
    must fly around them), light when it flies over them (they only block
    links); each labelled with its height."""
    first = {True: True, False: True}
    for kind, items in (("box", buildings["boxes"]), ("cylinder", buildings["cylinders"])):
        for item in items:
            height, tall = item["height_m"], item["in_flight_level"]
            label = None
            if first[tall]:
                label = "building in the flight level" if tall else "building below the flight level"
                first[tall] = False
            style = dict(facecolor="0.45" if tall else "0.8", edgecolor="0.3", alpha=0.8, label=label,
                         zorder=0)
            if kind == "box":
                (x0, y0), (x1, y1) = item["min_xy_m"], item["max_xy_m"]
                ax.add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, **style))
                centre = ((x0 + x1) / 2, (y0 + y1) / 2)
            else:
                centre = tuple(item["center_xy_m"])
                ax.add_patch(plt.Circle(centre, item["radius_m"], **style))
            ax.annotate(f"{height:g} m", centre, ha="center", va="center", fontsize="x-small", zorder=1)


def fig_trajectories(data):
    data = data["compare"]
    fig, ax = new_axes()
    for p in data["planners"]:
        ax.plot(series(p["x_m"]), series(p["y_m"]), marker=".", color=p["colour"],
                label=p["name"])
    draw_buildings(ax, data["buildings"])
    n = {k: tuple(v) for k, v in data["nodes"].items()}
    eve = n["eve_nominal_m"]
    ax.add_patch(plt.Circle(eve, data["eve_radius_m"], fill=False, linestyle="--",
                            color="red", label="eve uncertainty disk"))
    for key, marker, col, label in [
            ("base_station_m", "^", "black", "base station"),
            ("user_m", "o", "green", "user"),
            ("eve_nominal_m", "x", "red", "eve (nominal)"),
            ("start_m", ">", "blue", "start"),
            ("end_m", "s", "purple", "end")]:
        ax.plot(*n[key], marker=marker, color=col, linestyle="none",
                markersize=9, label=label)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("UAV trajectories")
    legend_outside(ax)
    return fig


def fig_see_cdf(data):
    data = data["montecarlo"]
    fig, ax = new_axes()
    for p in data["planners"]:
        cdf = p["cdf"]
        # Fraction of trials <= x: 0 left of the smallest SEE, then a step
        # at each vertex (one vectorised step path per planner).
        ax.step(series(cdf["see_bit_per_hz_per_j"]), series(cdf["fraction"]), where="post",
                color=p["colour"])
        ax.axvline(p["mean_see_bit_per_hz_per_j"], linestyle="--", color=p["colour"])
        if p["bound_see_bit_per_hz_per_j"] is not None:
            ax.axvline(p["bound_see_bit_per_hz_per_j"], linestyle=":", color=p["colour"])
    ax.set_ylim(0.0, 1.02)
    ax.set_xlabel("SEE [bit/Hz/J]")
    ax.set_ylabel("fraction of trials <= SEE [-]")
    ax.set_title(f"SEE over eve positions ({data['trials']} trials)")
    # One entry per planner and one per line style (12 entries for four
    # planners before), outside the axes.
    if data["planners"]:
        handles = [Line2D([], [], color=p["colour"], label=p["name"]) for p in data["planners"]]
        handles += [Line2D([], [], color="0.3", linestyle="-", label="CDF over the trials"),
                    Line2D([], [], color="0.3", linestyle="--", label="mean"),
                    Line2D([], [], color="0.3", linestyle=":", label="SEE by the bound")]
        legend_outside(ax, handles)
    return fig


def fig_sweep(data, axis_index):
    """SEE (by the bound, the worst case, the Monte Carlo mean with its 95 %
    interval) and total energy against one varied key, one line per planner;
    for a grid, one column of panels per combination of the other keys."""
    sw = data["sweep"]
    axes = sw["axes"]
    axis = axes[axis_index]
    key = axis["keys"][0]
    others = [a["keys"][0] for i, a in enumerate(axes) if i != axis_index]
    # Panels: each combination of the other keys' values, in point order.
    panels = []
    for pt in sw["points"]:
        combo = tuple(json.dumps(pt["settings"][k]) for k in others)
        if combo not in panels:
            panels.append(combo)
    numeric = all(isinstance(v, (int, float)) for v in axis["values"])
    xs_all = [float(v) for v in axis["values"]] if numeric else list(range(len(axis["values"])))
    log_x = numeric and min(xs_all) > 0 and max(xs_all) / min(xs_all) >= 30
    has_mc = any(q.get("mc_mean_see_bit_per_hz_per_j") is not None
                 for pt in sw["points"] for q in pt["planners"].values())
    ncol = len(panels)
    fig, grid = plt.subplots(2, ncol, figsize=(FIGSIZE[0] * (0.75 + 0.45 * ncol), FIGSIZE[1] * 1.3),
                             sharex=True, squeeze=False)
    for c, combo in enumerate(panels):
        ax_see, ax_e = grid[0][c], grid[1][c]
        pts = [pt for pt in sw["points"]
               if tuple(json.dumps(pt["settings"][k]) for k in others) == combo]
        def x_of(pt):
            v = pt["settings"][key]
            return float(v) if numeric else axis["values"].index(v)
        pts.sort(key=x_of)
        x = [x_of(pt) for pt in pts]
        ceiling = [math.nan if pt["ceiling_bit_per_hz_per_j"] is None else pt["ceiling_bit_per_hz_per_j"] for pt in pts]
        ax_see.plot(x, ceiling, color="black", linewidth=1.0, label="ceiling")
        for p in sw["planners"]:
            q = [pt["planners"].get(p["name"], {}) for pt in pts]
            get = lambda k: [math.nan if r.get(k) is None else r[k] for r in q]  # noqa: E731
            ax_see.plot(x, get("see_bound_bit_per_hz_per_j"), linestyle="--", marker=".", color=p["colour"])
            ax_see.plot(x, get("see_worst_bit_per_hz_per_j"), linestyle="-", marker="o", markersize=3,
                        color=p["colour"])
            if has_mc:
                mean = np.array(get("mc_mean_see_bit_per_hz_per_j"))
                low = np.array(get("mc_low_see_bit_per_hz_per_j"))
                high = np.array(get("mc_high_see_bit_per_hz_per_j"))
                ax_see.errorbar(x, mean, yerr=[mean - low, high - mean], linestyle=":", color=p["colour"],
                                capsize=2)
            ax_e.plot(x, get("total_energy_j"), marker="o", markersize=3, color=p["colour"])
        for ax in (ax_see, ax_e):
            ax.grid(True, alpha=0.3)
            if log_x:
                ax.set_xscale("log")
            if not numeric:
                ax.set_xticks(range(len(axis["values"])))
                ax.set_xticklabels([str(v) for v in axis["values"]], rotation=30)
        if others:
            ax_see.set_title(", ".join(f"{k} = {json.loads(v)}" for k, v in zip(others, combo)), fontsize="small")
        ax_e.set_xlabel(key_label(axis["keys"]))
        if c == 0:
            ax_see.set_ylabel("SEE [bit/Hz/J]")
            ax_e.set_ylabel("total energy [J]")
    fig.suptitle(f"Planners against {', '.join(axis['keys'])}")
    handles = [Line2D([], [], color=p["colour"], label=p["name"]) for p in sw["planners"]]
    handles += [Line2D([], [], color="black", linewidth=1.0, label="ceiling (no eve, least energy)"),
                Line2D([], [], color="0.3", linestyle="--", marker=".", label="SEE by the bound"),
                Line2D([], [], color="0.3", linestyle="-", marker="o", markersize=3, label="SEE, worst case")]
    if has_mc:
        handles.append(Line2D([], [], color="0.3", linestyle=":", label="Monte Carlo mean, 95 % CI"))
    legend_outside(grid[0][ncol - 1], handles)
    return fig


UNIT_SUFFIXES = {"_mps": "m/s", "_mps2": "m/s^2", "_m2_per_s2": "m^2/s^2", "_kg_per_m3": "kg/m^3",
                 "_w_per_rad": "W/rad", "_rad_per_s": "rad/s", "_per_s2": "1/s^2", "_per_s": "1/s",
                 "_dbm": "dBm", "_db_per_m": "dB/m", "_db": "dB", "_hz": "Hz", "_kg": "kg", "_rad": "rad",
                 "_w": "W", "_m2": "m^2", "_m": "m", "_s": "s"}


def key_label(keys):
    """'jammer.power_w [W]': the unit from the key's suffix (docs/scenario.md
    names every key with its unit), [-] for counts and ratios."""
    k = keys[0].split("[")[0]
    # The longest suffix that matches: "_per_s" before "_s".
    unit = next((UNIT_SUFFIXES[x] for x in sorted(UNIT_SUFFIXES, key=len, reverse=True) if k.endswith(x)), "-")
    return f"{', '.join(keys)} [{unit}]"


def sweep_figures(data):
    if "sweep" not in data:
        return []
    return [(a["figure"], (lambda d, i=i: fig_sweep(d, i))) for i, a in enumerate(data["sweep"]["axes"])]


COMPARE_FIGURES = [("energy_per_iteration.png", fig_energy),
                   ("see_per_iteration.png", fig_see),
                   ("trajectories.png", fig_trajectories)]
MONTECARLO_FIGURES = [("see_cdf.png", fig_see_cdf)]



def write_atomically(path, content):
    """Writes bytes `content` to `path` as uavsec's own outputs are written
    (sim/io/atomic_file.cpp): into an unnamed file (O_TMPFILE) in the same
    folder, synced, then named next to `path` and renamed over it, so a kill
    at any moment leaves the previous file or the new one, and no
    temporary. Without O_TMPFILE, a named temporary, removed on error."""
    folder = os.path.dirname(path) or "."
    tmp = f"{path}.tmp.{os.getpid()}"
    try:
        fd, unnamed = os.open(folder, os.O_TMPFILE | os.O_WRONLY, 0o666), True
    except (AttributeError, OSError):
        try:
            fd, unnamed = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666), False
        except OSError as e:
            raise OSError(e.errno, e.strerror, path) from None
    try:
        view = memoryview(content)
        while view:
            view = view[os.write(fd, view):]
        os.fsync(fd)
        if unnamed:
            # A folder fd makes Python call linkat(AT_SYMLINK_FOLLOW) (it
            # calls link(), which would link the /proc symlink, otherwise).
            dfd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
            try:
                os.link(f"/proc/self/fd/{fd}", os.path.basename(tmp), dst_dir_fd=dfd, follow_symlinks=True)
            finally:
                os.close(dfd)
        os.replace(tmp, path)
    except BaseException as e:
        if os.path.exists(tmp):
            os.remove(tmp)
        if isinstance(e, OSError):
            # os.write's error names no file: name the one being written.
            raise OSError(e.errno, e.strerror, path) from None
        raise
    finally:
        os.close(fd)


def main(argv=None):
    ap = argparse.ArgumentParser(
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Plot the output folder of `uavsec compare` or `uavsec montecarlo` as PNG\n"
                    "figures: with compare.json, energy_per_iteration.png, see_per_iteration.png\n"
                    "and trajectories.png; with montecarlo.json (and trials.csv), see_cdf.png\n"
                    "(CDF of SEE over the eve positions); with both, all four.",
        epilog="examples:\n  uavsec compare --out results/cmp\n"
               "  tools/plot_compare.py results/cmp --out figures/\n"
               "  uavsec montecarlo --out results/mc\n"
               "  tools/plot_compare.py results/mc --out figures/\n"
               "  tools/plot_compare.py results/cmp/figures.json --out restyled/")
    ap.add_argument("dir", metavar="DIR",
                    help="output folder of `uavsec compare` and/or `uavsec montecarlo`, "
                         "or a figures.json written by this tool")
    ap.add_argument("--out", metavar="OUTDIR",
                    help="where to write the PNGs and figures.json (default: DIR, or the "
                         "folder of FIGURES.json)")
    args = ap.parse_args(argv)
    out = args.out or args.dir
    prog = os.path.basename(sys.argv[0])

    temps = []
    try:
        from_data = os.path.isfile(args.dir) or (args.dir.endswith(".json") and not os.path.isdir(args.dir))
        if from_data:
            # A figures.json: redraw its figures, next to it unless --out.
            data, notes = load_figure_data(args.dir), []
            out = args.out or os.path.dirname(args.dir) or "."
        else:
            info = load(args.dir)
            data, notes = figure_data(info), (info["montecarlo"] or {}).get("notes", [])
        figures = ((COMPARE_FIGURES if "compare" in data else []) +
                   (MONTECARLO_FIGURES if "montecarlo" in data else []) + sweep_figures(data))
        os.makedirs(out, exist_ok=True)
        # Draw every figure (and figures.json) in memory first and write
        # them only once all are drawn, so bad input or a drawing error never
        # leaves a partial set; each file then appears whole or not at all,
        # even when the run is killed (write_atomically).
        for name, make in figures:
            try:
                fig = make(data)
            except (KeyError, TypeError, ValueError, IndexError) as e:
                if not from_data:
                    raise  # figure_data() made it: a bug here, not bad input
                raise InputError(f"{args.dir}: malformed figure data for {name} "
                                 f"({type(e).__name__}: {e})") from None
            png = io.BytesIO()
            fig.savefig(png, format="png", dpi=DPI, metadata=PNG_METADATA, bbox_inches="tight")
            plt.close(fig)
            temps.append((os.path.join(out, name), png.getvalue()))
        if not from_data:
            # Floats as repr: the shortest text that reads back the same double.
            text = json.dumps(data, indent=1, sort_keys=True, allow_nan=False) + "\n"
            temps.append((os.path.join(out, FIGURE_DATA_FILE), text.encode("utf-8")))
        for final, content in temps:
            write_atomically(final, content)
        # Notes (not errors) only once the figures are written, so an error
        # stays the one line on stderr.
        for note in notes:
            print(f"{prog}: note: {note}", file=sys.stderr)
    except (InputError, OSError) as e:
        msg = str(e) if isinstance(e, InputError) else f"{e.filename}: {e.strerror}"
        print(f"{prog}: error: {msg}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
