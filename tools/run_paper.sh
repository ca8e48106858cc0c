#!/usr/bin/env bash
# The main job on the built-in paper scenario (Table I): install what is
# missing, build, write the direct straight-line plan and evaluate it
# (secrecy by the paper's bound and by the true worst case, energy, SEE).
# Outputs go to build/paper/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc)" --target uavsec
mkdir -p build/paper
./build/uavsec plan direct --out build/paper/direct_plan.csv
./build/uavsec eval build/paper/direct_plan.csv --json build/paper/direct_eval.json
