#!/usr/bin/env bash
# `uavsec sweep` and `--set` (issue 16): one case per acceptance item.
# Usage: sweep_test.sh UAVSEC_BIN SOURCE_DIR CASE
set -uo pipefail
UAVSEC=$1
SRC=$2
CASE=$3
source "$(dirname "$0")/cli_helpers.sh"

# FILE.csv without its timing columns (they differ from run to run).
strip_timings() {
  /usr/bin/python3 - "$@" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
keep = [i for i, h in enumerate(rows[0]) if h not in ("planning_time_s", "wall_time_s")]
for r in rows:
    print(",".join(r[i] for i in keep))
PY
}

case "$CASE" in
  set_everywhere)
    # --set on every command that takes a scenario: the same as the edited file.
    sed 's/power_w: 10.0 /power_w: 5 /' "$SRC/scenarios/paper.yaml" >pj5.yaml
    grep -q "power_w: 5 " pj5.yaml || fail "the edit of the scenario file did not apply"
    run 0 "$UAVSEC" scenario show "$SRC/scenarios/paper.yaml" --set jammer.power_w=5
    cp out.txt set.txt
    run 0 "$UAVSEC" scenario show pj5.yaml
    diff set.txt out.txt || fail "scenario show --set differs from the edited file"
    run 0 "$UAVSEC" scenario check "$SRC/scenarios/paper.yaml" --set jammer.power_w=5
    # The built-in scenario changed is not the paper's: shown as my-scenario, unless named.
    run 0 "$UAVSEC" scenario show --set jammer.power_w=5; has out.txt 'name: "my-scenario"'
    run 0 "$UAVSEC" scenario show --set jammer.power_w=5 --set name=pj5; has out.txt 'name: "pj5"'
    run 0 "$UAVSEC" plan straight --set jammer.nx=2 --out s2.csv
    run 0 "$UAVSEC" eval s2.csv --set jammer.nx=2 --bound-only
    run 2 "$UAVSEC" eval s2.csv --bound-only; has err.txt "was made for scenario"
    run 0 "$UAVSEC" run --planner direct --set jammer.power_w=5 --out r1 --quiet --bound-only
    run 0 "$UAVSEC" run pj5.yaml --planner direct --out r2 --quiet --bound-only
    cmp r1/plan.csv r2/plan.csv || fail "run --set and run on the edited file planned differently"
    has r1/summary.json "--set jammer.power_w=5"
    run 0 "$UAVSEC" compare --planners direct --set jammer.power_w=5 --out c1 --quiet --no-plots --bound-only
    run 0 "$UAVSEC" compare pj5.yaml --planners direct --out c2 --quiet --no-plots --bound-only
    diff <(strip_timings c1/compare.csv) <(strip_timings c2/compare.csv) || fail "compare --set differs from the file"
    run 0 "$UAVSEC" montecarlo --planners direct --samples 200 --set jammer.power_w=5 --out m1 --quiet --no-plots
    run 0 "$UAVSEC" montecarlo pj5.yaml --planners direct --samples 200 --out m2 --quiet --no-plots
    cmp m1/trials.csv m2/trials.csv || fail "montecarlo --set differs from the file"
    run 0 "$UAVSEC" map --set jammer.power_w=5 --out m.bt
    # Bad settings: exit 2, the key and value named, nothing written.
    run 2 "$UAVSEC" compare --planners direct --set jammer.powr=5 --out bad --quiet
    has err.txt "unknown scenario key 'jammer.powr'; did you mean 'jammer.power_w'?"
    [ ! -e bad ] || fail "a bad --set left an output folder"
    run 2 "$UAVSEC" run --planner direct --set jammer.nx=two --out bad
    has err.txt "'jammer.nx' must be an integer, found 'two'"
    run 2 "$UAVSEC" scenario show --set mission.flight_time_s=10
    has err.txt "--set mission.flight_time_s=10: mission.end_m"; has err.txt "impossible mission"
    run 2 "$UAVSEC" scenario show --set jammer.power_w
    has err.txt "expected KEY=VALUE"
    ;;
  matches_compare)
    # Each point's rows are what `uavsec compare --set` and `uavsec
    # montecarlo --set` give there: the same numbers, to the last digit.
    run 0 "$UAVSEC" sweep --vary jammer.power_w=2,8 --planners proposed,direct --mc-samples 300 --out sw \
      --no-plots --quiet --threads 2
    [ "$(wc -l <sw/sweep.csv)" = 5 ] || fail "sweep.csv should have a header and 2 x 2 rows"
    head -1 sw/sweep.csv | grep -q "^jammer.power_w,point,planner,status,see_bound" || fail "sweep.csv header"
    ! head -1 sw/sweep.csv | grep -q "time_s" || fail "sweep.csv holds timings (they differ run to run)"
    i=0
    for pj in 2 8; do
      run 0 "$UAVSEC" compare --planners proposed,direct --set jammer.power_w=$pj --out c$pj --quiet --no-plots
      run 0 "$UAVSEC" montecarlo --planners proposed,direct --samples 300 --set jammer.power_w=$pj --out m$pj \
        --quiet --no-plots
      /usr/bin/python3 - sw/sweep.csv c$pj/compare.csv m$pj/montecarlo.json $pj $i <<'PY' ||
