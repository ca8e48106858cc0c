#!/bin/bash
# Test of tools/plot_compare.py on small synthetic `uavsec compare` and
# `uavsec montecarlo` folders.
# Usage: plot_test.sh PATH/TO/plot_compare.py
set -euo pipefail

script=$1
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }
pngs="energy_per_iteration.png see_per_iteration.png trajectories.png"

# --- synthetic input: two planners, 3 iterations, 5-slot plans (n = 0..5) ---
d=$work/cmp
mkdir -p "$d/proposed" "$d/fixed"
cat >"$d/compare.json" <<'EOF'
{ "scenario": "paper",
  "ceiling_bit_per_hz_per_j": 0.0503,
  "nodes": {"base_station_m": [0,0,12.5], "user_m": [100,150,0], "eve_nominal_m": [150,100,0],
            "eve_radius_m": 50, "start_m": [-100,0,50], "end_m": [300,0,50]},
  "planners": [ {"name": "proposed", "dir": "proposed", "see_bound_bit_per_hz_per_j": 0.047,
                 "see_worst_bit_per_hz_per_j": 0.03},
                {"name": "fixed antennas", "dir": "fixed", "see_bound_bit_per_hz_per_j": 0.035,
                 "see_worst_bit_per_hz_per_j": null} ],
  "ignored_key": 1 }
EOF
hdr=iteration,see_bound_bit_per_hz_per_j,see_worst_bit_per_hz_per_j,secrecy_bound_bit_per_hz,propulsion_energy_j,ma_energy_j,transmit_energy_j,total_energy_j,trajectory_time_s,angle_time_s,beam_time_s,trajectory_status,angle_status,beam_status
cat >"$d/proposed/iterations.csv" <<EOF
$hdr
0,0.030,0.020,30,900,5,1,906,0.1,0.01,0.02,ok,ok,ok
1,0.042,0.027,38,880,5,1,886,0.1,0.01,0.02,ok,ok,ok
2,0.047,0.030,41,870,5,1,876,0.1,0.01,0.02,ok,ok,ok
EOF
# The worst-case column is empty for this planner: its dashed line is skipped.
cat >"$d/fixed/iterations.csv" <<EOF
$hdr
0,0.028,,29,910,0,1,911,0.1,0.01,0.02,ok,ok,ok
1,0.033,,33,905,0,1,906,0.1,0.01,0.02,ok,ok,ok
2,0.035,,34,900,0,1,901,0.1,0.01,0.02,ok,ok,ok
EOF
cat >"$d/proposed/plan.csv" <<'EOF'
n,t,x,y,z,phi_x,phi_y,phi_z,w0_re,w0_im
0,0,-100,0,50,0,0,0,1,0
1,10,-20,60,50,0,0,0,1,0
2,20,60,120,50,0,0,0,1,0
3,30,140,120,50,0,0,0,1,0
4,40,220,60,50,0,0,0,1,0
5,50,300,0,50,0,0,0,1,0
EOF
cat >"$d/fixed/plan.csv" <<'EOF'
n,t,x,y,z,phi_x,phi_y,phi_z,w0_re,w0_im
0,0,-100,0,50,0,0,0,1,0
1,10,-20,30,50,0,0,0,1,0
2,20,60,60,50,0,0,0,1,0
3,30,140,60,50,0,0,0,1,0
4,40,220,30,50,0,0,0,1,0
5,50,300,0,50,0,0,0,1,0
EOF

# --- --help shows an example ---
"$py" "$script" --help | grep -q "example" || fail "--help has no example"

# --- normal run: three PNGs in DIR, each with the PNG signature ---
"$py" "$script" "$d"
sig=$(printf '\211PNG\r\n\032\n' | od -An -tx1)
for f in $pngs; do
  [ -s "$d/$f" ] || fail "$f not written"
  [ "$(head -c 8 "$d/$f" | od -An -tx1)" = "$sig" ] || fail "$f is not a PNG"
