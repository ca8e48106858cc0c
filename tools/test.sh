#!/usr/bin/env bash
# The whole test suite from a fresh checkout: install what is missing, build
# with warnings as errors, run every test. This is README's test command and
# what .ci/run calls.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset ci
cmake --build --preset ci -j "$(nproc)"
ctest --preset ci
