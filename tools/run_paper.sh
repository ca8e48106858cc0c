#!/usr/bin/env bash
# The main job on the built-in paper scenario (Table I): install what is
# missing, build, and run `uavsec compare` with no arguments but the output
# folder: the proposed AO planner, the three baselines and the robust
# planner head to head, the table on the terminal, compare.csv/json, each
# planner's run outputs and the paper's three figures, in
# build/paper/compare/ (docs/results.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc)" --target uavsec
mkdir -p build/paper
./build/uavsec compare --out build/paper/compare
