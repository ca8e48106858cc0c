#!/usr/bin/env bash
# The five sweeps of docs/results.md, "Sweeps" (issue 16), on the paper
# scenario, all five planners (robust included: it takes most of the time,
# ~1 - 10 min a point), 10 000 Monte Carlo trials a point. Each is one
# `uavsec sweep` command, printed before it runs; each keeps a checkpoint,
# so a killed run continues where it stopped when started again.
# Usage: tools/paper_sweeps.sh [OUTDIR (default docs/figures/sweeps)] [NAME...]
#   NAME: jamming_power eve_radius flight_time array_size distance_ratio (default: all),
#   or array_size_four (the array sweep without robust, whose 8 x 8 point
#   takes an hour: issue 12's speed)
# Measured on the 2-vCPU VM, the sweeps sharing the cores: jamming_power
# 13 min, eve_radius 4 min, flight_time 85 min, distance_ratio 31 min,
# array_size_four 12 s; array_size's robust took 15 s to 28 min a point to
# 6 x 6 and 54 min at 8 x 8 (docs/results.md, "Sweeps"). Uses the Release build
# (preset default; UAVSEC_PRESET=ci for build-ci).
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${UAVSEC_PRESET:-default}
case "$preset" in
  default) bindir=build ;;
  ci) bindir=build-ci ;;
  *) echo "paper_sweeps.sh: UAVSEC_PRESET must be default or ci" >&2; exit 2 ;;
esac
out=${1:-docs/figures/sweeps}
shift || true
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(jamming_power eve_radius flight_time array_size distance_ratio)
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)" --target uavsec >/dev/null
u=./$bindir/uavsec
mkdir -p "$out"
for name in "${names[@]}"; do
  planners=proposed,eve-oriented,direct,fixed-antenna,robust
  case "$name" in
    # P_J from 0.1 to 30 W, geometric.
    jamming_power) vary=(--vary jammer.power_w=0.1:30:log7) ;;
    # eps from 5 to 100 m.
    eve_radius) vary=(--vary eve.radius_m=5,10,20,35,50,75,100) ;;
    # T from 30 to 90 s with dt = 1 s (the paper's slot length): N = T.
    flight_time) vary=(--vary mission.flight_time_s,mission.num_slots=30:90:10) ;;
    # N_x x N_y from 2 x 2 to 8 x 8.
    array_size) vary=(--vary jammer.nx,jammer.ny=2,3,4,6,8) ;;
    array_size_four) vary=(--vary jammer.nx,jammer.ny=2,3,4,6,8); planners=proposed,eve-oriented,direct,fixed-antenna ;;
    # d_Bu / d_Be = 0.6 .. 2: the nominal eve moved along its ray from the BS,
    # qe~ = (150, 100) / ratio (d_Be = 180.3 m / ratio; d_Bu = 180.3 m).
    distance_ratio)
      vary=(--vary 'eve.nominal_position_m[0],eve.nominal_position_m[1]=(250,166.666666666667),(187.5,125),(150,100),(120,80),(100,66.6666666666667),(75,50)') ;;
    *) echo "paper_sweeps.sh: unknown sweep '$name'" >&2; exit 2 ;;
  esac
  common=(--planners "$planners" --mc-samples 10000 --quiet)
  echo "+ uavsec sweep ${vary[*]} ${common[*]} --checkpoint $out/$name.ckpt --out $out/$name"
  start=$(date +%s)
  "$u" sweep "${vary[@]}" "${common[@]}" --checkpoint "$out/$name.ckpt" --out "$out/$name"
  echo "  $name: $(($(date +%s) - start)) s"
done
