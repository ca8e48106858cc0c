#!/usr/bin/env bash
# The line coverage each fuzz harness reaches in the parser it tests: every
# input of its corpora (the committed one, tests/fuzz/corpus/<harness>, and
# the working corpus a long tools/fuzz.sh run grew, CORPUS_ROOT/<harness>/corpus)
# replayed once by the harness built with clang's source-based coverage (the
# fuzz-coverage preset), then llvm-cov's line counts for the parser's files.
# Usage: tools/fuzz_coverage.sh [CORPUS_ROOT (default /tmp/uavsec-fuzz)] [HARNESS...]
# Needs tools/setup.sh coverage (clang-16, llvm-16).
set -euo pipefail
cd "$(dirname "$0")/.."
root=${1:-/tmp/uavsec-fuzz}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] ||
  targets=(scenario_yaml plan_csv monte_carlo_checkpoint sweep_checkpoint map_file planner_options vary_and_set)
# The files that parse each harness's input (what its coverage is of).
declare -A files=(
  [scenario_yaml]="sim/io/scenario_yaml.cpp models/scenario.cpp"
  [plan_csv]="sim/io/plan_csv.cpp"
  [monte_carlo_checkpoint]="sim/io/monte_carlo_output.cpp"
  [sweep_checkpoint]="sim/io/sweep_output.cpp"
  [map_file]="sim/io/map_io.cpp"
  [planner_options]="planners/registry.cpp"
  [vary_and_set]="sim/io/sweep_grid.cpp sim/io/scenario_settings.cpp"
)
# Where a file also holds code the harness never calls (the checkpoint files
# write the run's outputs too; scenario_yaml.cpp holds --set's key setter,
# map_io.cpp the map writer and the memory probe), the reader's own
# functions as well: a regular expression over their (mangled) names.
declare -A readers=(
  [scenario_yaml]="Loader|ScenarioToYaml"
  [map_file]="ReadMap|LoadedMapVoxels|LoadWorldENS_8ScenarioEd"
  [monte_carlo_checkpoint]="ReadCheckpoint|Join"
  [sweep_checkpoint]="ReadSweepCheckpoint|PointRecordProblem|ParseCsv|CsvCells|CellNumber|SweepCsv|SweepJson|CsvText|ValueJson|McColumns"
)
cmake --preset fuzz-coverage >/dev/null
cmake --build --preset fuzz-coverage -j "$(nproc)" --target "${targets[@]/#/fuzz_}" >/dev/null
out=$(mktemp -d)
for t in "${targets[@]}"; do
  bin=build-fuzz-coverage/tests/fuzz/fuzz_$t
  corpora=("tests/fuzz/corpus/$t")
  [ -d "$root/$t/corpus" ] && corpora+=("$root/$t/corpus")
  dict=()
  [ "$t" = scenario_yaml ] && dict=(-dict=tests/fuzz/scenario.dict)
  LLVM_PROFILE_FILE="$out/$t.profraw" "$bin" -runs=0 "${dict[@]}" "${corpora[@]}" >"$out/$t.log" 2>&1 ||
    { echo "$t: the replay failed (log $out/$t.log)"; exit 1; }
  llvm-profdata-16 merge -sparse "$out/$t.profraw" -o "$out/$t.profdata"
  inputs=$(find "${corpora[@]}" -type f | wc -l)
  # shellcheck disable=SC2086
  llvm-cov-16 report "$bin" -instr-profile="$out/$t.profdata" ${files[$t]} |
    awk -v t="$t" -v n="$inputs" '/^TOTAL|\.cpp/ { lines = $8; missed = $9; cover = $10;
      printf "%-24s %-40s lines %6s, missed %5s: %s  (%d inputs)\n", t, ($1 == "TOTAL" ? "all" : $1), lines, missed, cover, n }'
  if [ -n "${readers[$t]:-}" ]; then
    # shellcheck disable=SC2086
    llvm-cov-16 report "$bin" -instr-profile="$out/$t.profdata" -show-functions ${files[$t]} |
      awk -v t="$t" -v pat="${readers[$t]}" 'NF >= 10 && $1 ~ pat { lines += $5; missed += $6 }
        END { printf "%-24s %-40s lines %6d, missed %5d: %.2f%%\n", t, "the reader'"'"'s functions", lines, missed,
              100 * (lines - missed) / lines }'
  fi
done
echo "profiles and logs: $out"
