#!/bin/bash
# Test of tools/plot_compare.py on a small synthetic `uavsec compare` folder.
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
for f in $pngs; do
  cmp "$d/$f" "$work/again/$f" || fail "$f differs between two runs"
done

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

echo "plot_test: all checks passed"