import csv, json, sys
sweep = list(csv.DictReader(open(sys.argv[1])))
comp = list(csv.DictReader(open(sys.argv[2])))
mc = {p["name"]: p for p in json.load(open(sys.argv[3]))["planners"]}
rows = [r for r in sweep if r["jammer.power_w"] == sys.argv[4]]
assert [r["planner"] for r in rows] == [r["planner"] for r in comp], (rows, comp)
for s, c in zip(rows, comp):
    assert s["point"] == sys.argv[5], s["point"]
    for k, v in c.items():
        if k.endswith("time_s"):
            continue
        assert s[k] == v, (s["planner"], k, s[k], v)
    m = mc[s["planner"]]
    for col, value in [("mc_mean_see_bit_per_hz_per_j", m["mean_see_bit_per_hz_per_j"]),
                       ("mc_ci95_low_see_bit_per_hz_per_j", m["ci95_see_bit_per_hz_per_j"][0]),
                       ("mc_ci95_high_see_bit_per_hz_per_j", m["ci95_see_bit_per_hz_per_j"][1]),
                       ("mc_sd_see_bit_per_hz_per_j", m["sd_see_bit_per_hz_per_j"]),
                       ("mc_p5_see_bit_per_hz_per_j", m["see_percentiles_bit_per_hz_per_j"]["p5"]),
                       ("mc_p50_see_bit_per_hz_per_j", m["see_percentiles_bit_per_hz_per_j"]["p50"]),
                       ("mc_p95_see_bit_per_hz_per_j", m["see_percentiles_bit_per_hz_per_j"]["p95"]),
                       ("mc_worst_see_bit_per_hz_per_j", m["worst_trial"]["see_bit_per_hz_per_j"]),
                       ("mc_outage_mission_probability", m["outage_probability_mission"])]:
        assert float(s[col]) == value, (s["planner"], col, s[col], value)
    assert int(s["mc_trials"]) == m["trials"]
PY
        fail "sweep point jammer.power_w=$pj differs from compare/montecarlo there"
      i=$((i + 1))
    done
    # tools/sweep_table.py: the table of a sweep folder, the gains computed from sweep.csv.
    run 0 /usr/bin/python3 "$SRC/tools/sweep_table.py" sw --reference proposed
    has out.txt "| jammer.power_w | proposed | direct | vs direct | ceiling |"
    /usr/bin/python3 - sw/sweep.csv out.txt <<'PY' || fail "sweep_table.py's gain differs from sweep.csv's numbers"
