#!/usr/bin/env bash
# Command-line behaviour of `uavsec`: exit codes, messages, outputs.
# Usage: cli_test.sh UAVSEC_BIN SOURCE_DIR CASE
# Over 500 lines: one case per command-line behaviour, each a few lines,
# dispatched by name below; splitting by command would duplicate the helpers.
set -uo pipefail
UAVSEC=$1
SRC=$2
CASE=$3
source "$(dirname "$0")/cli_helpers.sh"

# close EXPECTED ACTUAL: the same numbers to the solvers' accuracy (the
# tolerance and its derivation: numbers_close.py); wall times are skipped.
# For results committed under docs/figures, made on another machine with
# another BLAS or compiler: byte equality is a property of one build only.
# With --rtol 0 (the same build twice) every number must be equal.
close() {
  local e=$1 a=$2; shift 2
  /usr/bin/python3 "$SRC/tests/tools/numbers_close.py" "$e" "$a" --skip-suffix time_s "$@" >close.txt ||
    { cat close.txt; return 1; }
}
# check_blas FILE.json: a BLAS variant of this test (tests/CMakeLists.txt)
# really ran with that BLAS: the file's linear_algebra.blas is in its folder.
check_blas() {
  [ -n "${UAVSEC_EXPECT_BLAS_DIR:-}" ] || return 0
  /usr/bin/python3 - "$1" "$UAVSEC_EXPECT_BLAS_DIR" <<'PY' || fail "$1 was not made with the BLAS in $UAVSEC_EXPECT_BLAS_DIR"
import json, sys
blas = json.load(open(sys.argv[1]))["linear_algebra"]["blas"]
assert blas and blas.startswith(sys.argv[2] + "/"), blas
PY
}

case "$CASE" in
  numbers_close)
    # The comparison tool itself: --skip-name leaves out one planner's row
    # and list entries, in both files, and only if both hold them.
    printf 'planner,see\nproposed,0.5\nrobust,0.40\n' >e.csv
    printf 'planner,see\nproposed,0.50001\nrobust,0.41\n' >x.csv
    printf 'planner,see\nproposed,0.5\n' >short.csv
    run 1 /usr/bin/python3 "$SRC/tests/tools/numbers_close.py" e.csv x.csv; has out.txt "x.csv:3:see"
    run 0 /usr/bin/python3 "$SRC/tests/tools/numbers_close.py" e.csv x.csv --skip-name robust
    run 1 /usr/bin/python3 "$SRC/tests/tools/numbers_close.py" e.csv short.csv --skip-name robust; has out.txt "1 entries named robust expected, got 0"
    echo '{"planners": [{"name": "proposed", "x": [1.0, 2.0]}, {"name": "robust", "x": [1.0]}]}' >e.json
    echo '{"planners": [{"name": "proposed", "x": [1.0, 2.00001]}, {"name": "robust", "x": [3.0, 4.0]}]}' >x.json
    run 1 /usr/bin/python3 "$SRC/tests/tools/numbers_close.py" e.json x.json; has out.txt "1 entries expected, got 2"
    run 0 /usr/bin/python3 "$SRC/tests/tools/numbers_close.py" e.json x.json --skip-name robust
    run 1 /usr/bin/python3 "$SRC/tests/tools/numbers_close.py" e.json x.json --skip-name robust --rtol 1e-7; has out.txt "planners[0].x[1]"
    ;;
  blas_selected)
    # The fixture of each BLAS variant: with its LD_LIBRARY_PATH, the loader
    # maps that folder's BLAS and LAPACK (uavsec --version names the files).
    run 0 "$UAVSEC" --version
    has out.txt "BLAS:   $UAVSEC_EXPECT_BLAS_DIR/"
    has out.txt "LAPACK: $UAVSEC_EXPECT_LAPACK_DIR/"
    ;;
  help)
    run 0 "$UAVSEC" --help; has out.txt "Examples:"; has out.txt "eval"
    for sub in eval "plan straight" run compare montecarlo sweep "scenario show" "scenario check"; do
      run 0 "$UAVSEC" $sub --help; has out.txt "Example"
    done
    run 0 "$UAVSEC" --version; has out.txt "uavsec 0."
    ;;
  straight_then_eval)
    run 0 "$UAVSEC" plan straight --out plan.csv
    [ "$(wc -l <plan.csv)" = 43 ] || fail "plan.csv should have its scenario line, a header and 41 rows"
    has plan.csv "# uavsec plan for scenario fingerprint "
    run 0 "$UAVSEC" eval plan.csv --json eval.json
    has out.txt "SEE"; has out.txt "propulsion 7831.524 J"
    has eval.json '"valid": true'
    # The same numbers with the committed paper file as with the built-in one.
    run 0 "$UAVSEC" eval "$SRC/scenarios/paper.yaml" plan.csv --json eval_file.json
    diff <(grep -v scenario_source eval.json) <(grep -v scenario_source eval_file.json) >/dev/null ||
      fail "built-in and file scenario differ"
    ;;
  certify)
    # The straight line with a beam at the nominal eve: jamming with zeros
    # in the disk, so the certificate has needles to bound.
    run 0 "$UAVSEC" run --planner straight --option beam=eve --out s --quiet --bound-only
    run 0 "$UAVSEC" eval s/plan.csv --certify --json c.json
    has out.txt "certified lower bound of the worst case"
    /usr/bin/python3 - c.json <<'PY' || fail "certified values are not bounds of the worst case"
import json, sys
j = json.load(open(sys.argv[1]))
for m in j["slots"]:
    # A proven bound is at least the attained worst case, and within the gap where certified.
    assert m["rate_eve_certified_bps_per_hz"] >= m["rate_eve_worst_bps_per_hz"], m["n"]
    if m["certified"]:
        assert m["rate_eve_certified_bps_per_hz"] - m["rate_eve_worst_bps_per_hz"] <= 1e-3, m["n"]
