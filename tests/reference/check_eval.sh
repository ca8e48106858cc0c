#!/usr/bin/env bash
# Cross-check the C++ evaluator against the independent Python reference.
#
#   tests/reference/check_eval.sh UAVSEC_BIN SCENARIO_YAML WORKDIR
#
# For a few plans (straight + zero beam, curved + random beam seeds 1 and 2,
# a 2x2-array variant of the scenario, curved + eve-oriented angles with a
# strong jamming beam) it writes a valid plan with the reference, runs
#   $UAVSEC_BIN eval SCENARIO plan.csv --json actual.json
# evaluates the same plan with the reference and compares the two JSON files
# (tolerances: tests/reference/README.md). Exit status 0 only if every case
# matches. UAVSEC_BIN=none runs the reference parts alone (compares the
# reference with itself), to time them or to check the script.
set -u -o pipefail

if [ $# -ne 3 ]; then
  echo "usage: $0 UAVSEC_BIN SCENARIO_YAML WORKDIR" >&2
  exit 2
fi
BIN=$1
SCN=$2
WD=$3
HERE=$(cd "$(dirname "$0")" && pwd)
PY=/usr/bin/python3
REF="$HERE/reference_eval.py"
mkdir -p "$WD"

if [ "$BIN" != none ] && [ ! -x "$BIN" ]; then
  echo "check_eval: $BIN is not an executable (use 'none' for reference only)" >&2
  exit 2
fi

# 2x2-array variant: edit nx/ny in the jammer block, keep every other line.
$PY - "$SCN" "$WD/scenario_2x2.yaml" <<'EOF' || exit 2
import re, sys
text = open(sys.argv[1]).read()
out, n = re.subn(r"(?m)^(\s+nx:\s*)\d+", r"\g<1>2", text)
out, m = re.subn(r"(?m)^(\s+ny:\s*)\d+", r"\g<1>2", out)
if n != 1 or m != 1:
    sys.exit("check_eval: could not find exactly one nx and one ny in %s" % sys.argv[1])
open(sys.argv[2], "w").write(out)
EOF

# Non-square 3x5 panel with other exponents and eve noise: guards the element
# index order k = a * ny + b and the per-link wiring of the exponents.
$PY - "$SCN" "$WD/scenario_3x5.yaml" <<'EOF' || exit 2
import re, sys
text = open(sys.argv[1]).read()
for key, value in [("nx", "3"), ("ny", "5"), ("bs_eve", "3.2"), ("jammer_eve", "2.5"), ("noise_eve_dbm", "-110.0")]:
    text, n = re.subn(r"(?m)^(\s+%s:\s*)[-0-9.e+]+" % key, r"\g<1>" + value, text)
    if n != 1:
        sys.exit("check_eval: could not find exactly one %s in %s" % (key, sys.argv[1]))
open(sys.argv[2], "w").write(text)
EOF

# name scenario seed path beam angles
CASES="
straight_zero   $SCN                    0 straight zero   random
curved_random1  $SCN                    1 curved   random random
curved_random2  $SCN                    2 curved   random random
array2x2_rand3  $WD/scenario_2x2.yaml   3 curved   random random
array3x5_rand5  $WD/scenario_3x5.yaml   5 curved   random random
curved_eve4     $SCN                    4 curved   eve    eve
"

fail=0
t_ref=0
t_bin=0
now() { date +%s.%N; }
# Seconds arithmetic without bc (not on a minimal Debian): add "a - b + c".
calc() { awk "BEGIN { printf \"%.3f\", $* }"; }
while read -r name scn seed path beam angles; do
  [ -z "$name" ] && continue
  d="$WD/$name"
  mkdir -p "$d"
  t0=$(now)
  if ! $PY "$REF" make-plan --scenario "$scn" --seed "$seed" --path "$path" --beam "$beam" \
        --angles "$angles" --out "$d/plan.csv"; then
    echo "[$name] FAIL: make-plan"; fail=1; continue
  fi
  # the reference and the C++ tool run side by side (2 cores)
  ( s0=$(now)
    $PY "$REF" evaluate --scenario "$scn" --plan "$d/plan.csv" --out "$d/expected.json" \
        2> "$d/reference.log"
    rc=$?
    calc "$(now) - $s0" > "$d/reference.seconds"
    exit $rc ) &
  ref_pid=$!
  t1=$(now)
  bin_ok=1
  if [ "$BIN" != none ]; then
    if ! "$BIN" eval "$scn" "$d/plan.csv" --json "$d/actual.json" > "$d/uavsec.log" 2>&1; then
      bin_ok=0
    fi
  fi
  t2=$(now)
  t_bin=$(calc "$t_bin + $t2 - $t1")
  if ! wait "$ref_pid"; then
    echo "[$name] FAIL: reference evaluate (see $d/reference.log)"; fail=1; continue
  fi
  t_ref=$(calc "$t_ref + $(cat "$d/reference.seconds") + $t1 - $t0")
  [ "$BIN" = none ] && cp "$d/expected.json" "$d/actual.json"
  if [ $bin_ok -eq 0 ]; then
    echo "[$name] FAIL: $BIN eval exited non-zero (see $d/uavsec.log)"; fail=1; continue
  fi
  if $PY "$REF" compare --expected "$d/expected.json" --actual "$d/actual.json" > "$d/compare.txt"; then
    echo "[$name] OK   $(tail -n 1 "$d/compare.txt")"
  else
    echo "[$name] FAIL (details in $d/compare.txt)"
    head -n 20 "$d/compare.txt"
    tail -n 1 "$d/compare.txt"
    fail=1
  fi
done <<< "$CASES"

printf 'check_eval: reference %.1f s, uavsec %.1f s (run side by side): %s\n' "$t_ref" "$t_bin" \
  "$([ $fail -eq 0 ] && echo PASS || echo FAIL)"
exit $fail
