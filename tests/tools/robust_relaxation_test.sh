#!/usr/bin/env bash
# bench/robust_relaxation.cpp's upper bound of every plan's worst-case SEE,
# checked by what must hold of it (docs/results.md, "How far from the best
# robust plan"): it lies between the best worst-case SEE any planner has
# reached (the committed comparisons, robust's included) and the ceiling
# r_u,max / min_v P(v), which drops the eve altogether; its promise holds
# slot by slot on real plans; and the path it writes is a valid plan on
# open ground.
#   robust_relaxation_test.sh RELAXATION_BIN UAVSEC_BIN SOURCE_DIR
set -euo pipefail
relax=$1 uavsec=$2 src=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for name in paper urban; do
  out=$("$relax" "$src/scenarios/$name.yaml" 5 "$work/$name.csv")
  bound=$(sed -n 's/^upper bound .*: \([0-9.e+-]*\) bit\/Hz\/J$/\1/p' <<<"$out")
  [[ -n $bound ]] || { echo "no bound in: $out"; exit 1; }
  # The ceiling of docs/results.md: r_u,max / min_v P_UAV(v) = 9.8462 / 195.78 W.
  best=$(awk -F, 'NR > 1 && $4 > m { m = $4 } END { printf "%.17g", m }' "$src/docs/figures/${name}_compare.csv")
  awk -v b="$bound" -v m="$best" -v c=0.0502927 -v n="$name" 'BEGIN {
    if (!(b >= m)) { printf "%s: bound %s below a reached worst-case SEE %s\n", n, b, m; exit 1 }
    if (!(b <= c)) { printf "%s: bound %s above the ceiling %s\n", n, b, c; exit 1 }
    printf "%s: best reached %s <= bound %s <= ceiling %s\n", n, m, b, c }'
done
# Its path obeys the plan's rules (it ignores buildings, so only on open ground).
"$uavsec" eval "$src/scenarios/paper.yaml" "$work/paper.csv" --bound-only >/dev/null ||
  { echo "paper: the relaxation's path is not a valid plan"; exit 1; }
# The relaxation's promise, slot by slot, on real plans with beams: each
# slot's reward covers the plan's secrecy less its transmit energy's price,
# each step is allowed and priced at most at its propulsion (a bound
# without the cells' slack fails here: measured, steps 36 and 39 of robust's
# paper plan).
# With --two-point (the user's direction bounds the beam's gain) the same
# promise, on the plan that pushes it hardest: robust's, whose beams spare
# the user and jam the disk (measured: halving the correlation bound's
# direction gap, 2 sin(theta/2) -> sin(theta/2), fails its slots 1 - 10).
"$uavsec" run --planner direct --bound-only --quiet --out "$work/direct" >/dev/null
for plan in "$work/direct/plan.csv" "$src/docs/figures/paper_plans/robust.csv"; do
  "$relax" "$src/scenarios/paper.yaml" 5 --check "$plan"
  "$relax" "$src/scenarios/paper.yaml" 5 --check "$plan" --two-point
done
for p in proposed direct; do
  "$relax" "$src/scenarios/urban.yaml" 5 --check "$src/docs/figures/urban_plans/$p.csv"
done
# The two-point reward against 2000 beams made to push it (the two-point
# problem's own optimal family at random positions and panel angles, best
# share and power of each): none may exceed it. Measured: the least margin
# is 0.005 bit/Hz, and halving the correlation bound's direction gap
# (2 sin(theta/2) -> sin(theta/2)) fails probes 1994 and 1998.
"$relax" "$src/scenarios/paper.yaml" 5 --probe 2000 --two-point
# A grid on which no path reaches q_F is said, not a crash.
if "$relax" "$src/scenarios/paper.yaml" 8 "$work/coarse.csv" 2>"$work/err"; then
  echo "grid 8 m: expected a failure"; exit 1
fi
grep -q "no path on this grid reaches q_F" "$work/err"
echo ok