done
[ -z "$(find "$d" -name '*.tmp')" ] || fail "temporary file left behind"

# --- second run into --out: byte-identical PNGs (no timestamp/version metadata) ---
"$py" "$script" "$d" --out "$work/again"
for f in $pngs figures.json; do
  cmp "$d/$f" "$work/again/$f" || fail "$f differs between two runs"
done

# --- figures.json holds what the figures show, and redraws them byte for byte ---
"$py" - "$d/figures.json" <<'PY' || fail "figures.json does not hold the figures' data"
import json, math, sys
j = json.load(open(sys.argv[1]))
assert j["format"] == "uavsec-figures-1", j["format"]
c = j["compare"]
assert c["ceiling_bit_per_hz_per_j"] == 0.0503 and c["eve_radius_m"] == 50
assert c["nodes"]["user_m"] == [100, 150], c["nodes"]
p, f = c["planners"]
assert (p["name"], p["colour"], f["name"], f["colour"]) == ("proposed", "C0", "fixed antennas", "C1")
assert p["iterations"]["iteration"] == [0, 1, 2]
assert p["iterations"]["see_bound_bit_per_hz_per_j"] == [0.030, 0.042, 0.047]
assert p["iterations"]["see_worst_bit_per_hz_per_j"] == [0.020, 0.027, 0.030]
assert p["iterations"]["total_energy_j"] == [906, 886, 876]
assert f["iterations"]["see_worst_bit_per_hz_per_j"] == [None, None, None]  # empty cells
assert p["x_m"] == [-100, -20, 60, 140, 220, 300] and f["y_m"] == [0, 30, 60, 60, 30, 0]
PY
"$py" "$script" "$d/figures.json" --out "$work/redrawn"
for f in $pngs; do
  cmp "$d/$f" "$work/redrawn/$f" || fail "$f drawn from figures.json differs from the one drawn from the folder"
done
[ ! -e "$work/redrawn/figures.json" ] || fail "redrawing from figures.json wrote a figures.json"
echo '{"format": "uavsec-figures-1", "compare": {"planners": [{"name": "x"}]}}' >"$work/broken.json"
set +e
msg=$("$py" "$script" "$work/broken.json" --out "$work/broken_out" 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 2 ] || fail "malformed figures.json: exit $rc, want 2"
grep -q "broken.json: malformed figure data" <<<"$msg" || fail "malformed figures.json: message: $msg"
[ -z "$(find "$work/broken_out" -type f 2>/dev/null)" ] || fail "malformed figures.json: files written"
set +e
msg=$("$py" "$script" "$work/no_such_figures.json" 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 2 ] && grep -q "no_such_figures.json: file not found" <<<"$msg" || fail "missing figures.json: exit $rc, message: $msg"
echo '{"format": "something-else"}' >"$work/other.json"
set +e
msg=$("$py" "$script" "$work/other.json" 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 2 ] && grep -q "not a figures.json" <<<"$msg" || fail "foreign JSON: exit $rc, message: $msg"

# --- error: missing folder -> exit 2, message names it ---
set +e
msg=$("$py" "$script" "$work/no_such_dir" 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 2 ] || fail "missing folder: exit $rc, want 2"
grep -q "no_such_dir" <<<"$msg" || fail "missing folder: message does not name it: $msg"

