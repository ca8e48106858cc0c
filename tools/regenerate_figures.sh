#!/usr/bin/env bash
# Regenerates every committed result under docs/figures/ together, after a
# change that moves the numbers on purpose (the tests compare against these
# files: tests/tools/cli_test.sh, cases compare, compare_urban and
# montecarlo_paper). Uses the Release build (preset default; UAVSEC_PRESET=ci
# for build-ci) and Debian's reference BLAS/LAPACK, which the committed
# files are documented to be made with (docs/performance.md, "BLAS and
# rounding"), whatever the system selects; it refuses to run without them.
# Everything is made in a temporary folder first and copied only when all
# of it succeeded. Only the wall-time columns change when nothing else did.
# Then update the tables of docs/results.md from the new files, and commit
# the figures, their data and the tables in one commit.
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${UAVSEC_PRESET:-default}
case "$preset" in  # binaryDir of CMakePresets.json
  default) bindir=build ;;
  ci) bindir=build-ci ;;
  *) echo "regenerate_figures.sh: UAVSEC_PRESET must be default or ci (the optimized builds)" >&2; exit 2 ;;
esac
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)" --target uavsec uavsec_outage_margin
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
u=./$bindir/uavsec
lib=/usr/lib/$(gcc -print-multiarch)
[ -e "$lib/blas/libblas.so.3" ] && [ -e "$lib/lapack/liblapack.so.3" ] ||
  { echo "regenerate_figures.sh: the reference BLAS/LAPACK ($lib/blas, $lib/lapack) is not installed (tools/setup.sh)" >&2; exit 2; }
export LD_LIBRARY_PATH="$lib/blas:$lib/lapack${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
"$u" --version
"$u" --version | grep -q "BLAS:   $lib/blas/" || { echo "regenerate_figures.sh: not running with the reference BLAS" >&2; exit 2; }
out=$work/figures
mkdir -p "$out"

"$u" compare --out "$work/paper" --quiet
cp "$work/paper/compare.csv" "$out/paper_compare.csv"
cp "$work/paper/figures.json" "$out/paper_compare_figures.json"
for f in energy_per_iteration.png see_per_iteration.png trajectories.png; do cp "$work/paper/$f" "$out/$f"; done
# robust's plan: tools.robust_relaxation checks the relaxation's promise on it.
mkdir -p "$out/paper_plans"
cp "$work/paper/robust/plan.csv" "$out/paper_plans/robust.csv"

# The per-slot eve rates of proposed and robust (issue 12): bound, search, certificate.
"$u" eval "$work/paper/proposed/plan.csv" --certify --json "$work/eve_proposed.json" >/dev/null
"$u" eval "$work/paper/robust/plan.csv" --certify --json "$work/eve_robust.json" >/dev/null
/usr/bin/python3 tools/plot_eve_rates.py proposed="$work/eve_proposed.json" robust="$work/eve_robust.json" \
  --out "$out/paper_eve_rates.png"

"$u" compare scenarios/urban.yaml --out "$work/urban" --quiet
cp "$work/urban/compare.csv" "$out/urban_compare.csv"
cp "$work/urban/figures.json" "$out/urban_compare_figures.json"
cp "$work/urban/trajectories.png" "$out/urban_trajectories.png"
mkdir -p "$out/urban_plans"
for p in proposed eve-oriented direct fixed-antenna; do cp "$work/urban/$p/plan.csv" "$out/urban_plans/$p.csv"; done

"$u" montecarlo --samples 100000 --out "$work/mc" --quiet
cp "$work/mc/montecarlo.json" "$out/paper_montecarlo.json"
cp "$work/mc/figures.json" "$out/paper_montecarlo_figures.json"
cp "$work/mc/see_cdf.png" "$out/see_cdf.png"

# The Monte Carlo test's outage allowance (cli_test.sh, montecarlo_paper)
# is the largest of these counts: re-check it against the new plans.
for p in proposed eve-oriented direct fixed-antenna; do
  echo -n "$p: "; "./$bindir/bench/uavsec_outage_margin" "$work/paper/$p/plan.csv" 2e-4
done
cp -r "$out"/. docs/figures/
echo "regenerated docs/figures; update docs/results.md's tables"