t = j["totals"]
assert t["see_certified_bit_per_hz_per_j"] <= t["see_worst_bit_per_hz_per_j"]
assert t["uncertified_slots"] == sum(not m["certified"] for m in j["slots"])
PY
    # Without --certify the files keep their keys.
    run 0 "$UAVSEC" eval s/plan.csv --json plain.json
    ! grep -q certified plain.json || fail "eval without --certify wrote certificate keys"
    # The per-slot figure of the eve rates draws from the certified file and
    # refuses the plain one, saying why.
    run 0 /usr/bin/python3 "$SRC/tools/plot_eve_rates.py" straight=c.json --out eve.png
    [ -s eve.png ] || fail "plot_eve_rates.py wrote no figure"
    run 1 /usr/bin/python3 "$SRC/tools/plot_eve_rates.py" straight=plain.json --out eve2.png
    has err.txt "made without --certify"; [ ! -e eve2.png ] || fail "a refused plot wrote a figure"
    # A budget too small: said per slot and in the summary, still exit 0.
    run 0 "$UAVSEC" eval s/plan.csv --certify --certify-budget 50
    has out.txt "NOT within the gap: work budget exhausted"; has out.txt "NOT certified to the gap"
    run 2 "$UAVSEC" eval s/plan.csv --certify --bound-only; has err.txt "--certify and --bound-only"
    run 2 "$UAVSEC" eval s/plan.csv --certify --certify-gap -1; has err.txt "certify-gap"
    run 2 "$UAVSEC" eval s/plan.csv --certify --certify-budget 0; has err.txt "certify-budget"
    run 2 "$UAVSEC" eval s/plan.csv --certify-gap 0.01; has err.txt "requires --certify"
    # compare --certify: the two columns, the same certified SEE as eval's.
    run 0 "$UAVSEC" compare --planners straight --option straight:beam=eve --out cmp --no-plots --quiet --certify
    head -1 cmp/compare.csv | grep -q ",see_certified_bit_per_hz_per_j,uncertified_slots$" || fail "compare.csv lacks the certified columns"
    /usr/bin/python3 - cmp/compare.json c.json <<'PY' || fail "compare's certified SEE differs from eval's"
import json, sys
p = json.load(open(sys.argv[1]))["planners"][0]
e = json.load(open(sys.argv[2]))["totals"]
assert p["see_certified_bit_per_hz_per_j"] == e["see_certified_bit_per_hz_per_j"], (p, e)
assert p["uncertified_slots"] == e["uncertified_slots"]
PY
    run 0 "$UAVSEC" compare --planners straight --out plain --no-plots --quiet
    ! grep -q certified plain/compare.csv plain/compare.json || fail "compare without --certify wrote certificate columns"
    run 2 "$UAVSEC" compare --planners straight --out bad --no-plots --certify --bound-only; has err.txt "excludes"
    ;;
  bad_flags)
    run 2 "$UAVSEC" eval --bogus plan.csv; has err.txt "bogus"
    run 2 "$UAVSEC" frobnicate
    run 2 "$UAVSEC"
    run 2 "$UAVSEC" plan straight
    run 2 "$UAVSEC" eval a.yaml b.csv c.csv
    ;;
  bad_scenario)
    sed 's/  frequency_hz:/  frequncy_hz:/' "$SRC/scenarios/paper.yaml" >bad.yaml
    run 2 "$UAVSEC" scenario check bad.yaml
    has err.txt "bad.yaml:9:3: error: unknown key 'radio.frequncy_hz'; did you mean 'radio.frequency_hz'?"
    "$UAVSEC" plan straight --out plan.csv >/dev/null || fail "plan straight"
    echo keep >eval.json
    run 2 "$UAVSEC" eval bad.yaml plan.csv --json eval.json
    [ "$(cat eval.json)" = keep ] || fail "a failed run touched the existing output"
    run 2 "$UAVSEC" scenario check missing.yaml; has err.txt "missing.yaml: cannot open scenario file"
    sed 's/max_speed_mps: 15.0/max_speed_mps: 5.0/' "$SRC/scenarios/paper.yaml" >slow.yaml
    run 2 "$UAVSEC" plan straight slow.yaml --out p2.csv; has err.txt "impossible mission"
    [ ! -e p2.csv ] || fail "plan written for an impossible mission"
    ;;
  bad_plan)
    "$UAVSEC" plan straight --out plan.csv >/dev/null || fail "plan straight"
    sed '6s/^3,3,-70,/3,3,abc,/' plan.csv >nonnum.csv
    echo keep >eval.json
    run 2 "$UAVSEC" eval nonnum.csv --json eval.json
    has err.txt "nonnum.csv:6: row 3, column 'x': 'abc' is not a number"
    [ "$(cat eval.json)" = keep ] || fail "a failed run touched the existing output"
    head -n 31 plan.csv >short.csv
    run 2 "$UAVSEC" eval short.csv; has err.txt "29 data rows, the scenario needs N + 1 = 41"
    cut -d, -f1-39 plan.csv >narrow.csv
    run 2 "$UAVSEC" eval narrow.csv; has err.txt "missing column 'w15_im'"
    run 2 "$UAVSEC" eval nothere.csv; has err.txt "nothere.csv: cannot open plan file"
    ;;
  invalid_plan)
    "$UAVSEC" plan straight --out plan.csv >/dev/null || fail "plan straight"
    # Row 3 jumps 30 m sideways: slots 3 and 4 exceed V_max dt = 15 m.
    awk -F, 'BEGIN{OFS=","} NR==6{$4=30} {print}' plan.csv >fast.csv
    run 3 "$UAVSEC" eval fast.csv --json fast.json
    has err.txt "not a valid plan"; has err.txt "row 3: speed:"; has err.txt "row 4: speed:"
    has fast.json '"valid": false'
    ;;
  odd_inputs)
    "$UAVSEC" plan straight --out plan.csv >/dev/null || fail "plan straight"
    sed 's/radius_m: 50.0/radius_m: "50"/' "$SRC/scenarios/paper.yaml" >quoted.yaml
    run 2 "$UAVSEC" scenario check quoted.yaml; has err.txt "'eve.radius_m' must be a number, found the string \"50\""
    sed 's/nx: 4 /nx: 99999999999 /' "$SRC/scenarios/paper.yaml" >bigint.yaml
    run 2 "$UAVSEC" scenario check bigint.yaml; has err.txt "out of the range of an integer"
    : >empty.yaml
    run 2 "$UAVSEC" scenario check empty.yaml; has err.txt "the scenario file is empty"
    mkdir adir
    run 2 "$UAVSEC" eval adir; has err.txt "adir: is a directory, not a plan file"
    printf '\xEF\xBB\xBF' | cat - plan.csv >bom.csv
    run 0 "$UAVSEC" eval bom.csv --bound-only
    sed '4s/^1,1,/0x1,1,/' plan.csv >hex.csv
    run 2 "$UAVSEC" eval hex.csv; has err.txt "row 1, column 'n': '0x1' is not a number"
    cp plan.csv keep.csv
    run 2 "$UAVSEC" eval keep.csv --json keep.csv; has err.txt "is the input file"
    cmp keep.csv plan.csv || fail "the input was overwritten"
    run 2 "$UAVSEC" eval plan.csv --json /nonexistent/dir/x.json; has err.txt "cannot write '/nonexistent/dir/x.json'"
    run 2 "$UAVSEC" eval plan.csv --json ""
    sed 's/radius_m: 50.0/radius_m: 5000.0/' "$SRC/scenarios/paper.yaml" >wide.yaml
    run 2 "$UAVSEC" eval wide.yaml plan.csv; has err.txt "use the bound only: uavsec eval --bound-only"
    run 0 "$UAVSEC" eval wide.yaml plan.csv --bound-only
    ;;
  run)
    run 0 "$UAVSEC" run --planner straight --option beam=eve --out out --quiet
    for f in plan.csv flown.csv slots.csv summary.json; do [ -s "out/$f" ] || fail "run did not write $f"; done
    has out/summary.json '"status": "ok"'
    [ "$(wc -l <out/slots.csv)" = 41 ] || fail "slots.csv should have a header and 40 rows"
    # eval on the run's plan.csv gives the planned figures of summary.json.
    run 0 "$UAVSEC" eval out/plan.csv --json eval.json
    /usr/bin/python3 - out/summary.json eval.json <<'PY' || fail "eval of plan.csv differs from summary.json"
