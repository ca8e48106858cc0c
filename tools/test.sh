#!/usr/bin/env bash
# The whole test suite from a fresh checkout: install what is missing, then
# the stages asked for:
#   ci    build with warnings as errors, run every test (preset ci);
#   asan  every test again under AddressSanitizer + UndefinedBehaviorSanitizer
#         (preset asan: clang-16, -O2, libstdc++ assertions; leaks checked,
#         Open MPI's own suppressed by library name: tests/sanitizers/);
#   tsan  the threaded tests (Monte Carlo, compare, sweep) under
#         ThreadSanitizer (preset tsan);
#   fuzz  each libFuzzer harness for FUZZ_SECONDS (default 20) on its
#         committed corpus (tools/fuzz.sh, the asan build's harnesses).
# Any sanitizer report fails its test. Without arguments: all = ci asan
# tsan fuzz, README's test command and what .ci/run calls (its time on 2
# cores: README and docs/reliability.md); `bash tools/test.sh ci` for the
# plain build's suite alone.
# Usage: tools/test.sh [STAGE... | all]   (default: all)
set -euo pipefail
cd "$(dirname "$0")/.."
stages=("$@")
[ ${#stages[@]} -gt 0 ] || stages=(all)
[ "${stages[*]}" != all ] || stages=(ci asan tsan fuzz)
for s in "${stages[@]}"; do
  case "$s" in
    ci | asan | tsan | fuzz) ;;
    *) echo "test.sh: unknown stage '$s' (stages: ci asan tsan fuzz, or all)" >&2; exit 2 ;;
  esac
done
# The sanitizer stages need clang-16 and its runtimes (tools/setup.sh fuzz).
if [ "${stages[*]}" = ci ]; then bash tools/setup.sh; else bash tools/setup.sh fuzz; fi
jobs=$(nproc)
stage_start=0
begin() { stage_start=$(date +%s); echo "=== test.sh: $1"; }
end() { echo "=== test.sh: $1 done in $(($(date +%s) - stage_start)) s"; }
for s in "${stages[@]}"; do
  case "$s" in
    ci | asan | tsan)
      begin "$s: configure, build, test"
      cmake --preset "$s"
      cmake --build --preset "$s" -j "$jobs"
      ctest --preset "$s"
      end "$s"
      ;;
    fuzz)
      begin "fuzz: ${FUZZ_SECONDS:-20} s per harness"
      UAVSEC_FUZZ_PRESET=asan bash tools/fuzz.sh "${FUZZ_SECONDS:-20}" "$(mktemp -d)"
      end fuzz
      ;;
  esac
done
