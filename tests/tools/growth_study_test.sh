#!/usr/bin/env bash
# tools/growth_study.sh on two small cases: one table row per case, every
# time and memory cell a number, and the 40-slot 4 x 4 row's SEE by the
# bound the committed proposed plan's (docs/figures/paper_compare.csv): to
# the table's rounding (six decimals, 5e-7) plus the relative 1e-4 the
# committed figures are held to under another BLAS (tests/tools/numbers_close.py).
#   growth_study_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
table=$(GROWTH_CASES="40:4 8:2" GROWTH_MC_SAMPLES=200 GROWTH_TIMEOUT=300 bash "$src/tools/growth_study.sh" "$build")
echo "$table"
rows=$(grep -c '^| [0-9]' <<<"$table")
[ "$rows" = 2 ] || { echo "expected 2 rows, got $rows"; exit 1; }
awk -F'|' '/^\| [0-9]/ { for (i = 4; i <= 11; ++i) if ($i !~ /^ *[0-9.]+ *$/) { print "not a number in row: " $0; exit 1 } }' <<<"$table"
want=$(awk -F, 'NR > 1 && $1 == "proposed" { print $3 }' "$src/docs/figures/paper_compare.csv")
got=$(awk -F'|' '$2 ~ / 40 / && $3 ~ /4x4/ { print $12 }' <<<"$table")
awk -v w="$want" -v g="$got" 'BEGIN { d = w - g; if (d < 0) d = -d;
  if (!(d <= 5e-7 + 1e-4 * w)) { printf "SEE bound %s, committed %s\n", g, w; exit 1 } }'