import json, sys
s = json.load(open(sys.argv[1]))["planned"]
e = json.load(open(sys.argv[2]))["totals"]
for k, v in e.items():
    assert abs(s[k] - v) <= 1e-12 * max(1.0, abs(v)), (k, s[k], v)
PY
    run 2 "$UAVSEC" run --planner straight --option beam=sideways --out out2; has err.txt "planner 'straight': option beam=sideways"
    run 2 "$UAVSEC" run --planner nope --out out2; has err.txt "unknown planner 'nope'; built-in planners: direct, eve-oriented, fixed-antenna, proposed, robust, straight"
    run 2 "$UAVSEC" run --planner straight; has err.txt "--out DIR is required"
    touch afile
    run 2 "$UAVSEC" run --planner straight --out afile; has err.txt "cannot use 'afile' as the output folder"
    run 2 "$UAVSEC" run --planner straight --option beam=eve --option beam=zero --out out3; has err.txt "given twice"
    run 0 "$UAVSEC" run --list; has out.txt "direct"; has out.txt "robust"
    run 2 "$UAVSEC" run --planner proposed --option objective=mean --out out4; has err.txt "objective 'mean' (valid: bound, worst)"
    [ ! -e out4 ] || fail "a bad objective= left an output folder"
    # A broken rule names the option key typed, not the struct field behind it.
    run 2 "$UAVSEC" run --planner robust --option robust_rounds=0 --option trust_region_m=-1 --out out5
    has err.txt "planner 'robust': option robust_rounds=0: must be >= 1"
    has err.txt "option trust_region_m=-1: must be > 0"
    [ ! -e out5 ] || fail "a bad robust_rounds= left an output folder"
    ;;
  compare)
    # The README's main job: no arguments but the folder (the default is ./compare).
    run 0 "$UAVSEC" compare --out out
    for p in proposed eve-oriented direct fixed-antenna robust; do
      has out.txt "$p "
      for f in plan.csv flown.csv slots.csv summary.json iterations.csv; do [ -s "out/$p/$f" ] || fail "no $p/$f"; done
    done
    has out.txt "  ceiling      r_u,max / min_v P_UAV(v)"
    for f in compare.csv compare.json energy_per_iteration.png see_per_iteration.png trajectories.png; do
      [ -s "out/$f" ] || fail "compare did not write $f"
    done
    [ "$(wc -l <out/compare.csv)" = 6 ] || fail "compare.csv should have a header and 5 rows"
    # Same seed, same numbers exactly (every column but the wall times; the
    # four planners that take a second, robust's twice-run check is in the
    # robust case) and, from the same data, the same figures.
    run 0 "$UAVSEC" compare --out again --quiet --no-plots --planners proposed,eve-oriented,direct,fixed-antenna
    grep -v '^robust,' out/compare.csv >four.csv
    close four.csv again/compare.csv --rtol 0 || fail "a second compare gave other numbers"
    cp -r out redraw && rm redraw/*.png
    run 0 /usr/bin/python3 "$SRC/tools/plot_compare.py" redraw
    for f in energy_per_iteration.png see_per_iteration.png trajectories.png figures.json; do
      cmp "out/$f" "redraw/$f" || fail "$f differs when drawn twice from the same data"
    done
    # ... and they are the table and figures of docs/results.md: the same
    # numbers, and the figures drawn from the same data (figures.json holds
    # every number, name and colour the three PNGs show). But robust's: its
    # cutting planes take discrete steps (which eve points are kept, which
    # rounds the worst-case search accepts), so rounding of another BLAS or
    # CPU leads it to another nearby local optimum (measured: 1 % apart);
    # its properties are checked below instead.
    check_blas out/compare.json
    # ma_energy_j (~1 J of 8 075) is a sum of |phi[n] - phi[n-1]| terms,
    # so 1e-4 of its own size is not what the solvers pin: each angle is
    # pinned to 1e-4 of its range pi/2 (numbers_close.py), each difference
    # to twice that, and E_MA grows by ~P_base / omega = 2 / pi J per rad
    # turned (docs/model.md, eq. 10): 40 slots x 0.64 J/rad x 3.1e-4 rad
    # = 8e-3 J absolute (measured under OpenBLAS: 1.7e-4 J).
    close "$SRC/docs/figures/paper_compare.csv" out/compare.csv --skip-name robust --atol ma_energy_j=8e-3 ||
      fail "compare differs from docs/figures/paper_compare.csv (regenerate on purpose: tools/regenerate_figures.sh)"
    close "$SRC/docs/figures/paper_compare_figures.json" out/figures.json --skip-name robust ||
      fail "the figures' data differ from docs/figures/paper_compare_figures.json (regenerate on purpose: tools/regenerate_figures.sh)"
    # The bound's planners: the SEE history never decreases and proposed's
    # SEE beats every baseline's. robust: its history by the worst case
    # never decreases, and its worst case beats every other planner's.
    /usr/bin/python3 - out <<'PY' || fail "AO properties"
import csv, json, sys
d = sys.argv[1]
j = json.load(open(d + "/compare.json"))
see = {p["name"]: p["see_bound_bit_per_hz_per_j"] for p in j["planners"] if p["name"] != "robust"}
worst = {p["name"]: p["see_worst_bit_per_hz_per_j"] for p in j["planners"]}
assert all(see["proposed"] >= v for v in see.values()), see
assert all(worst["robust"] >= v for v in worst.values()), worst
assert all(p["status"] == "ok" for p in j["planners"]), [p["status"] for p in j["planners"]]
for name in worst:
    column = "see_worst_bit_per_hz_per_j" if name == "robust" else "see_bound_bit_per_hz_per_j"
    h = [float(r[column]) for r in csv.DictReader(open(f"{d}/{name}/iterations.csv"))]
    assert len(h) >= 2 and all(b >= a for a, b in zip(h, h[1:])), (name, h)
PY
    ;;
  compare_urban)
    # The urban acceptance run (docs/results.md, "Urban"): every planner's
    # plan is collision-free (the engine rejects a colliding command, so all
    # five completing says so; the flown paths too), the proposed planner's
    # SEE by the bound is at least each baseline's, robust's worst case is
    # at least every other planner's, and the direct baseline detours
    # around the tower that blocks the straight line.
    run 0 "$UAVSEC" compare "$SRC/scenarios/urban.yaml" --out urban --quiet
    [ -s urban/trajectories.png ] || fail "no trajectory figure"
    /usr/bin/python3 - urban <<'PY' || fail "urban acceptance"
import csv, json, sys
d = sys.argv[1]
rows = {r["planner"]: r for r in csv.DictReader(open(f"{d}/compare.csv"))}
assert set(rows) == {"proposed", "eve-oriented", "direct", "fixed-antenna", "robust"}, rows.keys()
for name, r in rows.items():
    assert r["status"] == "ok", (name, r["status"])
    summary = json.load(open(f"{d}/{name}/summary.json"))
    assert summary["flown"]["violations"] == [], (name, summary["flown"]["violations"])
see = {n: float(r["see_bound_bit_per_hz_per_j"]) for n, r in rows.items() if n != "robust"}
for n in see:
    assert see["proposed"] >= see[n], see
worst = {n: float(r["see_worst_bit_per_hz_per_j"]) for n, r in rows.items()}
assert all(worst["robust"] >= v for v in worst.values()), worst
# The straight line would cross the 70 m tower over x in [40, 70], |y| <= 15.
plan = (line for line in open(f"{d}/direct/plan.csv") if not line.startswith("#"))  # its scenario line
ys = [float(r["y"]) for r in csv.DictReader(plan) if 30 <= float(r["x"]) <= 80]
assert ys and min(abs(y) for y in ys) > 15 + 5, ys
buildings = json.load(open(f"{d}/compare.json"))["buildings"]
assert len(buildings["boxes"]) == 3 and len(buildings["cylinders"]) == 1, buildings
PY
    # ... and it is the table and the figures' data of docs/results.md
    # (urban_trajectories.png is drawn from that data), to the solvers'
    # accuracy, but for the worst-case columns: in a city the worst-case
    # search is not a continuous function of the plan (docs/results.md,
    # "Urban": a 1e-7 change of a plan under another BLAS moves a mission's
    # worst-case SEE by up to 0.7 %), so no solver tolerance bounds them.
    check_blas urban/compare.json
    close "$SRC/docs/figures/urban_compare.csv" urban/compare.csv --skip-name robust --atol ma_energy_j=8e-3 \
        --skip-suffix _worst --skip-suffix worst_bit_per_hz --skip-suffix worst_bit_per_hz_per_j ||
      fail "compare differs from docs/figures/urban_compare.csv (regenerate on purpose: tools/regenerate_figures.sh)"
    close "$SRC/docs/figures/urban_compare_figures.json" urban/figures.json --skip-name robust \
        --skip-suffix see_worst_bit_per_hz_per_j ||
      fail "the figures' data differ from docs/figures/urban_compare_figures.json (regenerate on purpose: tools/regenerate_figures.sh)"
    # The skipped per-iteration worst case ends at this run's own value.
    /usr/bin/python3 - urban <<'PY' || fail "figures.json's last worst case is not compare.csv's"
import csv, json, sys
d = sys.argv[1]
rows = {r["planner"]: r for r in csv.DictReader(open(f"{d}/compare.csv"))}
for p in json.load(open(f"{d}/figures.json"))["compare"]["planners"]:
    assert p["iterations"]["see_worst_bit_per_hz_per_j"][-1] == float(rows[p["name"]]["see_worst_bit_per_hz_per_j"]), p["name"]
PY
    # The worst-case columns, planned and flown, are checked on the committed
    # plans instead. First, this run's plans are those plans to the solvers'
    # accuracy: positions, angles and times, each column scaled by its
    # largest value (angles pass through 0). The beam weights are left out:
    # the beam SDP's argmax is pinned only to ~sqrt(objtol) of the beam
    # (measured up to 2.2e-3 per component under OpenBLAS); what they do is
    # in the rates and SEEs compared above.
    for p in proposed eve-oriented direct fixed-antenna; do
      close "$SRC/docs/figures/urban_plans/$p.csv" "urban/$p/plan.csv" --series --skip-suffix _re --skip-suffix _im ||
        fail "the $p plan differs from docs/figures/urban_plans/$p.csv (regenerate on purpose: tools/regenerate_figures.sh)"
    done
    # Then the committed plans, replayed (max_iterations=0 keeps a given
    # plan): nothing runs a solver or calls BLAS (Eigen, and SUNDIALS'
    # explicit ERK for the flight), so builds differ only by rounding.
    # Measured: identical bits between Release and Debug and between the
    # reference BLAS and OpenBLAS. The 1e-8 allows for an adaptive step of
    # the flight integrator that rounding flips (its rtol); since the city
    # worst case is not continuous in the path, even that could move the
    # flown worst case further, and this check would then fail and say so.
    replay=()
    for p in proposed eve-oriented direct fixed-antenna; do
      replay+=(--option "$p:init=$SRC/docs/figures/urban_plans/$p.csv" --option "$p:max_iterations=0")
    done
    # (robust's plan is not replayed: it is not committed, its digits vary
    # with the BLAS, and its row was checked by its properties above.)
    run 0 "$UAVSEC" compare "$SRC/scenarios/urban.yaml" --out replay --quiet --no-plots \
        --planners proposed,eve-oriented,direct,fixed-antenna "${replay[@]}"
    grep -v '^robust,' "$SRC/docs/figures/urban_compare.csv" >urban_four.csv
    close urban_four.csv replay/compare.csv --skip-suffix ao_iterations --rtol 1e-8 ||
      fail "the committed urban plans, replayed, differ from docs/figures/urban_compare.csv"
    ;;
  compare_bad)
    run 2 "$UAVSEC" compare --out o --planners proposed,nope; has err.txt "unknown planner 'nope'"
    run 2 "$UAVSEC" compare --out o --planners direct,direct; has err.txt "planner 'direct' listed twice"
    run 2 "$UAVSEC" compare --out o --planners direct, ; has err.txt "has an empty name"
    run 2 "$UAVSEC" compare --out o --option max_iterations=3; has err.txt "expected PLANNER:KEY=VALUE"
    run 2 "$UAVSEC" compare --out o --planners direct --option straight:beam=eve; has err.txt "names planner 'straight', which is not listed"
    run 2 "$UAVSEC" compare --out o --planners direct --option direct:max_iterations=x; has err.txt "option max_iterations=x is not a number"
    run 2 "$UAVSEC" compare --out o --planners straight --option straight:init=p.csv; has err.txt "planner 'straight' has no option 'init'"
    run 2 "$UAVSEC" compare --out o --planners direct --option direct:init=missing.csv; has err.txt "missing.csv"
    touch afile
    run 2 "$UAVSEC" compare --out afile --planners direct; has err.txt "cannot use 'afile' as the output folder"
    run 2 "$UAVSEC" compare --out o --planners direct --option direct:init=; has err.txt "option init= needs a plan file"
    run 2 "$UAVSEC" compare --out o --planners ../up; has err.txt "cannot be a folder name under --out"
    [ ! -e o ] || fail "a rejected compare created its output folder"
    # A valid initial plan is taken; --no-plots draws nothing.
    "$UAVSEC" plan straight --out p.csv >/dev/null || fail "plan straight"
    run 0 "$UAVSEC" compare --out ok --planners direct,straight --option direct:init=p.csv \
        --option direct:max_iterations=1 --option straight:beam=eve --no-plots --bound-only
    check_blas ok/compare.json
    [ -s ok/compare.csv ] && [ ! -e ok/trajectories.png ] || fail "--no-plots"
    has ok/direct/iterations.csv "iteration,see_bound"
    # A non-iterative planner next to an AO one: the figures are still drawn.
    run 0 "$UAVSEC" compare --out mixed --planners direct,straight --option direct:max_iterations=1 --bound-only
    [ -s mixed/trajectories.png ] && [ -s mixed/see_per_iteration.png ] || fail "figures with a non-AO planner"
    # Into the folder of that run: its figures go (they no longer match the
    # data), and so does the planner no longer listed; a user's file stays.
    echo note >mixed/notes.txt
    run 0 "$UAVSEC" compare --out mixed --planners straight --no-plots --bound-only
    [ ! -e mixed/see_per_iteration.png ] && [ ! -e mixed/figures.json ] || fail "a stale figure was left next to new data"
    [ ! -e mixed/direct ] || fail "the folder of a planner no longer listed was left"
    [ -s mixed/notes.txt ] || fail "a file no uavsec run wrote was removed"
    ;;
  montecarlo)
    run 0 "$UAVSEC" montecarlo --planners straight,direct --option straight:beam=eve --option direct:max_iterations=1 \
        --samples 3000 --threads 1 --out one
    has out.txt "95% CI"; has out.txt "straight "; has out.txt "direct "
    for f in montecarlo.json trials.csv run-info.json see_cdf.png; do [ -s "one/$f" ] || fail "no $f"; done
    [ "$(wc -l <one/trials.csv)" = 3001 ] || fail "trials.csv should have a header and 3000 rows"
    has one/trials.csv "see_bit_per_hz_per_j.direct"
    # Bit-identical with two threads; timings only in run-info.json.
    run 0 "$UAVSEC" montecarlo --planners straight,direct --option straight:beam=eve --option direct:max_iterations=1 \
        --samples 3000 --threads 2 --out two --no-plots --quiet
    cmp one/montecarlo.json two/montecarlo.json || fail "montecarlo.json differs between 1 and 2 threads"
    cmp one/trials.csv two/trials.csv || fail "trials.csv differs between 1 and 2 threads"
    has two/run-info.json '"threads": 2'
    check_blas two/run-info.json
    grep -q wall_time one/montecarlo.json && fail "montecarlo.json holds a timing"
    # --trials none: the same montecarlo.json, no trials.csv, and the CDF
    # figure drawn from montecarlo.json's see_cdf to the same data; into the
    # earlier run's folder, its trials.csv goes (it no longer matches).
    run 0 "$UAVSEC" montecarlo --planners straight,direct --option straight:beam=eve --option direct:max_iterations=1 \
        --samples 3000 --threads 2 --out one_none --trials none
    cmp one/montecarlo.json one_none/montecarlo.json || fail "montecarlo.json differs with --trials none"
    [ ! -e one_none/trials.csv ] || fail "--trials none wrote trials.csv"
    cmp one/figures.json one_none/figures.json || fail "the CDF's data differ with --trials none"
    has out.txt "wrote one_none/montecarlo.json, run-info.json"
    run 0 "$UAVSEC" montecarlo --planners straight --samples 100 --out two --no-plots --quiet --trials none
    [ ! -e two/trials.csv ] || fail "the earlier run's trials.csv was left beside new statistics"
    # Bad input: exit 2, nothing written.
    run 2 "$UAVSEC" montecarlo --trials json --out bad; has err.txt "--trials json (valid: csv, none)"
    run 2 "$UAVSEC" montecarlo --mode sideways --out bad; has err.txt "--mode sideways (valid: evaluate, replan)"
    run 2 "$UAVSEC" montecarlo --distribution flat --out bad; has err.txt "--distribution flat"
    run 2 "$UAVSEC" montecarlo --samples 0 --out bad; has err.txt "samples = 0"
    run 2 "$UAVSEC" montecarlo --distribution gaussian --sigma-m -1 --out bad; has err.txt "sigma_m = -1"
    run 2 "$UAVSEC" montecarlo --planners nope --out bad; has err.txt "unknown planner 'nope'"
    [ ! -e bad ] || fail "a rejected montecarlo created its output folder"
    ;;
  robust)
    # The robust planner end to end on an 8-slot paper mission, few rounds:
    # run flies it (its worst-case SEE above proposed's, read from the
    # summaries), montecarlo --mode replan plans it per trial.
    "$UAVSEC" scenario show | sed 's/^  num_slots: 40 /  num_slots: 8 /' >s8.yaml
    grep -q "num_slots: 8" s8.yaml || fail "could not write the 8-slot scenario"
    light=(--option robust_rounds=6 --option robust_joint_rounds=2 --option worst_iterations=1)
    run 0 "$UAVSEC" run s8.yaml --planner robust "${light[@]}" --out r --quiet
    # Same build, same input: the same plan to the last digit.
    run 0 "$UAVSEC" run s8.yaml --planner robust "${light[@]}" --out r2 --quiet
    cmp r/plan.csv r2/plan.csv || fail "two robust runs gave different plans"
    run 0 "$UAVSEC" run s8.yaml --planner proposed --out p --quiet
    /usr/bin/python3 - r/summary.json p/summary.json <<'PY' || fail "robust's worst-case SEE is not above proposed's"
import json, sys
r, p = (json.load(open(f))["planned"]["see_worst_bit_per_hz_per_j"] for f in sys.argv[1:3])
print(f"robust {r:.6f} proposed {p:.6f}")
sys.exit(0 if r > p else 1)
PY
    run 0 "$UAVSEC" montecarlo s8.yaml --mode replan --planners robust --samples 2 --threads 1 --no-plots --quiet \
        --option robust:robust_rounds=4 --option robust:robust_joint_rounds=1 --option robust:worst_iterations=1 --out mc
    /usr/bin/python3 -c "import json,sys; p=json.load(open('mc/montecarlo.json'))['planners'][0]; sys.exit(p['failed_trials'] != 0 or p['trials'] != 2)" ||
      fail "replan with robust failed a trial"
    ;;
  montecarlo_paper)
    # The acceptance run of docs/results.md: 100 000 trials, four planners.
    run 0 "$UAVSEC" montecarlo --samples 100000 --out paper --quiet
    check_blas paper/run-info.json
    # outage_probability_slot is a count share (outage trial-slots / 4e6):
    # a slot's outage flips only if r_u - r_e is within the rates' change
    # of 0. Assumed: each rate moves by up to 1e-4 (an assumption, since
    # r_e at a drawn eve depends on the beams, which move more; checked by
    # measurement: the rates moved by <= 1e-7 and 0 or 1 slots flipped,
    # docs/performance.md), so r_u - r_e by up to 2e-4 of the larger rate;
    # in the committed run at most 30 of the 4e6
    # trial-slots of any planner are (build/bench/uavsec_outage_margin
    # PLAN 2e-4 on the four plans: 13, 7, 30, 13), so up to 30 flips =
    # 7.5e-6 may differ. worst_trial.trial stays exact: the two smallest
    # SEEs of every planner differ by >= 2.4e-4 relative, more than twice
    # the tolerance, so no run within it swaps them.
    close "$SRC/docs/figures/paper_montecarlo.json" paper/montecarlo.json --atol outage_probability_slot=7.5e-6 ||
      fail "montecarlo.json differs from docs/figures/paper_montecarlo.json (regenerate on purpose: tools/regenerate_figures.sh)"
    # see_cdf.png is drawn from figures.json: the CDF's vertices, means and bounds.
    close "$SRC/docs/figures/paper_montecarlo_figures.json" paper/figures.json ||
      fail "the CDF's data differ from docs/figures/paper_montecarlo_figures.json (regenerate on purpose: tools/regenerate_figures.sh)"
    ;;
  montecarlo_resume)
    # Replan mode with the instant straight planner: ~1 ms a trial. A run
    # killed mid-way and resumed ends with exactly the uninterrupted result.
    args=(montecarlo --mode replan --planners straight --option straight:beam=eve --samples 12000 --no-plots --quiet)
    run 0 "$UAVSEC" "${args[@]}" --threads 2 --out whole
    # Kill it once its first checkpoint is on disk (written after ~2 s).
    "$UAVSEC" "${args[@]}" --threads 1 --out part --checkpoint ck.txt &
    pid=$!
    for _ in $(seq 300); do [ -s ck.txt ] && break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || fail "the run ended before it could be killed (too fast?)"
    wait "$pid" 2>/dev/null
    [ -s ck.txt ] || fail "no checkpoint after 30 s"
    done_before=$(($(wc -l <ck.txt) - 6))
    [ "$done_before" -gt 0 ] || fail "the checkpoint holds no trial"
    run 0 "$UAVSEC" "${args[@]}" --threads 2 --out part --checkpoint ck.txt
    cmp whole/montecarlo.json part/montecarlo.json || fail "resumed montecarlo.json differs"
    cmp whole/trials.csv part/trials.csv || fail "resumed trials.csv differs"
    has part/run-info.json "\"resumed_trials\": $done_before"
    # A checkpoint inside the output folder survives the runs that continue it.
    short=("${args[@]/12000/300}")
    run 0 "$UAVSEC" "${short[@]}" --threads 2 --out inside --checkpoint inside/ck.txt
    short=("${args[@]/12000/600}")
    run 0 "$UAVSEC" "${short[@]}" --threads 2 --out inside --checkpoint inside/ck.txt
    [ -s inside/ck.txt ] || fail "a run removed the checkpoint it continued inside its output folder"
    has inside/run-info.json '"resumed_trials": 300'
    run 0 "$UAVSEC" "${short[@]}" --threads 2 --out inside --checkpoint inside/ck.txt
    has inside/run-info.json '"resumed_trials": 600'
    # A killed run leaves no temporary trials.csv behind (it has no name until complete).
    ls part | grep -q 'trials.csv.tmp' && fail "a temporary trials.csv was left in the output folder"
    # Another seed or scenario against that checkpoint is refused.
    run 2 "$UAVSEC" "${args[@]}" --seed 2 --out x --checkpoint ck.txt; has err.txt "another seed (1, now 2)"
    sed 's/radius_m: 50.0/radius_m: 40.0/' "$SRC/scenarios/paper.yaml" >small.yaml
    run 2 "$UAVSEC" montecarlo small.yaml "${args[@]:1}" --out x --checkpoint ck.txt; has err.txt "another scenario"
    ;;
  montecarlo_mpi)
    # Two MPI ranks on this machine (run as root in CI: --allow-run-as-root).
    args=(montecarlo --planners straight,direct --option straight:beam=eve --option direct:max_iterations=1
          --samples 20000 --no-plots --quiet)
    # 10000 trials a rank: rank 1 sends them in several blocks (of <= 4096)
    # while rank 0 merges.
    run 0 "$UAVSEC" "${args[@]}" --threads 1 --out single
    mpi=(${UAVSEC_MPIEXEC:-mpirun} --allow-run-as-root --oversubscribe -np 2)
    # In a sanitizer build: LeakSanitizer reports Open MPI's own unfreed memory
    # unless it can name the library (tests/sanitizers/lsan.supp), and some of
    # it comes through libc frames built without frame pointers: unwind
    # precisely (ASAN_OPTIONS means nothing to the Release build). The
    # precise unwinder costs per frame on every malloc: 10 frames, not 30,
    # halve that and still reach Open MPI's (4 do not).
    export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}fast_unwind_on_malloc=0:malloc_context_size=10"
    run 0 "${mpi[@]}" "$UAVSEC" "${args[@]}" --threads 1 --out ranks
    cmp single/montecarlo.json ranks/montecarlo.json || fail "montecarlo.json differs between 1 and 2 ranks"
    cmp single/trials.csv ranks/trials.csv || fail "trials.csv differs between 1 and 2 ranks"
    has ranks/run-info.json '"mpi_ranks": 2'
    check_blas ranks/run-info.json
    # Each rank keeps its own checkpoint file, and a rerun takes its trials from it.
    run 0 "${mpi[@]}" "$UAVSEC" "${args[@]}" --out ck --checkpoint ck.txt
    [ -s ck.txt.rank0of2 ] && [ -s ck.txt.rank1of2 ] || fail "no per-rank checkpoints"
    run 0 "${mpi[@]}" "$UAVSEC" "${args[@]}" --out ck2 --checkpoint ck.txt
    cmp single/trials.csv ck2/trials.csv || fail "a resumed MPI run differs"
    has ck2/run-info.json '"resumed_trials": 10000'
    # Replan mode forks worker processes on every rank (--threads 2): the
    # same files as one process with one thread.
    replan=(montecarlo --mode replan --planners direct,straight --option direct:max_iterations=1 --samples 12
            --no-plots --quiet)
    run 0 "$UAVSEC" "${replan[@]}" --threads 1 --out replan_single
    run 0 "${mpi[@]}" "$UAVSEC" "${replan[@]}" --threads 2 --out replan_ranks
    cmp replan_single/trials.csv replan_ranks/trials.csv || fail "replan trials differ between 1 process and 2 ranks x 2 workers"
    cmp replan_single/montecarlo.json replan_ranks/montecarlo.json || fail "replan montecarlo.json differs under MPI + workers"
    # An error on one rank only (rank 0 cannot write --out) ends every rank, no hang.
    touch afile
    run 2 timeout 60 "${mpi[@]}" "$UAVSEC" "${args[@]}" --out afile
    has err.txt "cannot use 'afile' as the output folder"
    ;;
  map)
    cp "$SRC/scenarios/paper.yaml" city.yaml
    cat >>city.yaml <<'YAML'
environment:
  resolution_m: 1.0
  boxes:
    - {min_xy_m: [40, -10], max_xy_m: [60, 10], height_m: 70}
  cylinders:
    - {center_xy_m: [200, 50], radius_m: 5, height_m: 30}
YAML
    run 0 "$UAVSEC" map city.yaml --out city.bt
    has out.txt "occupied voxels"
    [ "$(head -c 28 city.bt)" = "# Octomap OcTree binary file" ] || fail "city.bt is not an OctoMap binary tree"
    # The written map, loaded back as the map of a scenario without boxes, has the same voxels.
    boxes=$(grep -o '[0-9]* occupied voxels' out.txt)
    cp "$SRC/scenarios/paper.yaml" frommap.yaml
    printf 'environment:\n  map_file: city.bt\n' >>frommap.yaml
    run 0 "$UAVSEC" map frommap.yaml --out again.bt
    has out.txt "$boxes"
    # Bad maps and map flags: exit 2, named.
    printf 'environment:\n  map_file: missing.bt\n' | cat "$SRC/scenarios/paper.yaml" - >missing.yaml
    run 2 "$UAVSEC" map missing.yaml --out x.bt; has err.txt "map file missing.bt: no such file"
    # `scenario check` makes the world too: an unreadable map is not "ok".
    run 2 "$UAVSEC" scenario check missing.yaml; has err.txt "map file missing.bt: no such file"
    run 0 "$UAVSEC" scenario check frommap.yaml; has out.txt "frommap.yaml: ok"
    echo "not a map" >bad.bt
    printf 'environment:\n  map_file: bad.bt\n' | cat "$SRC/scenarios/paper.yaml" - >bad.yaml
    run 2 "$UAVSEC" map bad.yaml --out x.bt; has err.txt "map file bad.bt: not a valid OctoMap binary tree"
    cp bad.bt bad.ot
    printf 'environment:\n  map_file: bad.ot\n' | cat "$SRC/scenarios/paper.yaml" - >badot.yaml
    run 2 "$UAVSEC" map badot.yaml --out x.bt; has err.txt "map file bad.ot: not a valid OctoMap tree"
    printf 'environment:\n  map_file: city.png\n' | cat "$SRC/scenarios/paper.yaml" - >png.yaml
    touch city.png
    run 2 "$UAVSEC" map png.yaml --out x.bt; has err.txt "unknown extension '.png'"
    run 2 "$UAVSEC" map city.yaml --out city.txt; has err.txt "must end in .bt"
    printf 'environment:\n  boxes:\n    - {min_xy_m: [0, 0], max_xy_m: [-1, 5], height_m: -3, roof: 1}\n' |
        cat "$SRC/scenarios/paper.yaml" - >badbox.yaml
    run 2 "$UAVSEC" scenario check badbox.yaml
    has err.txt "unknown key 'environment.boxes[0].roof'"
    has err.txt "environment.boxes[0].height_m = -3"
    has err.txt "environment.boxes[0].min_xy_m"
    [ ! -e x.bt ] || fail "a rejected map was written"
    # show -> check round trip keeps the obstacles.
    run 0 "$UAVSEC" scenario show city.yaml; cp out.txt shown.yaml
    run 0 "$UAVSEC" scenario show shown.yaml; cmp out.txt shown.yaml || fail "environment does not round-trip"
    has shown.yaml "height_m: 70"
    ;;
  plugin)
    run 0 "$UAVSEC" run --plugin "$UAVSEC_EXAMPLE_PLUGIN" --planner example --out out --quiet
    has out/summary.json '"status": "ok"'
    has out/summary.json '"name": "example"'
    run 0 "$UAVSEC" run --plugin "$UAVSEC_EXAMPLE_PLUGIN" --list; has out.txt "example"
    # A planner that throws: named with its slot, earlier slots kept, exit 1.
    run 1 "$UAVSEC" run --plugin "$UAVSEC_EXAMPLE_PLUGIN" --planner example --option fail_at=5 --out bad --quiet
    has err.txt "planner 'example', slot 5: example failure"
    has bad/summary.json '"status": "failed"'
    has bad/summary.json '"failure": "planner failed"'
    [ "$(grep -vc '^#' bad/plan.csv)" = 6 ] || fail "plan.csv should keep rows 0..4"
    # A NaN, an out-of-range angle or a beam of the wrong size from a plugin
    # is that plugin's error at that slot; the 4 completed slots are kept.
    for f in "nan:command has a NaN or infinite value" \
      "out_of_range:infeasible command: row 5: angle_range: phi_x = 10 rad outside [-pi/2, pi/2]" \
      "beam_size:beam has 17 entries, the array has 16"; do
      run 1 "$UAVSEC" run --plugin "$UAVSEC_EXAMPLE_PLUGIN" --planner example --option fail_at=5 \
        --option "fault=${f%%:*}" --out "bad_${f%%:*}" --quiet
      has err.txt "planner 'example', slot 5: ${f#*:}"
      has err.txt "kept the 4 completed slots in bad_${f%%:*}/"
      has "bad_${f%%:*}/summary.json" '"status": "failed"'
      [ "$(grep -vc '^#' "bad_${f%%:*}/plan.csv")" = 6 ] || fail "${f%%:*}: plan.csv should keep rows 0..4"
      [ "$(grep -vc '^#' "bad_${f%%:*}/flown.csv")" = 6 ] || fail "${f%%:*}: flown.csv should keep rows 0..4"
    done
    run 2 "$UAVSEC" run --plugin "$UAVSEC_EXAMPLE_PLUGIN" --planner other --out x; has err.txt "provides planner 'example', not 'other'"
    run 2 "$UAVSEC" run --plugin "$UAVSEC_EXAMPLE_PLUGIN" --planner example --option bogus=1 --out x
    has err.txt "unknown option 'bogus' (valid: beam_norm, fail_at, fault)"
    run 2 "$UAVSEC" run --plugin "$UAVSEC_NOT_A_PLUGIN" --planner example --out x
    has err.txt "is not a uavsec planner plugin: it does not export uavsec_plugin_v1"
    # compare takes the plugin's planner alongside built-in ones.
    run 0 "$UAVSEC" compare --plugin "$UAVSEC_EXAMPLE_PLUGIN" --planners straight,example --out cmp --no-plots --bound-only
    has out.txt "example "; [ -s cmp/example/plan.csv ] || fail "compare with a plugin"
    # A plugin gets what a built-in planner gets: compare's --seed (the
    # example turns its beam's phase by it), a start plan (init=), and its
    # iteration history in compare's outputs.
    for o in s1:1 s1b:1 s2:2; do
      run 0 "$UAVSEC" compare --plugin "$UAVSEC_EXAMPLE_PLUGIN" --planners example --out "${o%%:*}" --no-plots \
        --bound-only --seed "${o##*:}" --quiet
    done
    cmp s1/example/plan.csv s1b/example/plan.csv || fail "the same seed gave the plugin another plan"
    if cmp -s s1/example/plan.csv s2/example/plan.csv; then fail "compare's --seed does not reach the plugin"; fi
    [ "$(wc -l <s1/example/iterations.csv)" = 3 ] || fail "the plugin's two iterations are not in compare's outputs"
    has s1/example/iterations.csv ',"accepted"'
    run 0 "$UAVSEC" run --plugin "$UAVSEC_EXAMPLE_PLUGIN" --planner example \
      --option init="$SRC/docs/figures/paper_plans/robust.csv" --out ini --quiet --bound-only
    # The same doubles (the text may differ: %.17g then, shortest round-trip now).
    /usr/bin/python3 - ini/plan.csv "$SRC/docs/figures/paper_plans/robust.csv" <<'PY' || fail "the plugin did not fly its init plan's path"
import sys
rows = [[[float(c) for c in l.split(",")[2:4]] for l in [l for l in open(f) if not l.startswith("#")][1:]] for f in sys.argv[1:3]]
sys.exit(0 if rows[0] == rows[1] and rows[0] else 1)
PY
    echo "not a library" >fake.so
    run 2 "$UAVSEC" run --plugin ./fake.so --planner example --out x; has err.txt "cannot load plugin './fake.so'"
    run 2 "$UAVSEC" run --plugin ./missing.so --planner example --out x; has err.txt "cannot load plugin './missing.so'"
    ;;
  scenario_show)
    run 0 "$UAVSEC" scenario show; cp out.txt resolved.yaml
    run 0 "$UAVSEC" scenario check resolved.yaml; has out.txt "ok (scenario 'my-scenario'"
    run 0 "$UAVSEC" scenario show resolved.yaml
    cmp out.txt resolved.yaml || fail "show is not a fixed point"
    ;;
  *) fail "unknown case" ;;
esac
echo "PASS [$CASE]"