import csv, sys
rows = {(r["point"], r["planner"]): r for r in csv.DictReader(open(sys.argv[1]))}
p, d = (float(rows[("0", n)]["see_worst_bit_per_hz_per_j"]) for n in ("proposed", "direct"))
line = f"| 2 | {p:.6f} | {d:.6f} | {100 * (p - d) / d:+.1f} |"
assert line in open(sys.argv[2]).read(), line
PY
    run 2 /usr/bin/python3 "$SRC/tools/sweep_table.py" sw --reference robust; has err.txt "planner 'robust' is not in"
    # The figure and its data.
    run 0 "$UAVSEC" sweep --vary jammer.power_w=2,8 --vary eve.radius_m=30,50 --planners direct --out fig --quiet
    [ -s fig/sweep_jammer.power_w.png ] && [ -s fig/sweep_eve.radius_m.png ] || fail "sweep figures missing"
    has fig/figures.json '"sweep"'
    # --keep-runs: each point's compare folder, the same compare.csv as compare's own.
    run 0 "$UAVSEC" sweep --vary jammer.power_w=2,8 --planners proposed,direct --out kept --keep-runs --quiet \
      --no-plots --threads 2
    diff <(strip_timings kept/runs/point0/compare.csv) <(strip_timings c2/compare.csv) ||
      fail "the kept point folder's compare.csv differs from compare's"
    [ -s kept/runs/point1/proposed/plan.csv ] || fail "no kept plan"
    # A rerun into the folder without --keep-runs removes the kept runs (stale).
    run 0 "$UAVSEC" sweep --vary jammer.power_w=2,8 --planners direct --out kept --quiet --no-plots
    [ ! -e kept/runs/point0/compare.csv ] || fail "a stale kept run was left"
    ;;
  threads)
    args=(sweep --vary mission.flight_time_s=30:60:10 --planners proposed,direct,fixed-antenna --mc-samples 200
          --no-plots --quiet)
    run 0 "$UAVSEC" "${args[@]}" --threads 1 --out t1
    run 0 "$UAVSEC" "${args[@]}" --threads 2 --out t2
    cmp t1/sweep.csv t2/sweep.csv || fail "sweep.csv differs between 1 and 2 workers"
    cmp t1/sweep.json t2/sweep.json || fail "sweep.json differs between 1 and 2 workers"
    [ "$(wc -l <t1/sweep.csv)" = 13 ] || fail "4 points x 3 planners expected"
    has t2/run-info.json '"workers_per_rank": 2'
    ;;
  resume)
    args=(sweep --vary jammer.power_w=1:12:1 --planners proposed,direct --no-plots --quiet)
    run 0 "$UAVSEC" "${args[@]}" --threads 1 --out whole
    # Killed once a point is in the checkpoint; resumed, the same bytes.
    "$UAVSEC" "${args[@]}" --threads 1 --out part --checkpoint ck.txt &
    pid=$!
    for _ in $(seq 600); do [ "$(cat ck.txt 2>/dev/null | wc -l)" -ge 3 ] && break; sleep 0.05; done
    kill -KILL "$pid" 2>/dev/null || fail "the sweep ended before it could be killed (too fast?)"
    wait "$pid" 2>/dev/null
    done_before=$(($(wc -l <ck.txt) - 2))
    [ "$done_before" -gt 0 ] && [ "$done_before" -lt 12 ] || fail "the checkpoint holds $done_before of 12 points"
    # A torn last line (a kill in the middle of a write) is ignored.
    printf '{"index": 11, "csv": "pla' >>ck.txt
    run 0 "$UAVSEC" "${args[@]}" --threads 2 --out part --checkpoint ck.txt
    has part/run-info.json "\"resumed_points\": $done_before"
    cmp whole/sweep.csv part/sweep.csv || fail "resumed sweep.csv differs"
    cmp whole/sweep.json part/sweep.json || fail "resumed sweep.json differs"
    [ "$(wc -l <ck.txt)" = 14 ] || fail "the checkpoint should hold every point once, the torn line cut off"
    # Everything from the checkpoint the second time.
    run 0 "$UAVSEC" "${args[@]}" --out again --checkpoint ck.txt
    has again/run-info.json '"resumed_points": 12'
    cmp whole/sweep.csv again/sweep.csv || fail "a sweep wholly from its checkpoint differs"
    # --keep-runs across a kill: every point's compare folder is there after the resume.
    "$UAVSEC" "${args[@]}" --threads 1 --out kept --checkpoint kept.ckpt --keep-runs &
    pid=$!
    for _ in $(seq 600); do [ "$(cat kept.ckpt 2>/dev/null | wc -l)" -ge 3 ] && break; sleep 0.05; done
    kill -KILL "$pid" 2>/dev/null || fail "the --keep-runs sweep ended before it could be killed"
    wait "$pid" 2>/dev/null
    run 0 "$UAVSEC" "${args[@]}" --threads 2 --out kept --checkpoint kept.ckpt --keep-runs
    for i in $(seq 0 11); do [ -s kept/runs/point$i/compare.csv ] || fail "kept/runs/point$i lost across the resume"; done
    cmp whole/sweep.csv kept/sweep.csv || fail "the --keep-runs sweep's sweep.csv differs"
    # Resumed into another folder, the kept runs would be split: refused.
    run 2 "$UAVSEC" "${args[@]}" --out kept2 --checkpoint kept.ckpt --keep-runs; has err.txt "written by another sweep"
    # Another sweep against that checkpoint is refused.
    run 2 "$UAVSEC" sweep --vary jammer.power_w=1:12:1 --planners direct --out x --checkpoint ck.txt --quiet
    has err.txt "written by another sweep"
    [ ! -e x ] || fail "a refused checkpoint left an output folder"
    echo garbage >bad.ckpt
    run 2 "$UAVSEC" "${args[@]}" --out y --checkpoint bad.ckpt; has err.txt "not a uavsec sweep checkpoint"
    ;;
  mpi)
    # Five points on two ranks: rank 1 sends two, merged in point order.
    args=(sweep --vary jammer.power_w=1,2,4,8,16 --planners proposed,direct --mc-samples 200 --no-plots --quiet)
    run 0 "$UAVSEC" "${args[@]}" --threads 1 --out single
    mpi=(${UAVSEC_MPIEXEC:-mpirun} --allow-run-as-root --oversubscribe -np 2)
    export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}fast_unwind_on_malloc=0:malloc_context_size=10"  # as cli_test.sh's montecarlo_mpi
    run 0 "${mpi[@]}" "$UAVSEC" "${args[@]}" --threads 1 --out ranks
    cmp single/sweep.csv ranks/sweep.csv || fail "sweep.csv differs between 1 and 2 ranks"
    cmp single/sweep.json ranks/sweep.json || fail "sweep.json differs between 1 and 2 ranks"
    has ranks/run-info.json '"ranks": 2'
    # Per-rank checkpoints, and a rerun that takes every point from them.
    run 0 "${mpi[@]}" "$UAVSEC" "${args[@]}" --out ck1 --checkpoint ck.txt
    [ -s ck.txt.rank0of2 ] && [ -s ck.txt.rank1of2 ] || fail "no per-rank checkpoints"
    run 0 "${mpi[@]}" "$UAVSEC" "${args[@]}" --out ck2 --checkpoint ck.txt
    cmp single/sweep.csv ck2/sweep.csv || fail "a resumed MPI sweep differs"
    has ck2/run-info.json '"resumed_points": 3'  # rank 0's share: points 0, 2, 4
    # A bad checkpoint on rank 1 only stops every rank before the output folder exists.
    echo garbage >ck.txt.rank1of2
    run 2 timeout 60 "${mpi[@]}" "$UAVSEC" "${args[@]}" --out bad --checkpoint ck.txt
    has err.txt "rank 1: checkpoint ck.txt.rank1of2: not a uavsec sweep checkpoint"
    [ ! -e bad ] || fail "a bad checkpoint on rank 1 left an output folder"
    ;;
  bad_vary)
    # Every bad --vary: exit 2, the key and value named, nothing written.
    check() {
      local want=$1; shift
      run 2 "$UAVSEC" sweep --planners direct --out out "$@"
      has err.txt "$want"
      [ ! -e out ] || fail "'$*' left an output folder"
    }
    check "unknown scenario key 'jammer.powr'; did you mean 'jammer.power_w'?" --vary jammer.powr=1,2
    check "'jammer.nx' must be an integer, found '2.5'" --vary jammer.nx=2,2.5
    check "'jammer.power_w' must be a finite number, found 'abc'" --vary jammer.power_w=1,abc
    check "'jammer.power_w' must be a finite number, found 'nan'" --vary jammer.power_w=1,nan
    check "sweep point 1 (mission.flight_time_s=10): mission.end_m" --vary mission.flight_time_s=40,10
    check "impossible mission" --vary mission.flight_time_s=40,10
    check "reversed range: stop 1 < start 5" --vary jammer.power_w=5:1:1
    check "a step of 0" --vary jammer.power_w=1:5:0
    check "an empty range" --vary jammer.power_w=1:5:n0
    check "an empty list of values" --vary jammer.power_w=
    check "an empty value in the list" --vary jammer.power_w=1,,2
    check "'nan' is not a finite number" --vary jammer.power_w=nan:5:1
    check "tuple (1,2,3) has 3 values for 2 keys" --vary 'jammer.nx,jammer.ny=(1,2,3)'
    check "expected KEY=LIST" --vary jammer.power_w
    check "key 'jammer.nx' is varied twice" --vary jammer.nx=2,4 --vary jammer.nx=8
    check "'eve.nominal_position_m' must be a position [x, y, z] of 3 finite numbers, found '[1,2]'" \
      --vary 'eve.nominal_position_m=[1,2],[3,4,0]'
    check "'jammer.power_w' must be a finite number, found '+-5'" --vary jammer.power_w=+-5
    # Every bad point is listed, not only the first.
    run 2 "$UAVSEC" sweep --planners direct --out out --vary jammer.nx=0,4,-1
    has err.txt "sweep point 0 (jammer.nx=0): jammer.nx = 0: must be >= 1"
    has err.txt "sweep point 2 (jammer.nx=-1): jammer.nx = -1: must be >= 1"
    has err.txt "(2 problems; nothing was run or written)"
    run 2 "$UAVSEC" sweep --planners direct --out out; has err.txt "--vary is required"
    # The ranges' values.
    run 0 "$UAVSEC" sweep --planners straight --vary jammer.power_w=0.1:0.5:0.1 --out r1 --no-plots --quiet --bound-only
    [ "$(cut -d, -f1 r1/sweep.csv | tr '\n' ' ')" = "jammer.power_w 0.1 0.2 0.3 0.4 0.5 " ] || fail "0.1:0.5:0.1"
    run 0 "$UAVSEC" sweep --planners straight --vary jammer.power_w=1:100:log3 --out r2 --no-plots --quiet --bound-only
    [ "$(cut -d, -f1 r2/sweep.csv | tr '\n' ' ')" = "jammer.power_w 1 10 100 " ] || fail "1:100:log3"
    run 0 "$UAVSEC" sweep --planners straight --vary 'jammer.nx,jammer.ny=2,(3,4)' --vary eve.radius_m=10:20:n2 \
      --out r3 --no-plots --quiet --bound-only
    [ "$(cut -d, -f1-4 r3/sweep.csv | tr '\n' ' ')" = \
      "jammer.nx,jammer.ny,eve.radius_m,point 2,2,10,0 2,2,20,1 3,4,10,2 3,4,20,3 " ] || fail "tie x grid order"
    # Whole positions as values, alone and in a tuple: quoted in sweep.csv.
    run 0 "$UAVSEC" sweep --planners straight --vary 'eve.nominal_position_m,eve.radius_m=([140,90,0],30),([150,100,0],40)' \
      --out r4 --no-plots --quiet --bound-only
    has r4/sweep.csv '"[140,90,0]",30,0,straight'
    has r4/sweep.csv '"[150,100,0]",40,1,straight'
    /usr/bin/python3 - r4/sweep.json <<'PY' || fail "sweep.json's settings of a whole position"
import json, sys
p = json.load(open(sys.argv[1]))["points"]
assert p[0]["settings"] == {"eve.nominal_position_m": "[140,90,0]", "eve.radius_m": 30.0}, p[0]["settings"]
PY
    ;;
  *)
    fail "unknown case $CASE"
    ;;
esac
echo "PASS [$CASE]"
