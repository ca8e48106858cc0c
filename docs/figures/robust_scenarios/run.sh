#!/usr/bin/env bash
# The 14 scenarios outside the test suite on which docs/results.md checks
# that robust has the highest worst-case SEE ("Scenarios outside the
# repository"): each the paper's with one change (diff against
# `uavsec scenario show`). Runs `uavsec compare` on each, two at a time,
# and prints robust's worst case against the best other planner's.
#   docs/figures/robust_scenarios/run.sh [UAVSEC_BIN, default build/uavsec] [OUT_DIR, default robust_scenarios_out]
# About 25 minutes on two cores.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=$(realpath "${1:-build/uavsec}")
out=${2:-robust_scenarios_out}
mkdir -p "$out"
one() {
  local f=$1 n
  n=$(basename "$f" .yaml)
  "$bin" compare "$f" --out "$out/$n" --no-plots --quiet >"$out/$n.log" 2>&1 || { echo "$n: compare failed (see $out/$n.log)"; return; }
  /usr/bin/python3 - "$out/$n/compare.csv" "$n" <<'PY'
import csv, sys
rows = {r['planner']: r for r in csv.DictReader(open(sys.argv[1]))}
rob = float(rows['robust']['see_worst_bit_per_hz_per_j'])
see, name = max((float(r['see_worst_bit_per_hz_per_j']), k) for k, r in rows.items() if k != 'robust')
print('%-14s robust %.6f  best other %.6f (%s)  %s  robust planning %.1f s' % (
    sys.argv[2], rob, see, name, 'ok' if rob >= see else 'ROBUST BELOW', float(rows['robust']['planning_time_s'])))
PY
}
export -f one
export bin out
ls "$here"/*.yaml | xargs -P 2 -I{} bash -c 'one {}'
