#!/bin/bash
# Growth of time and peak memory (RSS) with the mission's slots and the MA
# array's size (issue 15, docs/performance.md "Growth and memory"): for each
# scenario (the paper's, with num_slots and nx = ny changed), the wall time
# and peak RSS of
#   plan     uavsec run --planner PLANNER --bound-only (plan + fly)
#   eval     uavsec eval SCEN plan.csv               (bound + worst-case search)
#   certify  uavsec eval SCEN plan.csv --certify     (the certificate too)
#   mc       uavsec montecarlo SCEN --planners direct --samples MC_SAMPLES --trials none
# One job at a time (run it alone on the machine). A phase over TIMEOUT
# seconds is reported as such.
#
# usage: tools/growth_study.sh [BUILD_DIR] > table.md
#   GROWTH_CASES="slots:nx ..." (default below), GROWTH_PLANNER (proposed),
#   GROWTH_TIMEOUT (900), GROWTH_MC_SAMPLES (10000)
set -u
build=${1:-build}
u="$build/uavsec"
[ -x "$u" ] || { echo "growth_study.sh: no $u (build first, or name the build folder)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "growth_study.sh: needs GNU time (/usr/bin/time, Debian package 'time': bash tools/setup.sh)" >&2; exit 2; }
cases=${GROWTH_CASES:-"40:4 100:4 200:4 500:4 1000:4 40:2 40:8 40:16"}
planner=${GROWTH_PLANNER:-proposed}
timeout_s=${GROWTH_TIMEOUT:-900}
mc_samples=${GROWTH_MC_SAMPLES:-10000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Runs "$@" under /usr/bin/time; prints "seconds rss_MB" or "timeout -" / "failed -".
measure() {
  local log="$work/time.txt"
  /usr/bin/time -f "%e %M" -o "$log" timeout "$timeout_s" "$@" >"$work/out.txt" 2>"$work/err.txt"
  local rc=$?
  if [ $rc -eq 124 ]; then echo "timeout -"; return; fi
  if [ $rc -ne 0 ]; then echo "failed(rc=$rc) -"; return; fi
  awk 'END { printf "%.2f %.0f\n", $1, $2 / 1024 }' "$log"
}

echo "| slots | array | plan s | plan MB | eval s | eval MB | certify s | certify MB | mc s | mc MB | SEE bound | SEE worst |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for c in $cases; do
  n=${c%%:*}; k=${c##*:}
  scen="$work/s_${n}_${k}.yaml"
  "$u" scenario show | sed -e "s/^  num_slots: 40 /  num_slots: $n /" -e "s/^  nx: 4 /  nx: $k /" \
    -e "s/^  ny: 4 /  ny: $k /" >"$scen"
  "$u" scenario check "$scen" >/dev/null || { echo "growth_study.sh: bad scenario $scen" >&2; exit 1; }
  rm -rf "$work/run"
  read -r plan_s plan_mb < <(measure "$u" run "$scen" --planner "$planner" --bound-only --out "$work/run" --quiet)
  see_b=-; see_w=-; eval_s=-; eval_mb=-; cert_s=-; cert_mb=-
  if [ -s "$work/run/plan.csv" ]; then
    read -r eval_s eval_mb < <(measure "$u" eval "$scen" "$work/run/plan.csv" --json "$work/eval.json")
    if [ -s "$work/eval.json" ]; then
      read -r see_b see_w < <(/usr/bin/python3 -c "
import json, sys
t = json.load(open(sys.argv[1]))['totals']
w = t.get('see_worst_bit_per_hz_per_j')
print('%.6f %s' % (t['see_bound_bit_per_hz_per_j'], '-' if w is None else '%.6f' % w))" "$work/eval.json")
    fi
    read -r cert_s cert_mb < <(measure "$u" eval "$scen" "$work/run/plan.csv" --certify)
  fi
  rm -rf "$work/mc"
  read -r mc_s mc_mb < <(measure "$u" montecarlo "$scen" --planners direct --samples "$mc_samples" --trials none \
    --no-plots --quiet --threads 1 --out "$work/mc")
  echo "| $n | ${k}x$k | $plan_s | $plan_mb | $eval_s | $eval_mb | $cert_s | $cert_mb | $mc_s | $mc_mb | $see_b | $see_w |"
done
