#!/usr/bin/env bash
# Runs every libFuzzer target of tests/fuzz for SECONDS each (default 60) on
# its committed corpus (tests/fuzz/corpus/<target>, read only) plus a
# working corpus under OUTDIR (default /tmp/uavsec-fuzz), and reports the
# executions, the coverage and any crash, leak, timeout (> 10 s per input:
# the urban scenario's map takes ~2 s to build under ASan on a loaded VM) or
# out-of-memory input (kept in OUTDIR/<target>/crashes/; commit one to
# tests/fuzz/corpus/<target>/ once fixed, and the normal suite replays it:
# FuzzRegressions). Exit 1 if any target found something.
# Usage: tools/fuzz.sh [SECONDS] [OUTDIR] [TARGET...]
# UAVSEC_FUZZ_PRESET=asan uses the asan preset's build (build-asan: the same
# harnesses, coverage on the parsing code only; tools/test.sh's short runs)
# instead of the fuzz preset's (build-fuzz, coverage on every library: the
# long runs of docs/reliability.md).
# Needs the fuzzing toolchain: tools/setup.sh fuzz.
set -uo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
out=${2:-/tmp/uavsec-fuzz}
shift 2 2>/dev/null || shift $#
targets=("$@")
[ ${#targets[@]} -gt 0 ] ||
  targets=(scenario_yaml plan_csv monte_carlo_checkpoint sweep_checkpoint map_file planner_options vary_and_set)
preset=${UAVSEC_FUZZ_PRESET:-fuzz}
case "$preset" in
  fuzz) bindir=build-fuzz ;;
  asan) bindir=build-asan ;;
  *) echo "fuzz.sh: UAVSEC_FUZZ_PRESET must be fuzz or asan" >&2; exit 2 ;;
esac
cmake --preset "$preset" >/dev/null || exit 2
cmake --build --preset "$preset" -j "$(nproc)" --target "${targets[@]/#/fuzz_}" >/dev/null || exit 2
found=0
for t in "${targets[@]}"; do
  mkdir -p "$out/$t/corpus" "$out/$t/crashes"
  dict=()
  [ "$t" = scenario_yaml ] && dict=(-dict=tests/fuzz/scenario.dict)
  ./"$bindir"/tests/fuzz/fuzz_"$t" "$out/$t/corpus" "tests/fuzz/corpus/$t" "${dict[@]}" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$out/$t/crashes/" >"$out/$t/log.txt" 2>&1
  code=$?
  runs=$(grep -a -o 'stat::number_of_executed_units: *[0-9]*' "$out/$t/log.txt" | grep -o '[0-9]*$')
  cov=$(grep -a -E '^#[0-9]+.*(DONE|NEW|REDUCE|pulse)' "$out/$t/log.txt" | tail -1 | grep -a -o 'cov: [0-9]*')
  crashes=$(find "$out/$t/crashes" -type f | wc -l)
  echo "$t: ${runs:-?} executions in ${seconds} s, ${cov:-cov: ?} edges, $crashes finding(s) (exit $code; log $out/$t/log.txt)"
  [ "$code" -eq 0 ] && [ "$crashes" -eq 0 ] || found=1
done
exit $found