# --- error: plan.csv without column y -> exit 2, names file and column, no PNG ---
bad=$work/bad
cp -r "$d" "$bad"
rm -f "$bad"/*.png
cut -d, -f4 --complement "$d/fixed/plan.csv" >"$bad/fixed/plan.csv"   # drop column 4 = y
set +e
msg=$("$py" "$script" "$bad" --out "$work/fresh" 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 2 ] || fail "no column y: exit $rc, want 2"
grep -q "fixed/plan.csv" <<<"$msg" || fail "no column y: message does not name the file: $msg"
grep -q "'y'" <<<"$msg" || fail "no column y: message does not name the column: $msg"
[ "$(wc -l <<<"$msg")" -eq 1 ] || fail "no column y: message is not one line: $msg"
[ -z "$(find "$work/fresh" -type f 2>/dev/null)" ] || fail "no column y: files written into OUTDIR"

# --- error: an iteration that is not a whole number -> exit 2, names the line ---
badit=$work/badit
cp -r "$d" "$badit"
rm -f "$badit"/*.png "$badit/figures.json"
sed -i '3s/^1,/,/' "$badit/proposed/iterations.csv"
set +e
msg=$("$py" "$script" "$badit" --out "$work/fresh_it" 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 2 ] || fail "blank iteration: exit $rc, want 2"
grep -q "proposed/iterations.csv: line 3: column 'iteration' is not a whole number" <<<"$msg" ||
  fail "blank iteration: message: $msg"

# --- a non-iterative planner (no iterations.csv) is drawn in the trajectory
# figure only; a failed planner (status "failed", no folder) is skipped ---
mixed=$work/mixed
cp -r "$d" "$mixed"
rm -f "$mixed"/*.png "$mixed/fixed/iterations.csv"
/usr/bin/python3 - "$mixed/compare.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["planners"].append({"name": "broken", "dir": "broken", "status": "failed", "error": "x"})
json.dump(j, open(sys.argv[1], "w"))
PY
"$py" "$script" "$mixed" || fail "a planner without iterations.csv or a failed one broke the figures"
for f in $pngs; do [ -s "$mixed/$f" ] || fail "mixed: $f not written"; done
cmp -s "$mixed/energy_per_iteration.png" "$d/energy_per_iteration.png" && fail "mixed: fixed still in the iteration figure"

# === `uavsec montecarlo` folder: montecarlo.json + trials.csv -> see_cdf.png ===
mc=$work/mc
mkdir -p "$mc"
# Two planners (one with '-' in its name), 200 trials; "fixed-ant" has empty
# cells (failed trials) and no bound (null); the last row is cut short.
/usr/bin/python3 - "$mc" <<'PY'
import json, math, os, random, sys
d = sys.argv[1]
rng = random.Random(7)
names = ["proposed", "fixed-ant"]
json.dump({"mode": "evaluate", "samples": 200, "seed": 1,
           "planners": [{"name": "proposed", "mean_see_bit_per_hz_per_j": 0.021,
                         "bound_see_bit_per_hz_per_j": 0.047, "trials": 200},
                        {"name": "fixed-ant", "mean_see_bit_per_hz_per_j": 0.015,
                         "bound_see_bit_per_hz_per_j": None, "trials": 195}],
           "ignored_key": [1, 2]}, open(os.path.join(d, "montecarlo.json"), "w"))
with open(os.path.join(d, "trials.csv"), "w") as f:
    cols = ["trial", "eve_x_m", "eve_y_m", "est_x_m", "est_y_m"]
    for n in names:
        cols += [f"see_bit_per_hz_per_j.{n}", f"secrecy_bit_per_hz.{n}", f"outage_slots.{n}"]
    f.write(",".join(cols) + "\n")
    for i in range(200):
        x, y = 150 + rng.uniform(-50, 50), 100 + rng.uniform(-50, 50)
        row = [str(i), f"{x:.3f}", f"{y:.3f}", "", ""]
        a = 0.021 + 0.008 * math.tanh((x - 150) / 30)
        row += [f"{a:.6f}", f"{a * 900:.3f}", str(rng.randint(0, 5))]
        if i % 40 == 3:
            row += ["", "", ""]          # failed trial: empty cells
        else:
            b = 0.015 + 0.005 * math.tanh((y - 100) / 30)
            row += [f"{b:.6f}", f"{b * 900:.3f}", str(rng.randint(0, 5))]
        if i == 199:
            row = row[:-3]               # a row cut short: its cells count as empty
        f.write(",".join(row) + "\n")
PY

# --- --help shows an example for montecarlo folders too ---
"$py" "$script" --help | grep -q "uavsec montecarlo" || fail "--help has no montecarlo example"

# --- montecarlo-only folder: see_cdf.png only, a PNG, no note, no temp file ---
msg=$("$py" "$script" "$mc" 2>&1 >/dev/null) || fail "montecarlo: run failed: $msg"
[ -z "$msg" ] || fail "montecarlo: unexpected stderr: $msg"
[ -s "$mc/see_cdf.png" ] || fail "montecarlo: see_cdf.png not written"
[ "$(head -c 8 "$mc/see_cdf.png" | od -An -tx1)" = "$sig" ] || fail "see_cdf.png is not a PNG"
for f in $pngs; do [ ! -e "$mc/$f" ] || fail "montecarlo: compare figure $f written"; done
[ -z "$(find "$mc" -name '*.tmp')" ] || fail "montecarlo: temporary file left behind"

# --- second run: byte-identical ---
"$py" "$script" "$mc" --out "$work/mc_again"
cmp "$mc/see_cdf.png" "$work/mc_again/see_cdf.png" || fail "see_cdf.png differs between two runs"

# --- the CDF's data: up to 1000 trials every step (k/n at the k-th smallest);
# beyond, the order statistics at fractions j/1000 ---
"$py" - "$mc/figures.json" "$mc/trials.csv" <<'PY' || fail "see_cdf data"
import csv, json, sys
j = json.load(open(sys.argv[1]))["montecarlo"]
assert j["trials"] == 200, j["trials"]
p = j["planners"][0]
assert p["name"] == "proposed" and p["mean_see_bit_per_hz_per_j"] == 0.021
see = sorted(float(r["see_bit_per_hz_per_j.proposed"]) for r in csv.DictReader(open(sys.argv[2])))
cdf = p["cdf"]
assert cdf["see_bit_per_hz_per_j"] == [see[0]] + see, "vertices are not the sorted SEEs"
assert cdf["fraction"] == [k / 200 for k in range(201)]
f = j["planners"][1]
# 194 finite SEEs (five failed trials, one row cut short): 195 vertices.
assert f["bound_see_bit_per_hz_per_j"] is None and len(f["cdf"]["fraction"]) == 194 + 1, len(f["cdf"]["fraction"])
PY
big=$work/mc_big
mkdir -p "$big"
"$py" - "$big" <<'PY'
import json, os, sys
d = sys.argv[1]
n = 5000
json.dump({"planners": [{"name": "a", "mean_see_bit_per_hz_per_j": 1.0}]}, open(os.path.join(d, "montecarlo.json"), "w"))
with open(os.path.join(d, "trials.csv"), "w") as f:
    f.write("trial,see_bit_per_hz_per_j.a\n")
    for i in range(n):
        f.write(f"{i},{(i * 7919) % n + 1}\n")   # a permutation of 1..n
PY
"$py" "$script" "$big"
"$py" - "$big/figures.json" <<'PY' || fail "see_cdf data of 5000 trials"
import json, math, sys
cdf = json.load(open(sys.argv[1]))["montecarlo"]["planners"][0]["cdf"]
x, y = cdf["see_bit_per_hz_per_j"], cdf["fraction"]
assert len(x) == len(y) == 1001, len(x)
# SEE values 1..5000: the path starts at (1, 0); the smallest SEE whose
# fraction reaches j/1000 is 5 j, reached at fraction 5 j / 5000.
assert (x[0], y[0]) == (1, 0.0), (x[0], y[0])
for j in range(1, 1001):
    assert x[j] == 5 * j and y[j] == 5 * j / 5000, (j, x[j], y[j])
PY
# At the boundary: 1000 trials keep every step; 1001 (not a multiple of
# 1000) take the first SEE whose fraction k/1001 reaches j/1000.
for n in 1000 1001; do
  mkdir -p "$big$n"
  "$py" - "$big$n" "$n" <<'PY'
import json, os, sys
d, n = sys.argv[1], int(sys.argv[2])
json.dump({"planners": [{"name": "a", "mean_see_bit_per_hz_per_j": 1.0}]}, open(os.path.join(d, "montecarlo.json"), "w"))
with open(os.path.join(d, "trials.csv"), "w") as f:
    f.write("trial,see_bit_per_hz_per_j.a\n")
    for i in range(n):
        f.write(f"{i},{n - i}\n")   # n..1
PY
  "$py" "$script" "$big$n"
  "$py" - "$big$n/figures.json" "$n" <<'PY' || fail "see_cdf data of $n trials"
import json, math, sys
n = int(sys.argv[2])
cdf = json.load(open(sys.argv[1]))["montecarlo"]["planners"][0]["cdf"]
x, y = cdf["see_bit_per_hz_per_j"], cdf["fraction"]
assert len(x) == len(y) == 1001, len(x)
assert (x[0], y[0]) == (1, 0.0)
for j in range(1, 1001):
    k = j if n == 1000 else -(-j * n // 1000)   # ceil(j n / 1000)
    assert x[j] == k and y[j] == k / n, (n, j, x[j], y[j], k)
    assert k / n >= j / 1000 and (k - 1) / n < j / 1000, (n, j, k)
PY
done

# --- a planner without any finite SEE is left out with a note, not an error ---
allempty=$work/mc_allempty
mkdir -p "$allempty"
cp "$mc/montecarlo.json" "$allempty/"
awk -F, -v OFS=, 'NR > 1 { $9 = "" } { print }' "$mc/trials.csv" >"$allempty/trials.csv"  # $9 = SEE of fixed-ant
msg=$("$py" "$script" "$allempty" 2>&1 >/dev/null) || fail "no finite SEE: run failed: $msg"
grep -q "note:.*fixed-ant" <<<"$msg" || fail "no finite SEE: no note naming the planner: $msg"
[ -s "$allempty/see_cdf.png" ] || fail "no finite SEE: see_cdf.png not written"
cmp -s "$allempty/see_cdf.png" "$mc/see_cdf.png" && fail "no finite SEE: planner still drawn"

# --- both compare.json and montecarlo.json: all four figures ---
both=$work/both
cp -r "$d" "$both"
rm -f "$both"/*.png
cp "$mc/montecarlo.json" "$mc/trials.csv" "$both/"
"$py" "$script" "$both" --out "$work/both_out"
for f in $pngs see_cdf.png; do [ -s "$work/both_out/$f" ] || fail "both: $f not written"; done
cmp "$work/both_out/see_cdf.png" "$mc/see_cdf.png" || fail "both: see_cdf.png differs from the montecarlo-only one"
cmp "$work/both_out/trajectories.png" "$d/trajectories.png" || fail "both: trajectories.png differs"

# --- error: trials.csv without see_bit_per_hz_per_j.X -> exit 2, names file and column, no PNG ---
badmc=$work/badmc
mkdir -p "$badmc"
cp "$mc/trials.csv" "$badmc/"
/usr/bin/python3 - "$mc/montecarlo.json" "$badmc/montecarlo.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["planners"].append({"name": "X", "mean_see_bit_per_hz_per_j": 0.01})
json.dump(j, open(sys.argv[2], "w"))
PY
set +e
msg=$("$py" "$script" "$badmc" --out "$work/fresh_mc" 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 2 ] || fail "no SEE column: exit $rc, want 2"
grep -q "badmc/trials.csv" <<<"$msg" || fail "no SEE column: message does not name trials.csv: $msg"
grep -q "'see_bit_per_hz_per_j.X'" <<<"$msg" || fail "no SEE column: message does not name the column: $msg"
[ "$(wc -l <<<"$msg")" -eq 1 ] || fail "no SEE column: message is not one line: $msg"
[ -z "$(find "$work/fresh_mc" -type f 2>/dev/null)" ] || fail "no SEE column: files written into OUTDIR"

# --- error: a bad montecarlo.json next to a good compare.json: no PNG at all ---
cp -r "$d" "$work/both_bad"
rm -f "$work/both_bad"/*.png
cp "$badmc/montecarlo.json" "$badmc/trials.csv" "$work/both_bad/"
set +e
"$py" "$script" "$work/both_bad" --out "$work/fresh_both" 2>/dev/null; rc=$?
set -e
[ $rc -eq 2 ] || fail "both, bad montecarlo: exit $rc, want 2"
[ -z "$(find "$work/fresh_both" -type f 2>/dev/null)" ] || fail "both, bad montecarlo: files written"

# --- error: a SEE cell that is not a number -> exit 2, names line and column ---
nonnum=$work/nonnum
mkdir -p "$nonnum"
cp "$mc/montecarlo.json" "$nonnum/"
awk -F, -v OFS=, 'NR == 5 { $6 = "abc" } { print }' "$mc/trials.csv" >"$nonnum/trials.csv"
set +e
msg=$("$py" "$script" "$nonnum" 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 2 ] || fail "non-number SEE: exit $rc, want 2"
grep -q "trials.csv: line 5: column 'see_bit_per_hz_per_j.proposed'" <<<"$msg" \
  || fail "non-number SEE: message does not name line and column: $msg"

# --- error: a folder with neither compare.json nor montecarlo.json -> exit 2 ---
neither=$work/neither
mkdir -p "$neither"
cp "$mc/trials.csv" "$neither/"
set +e
msg=$("$py" "$script" "$neither" 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 2 ] || fail "neither json: exit $rc, want 2"
{ grep -q "compare.json" <<<"$msg" && grep -q "montecarlo.json" <<<"$msg"; } \
  || fail "neither json: message does not name what is missing: $msg"
[ -z "$(find "$neither" -name '*.png')" ] || fail "neither json: PNG written"

# --- layout (issue 14): the per-iteration figures start where the planners
# differ (iteration 1), every legend lies outside the axes, the CDF's legend
# has one entry per planner and per line style, every axis has a unit ---
"$py" - "$script" "$d/figures.json" "$mc/figures.json" <<'PY' || fail "figure layout"
import importlib.util, json, sys
spec = importlib.util.spec_from_file_location("plot_compare", sys.argv[1])
pc = importlib.util.module_from_spec(spec)
spec.loader.exec_module(pc)
cmp, mc = json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
figures = [(n, make(cmp)) for n, make in pc.COMPARE_FIGURES] + [(n, make(mc)) for n, make in pc.MONTECARLO_FIGURES]
for name, fig in figures:
    fig.canvas.draw()
    ax = fig.axes[0]
    box, leg = ax.get_window_extent(), ax.get_legend()
    assert leg is not None, name
    lb = leg.get_window_extent()
    assert lb.x0 >= box.x1, f"{name}: the legend overlaps the axes ({lb.x0} < {box.x1})"
    for label in (ax.get_xlabel(), ax.get_ylabel()):
        assert "[" in label and "]" in label, f"{name}: axis label without a unit: {label!r}"
    if name.endswith("per_iteration.png"):
        xs = [x for line in ax.get_lines() for x in line.get_xdata() if line.get_linestyle() != ":"]
        assert xs and min(xs) >= 1, f"{name}: iteration 0 drawn: {sorted(set(xs))}"
    if name == "see_cdf.png":
        n = len(mc["montecarlo"]["planners"])
        assert len(leg.get_texts()) == n + 3, [t.get_text() for t in leg.get_texts()]
PY

echo "plot_test: all checks passed"
