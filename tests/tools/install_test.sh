#!/usr/bin/env bash
# `cmake --install` gives a usable package: the out-of-tree plugin of
# docs/examples/plugin (the one docs/planners.md shows) configures with
# find_package(uavsec) against the installed tree in a temporary prefix,
# builds, and the installed uavsec flies it.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
BUILD=$1
SRC=$2
CASE=install
source "$(dirname "$0")/cli_helpers.sh"

run 0 cmake --install "$BUILD" --prefix "$WORK/prefix"
for f in lib/cmake/uavsec/uavsecConfig.cmake lib/cmake/uavsec/uavsecConfigVersion.cmake \
         include/uavsec/planners/plugin_api.hpp include/uavsec/models/world.hpp bin/uavsec; do
  [ -e "$WORK/prefix/$f" ] || fail "cmake --install did not write $f"
done
run 0 cmake -S "$SRC/docs/examples/plugin" -B plugin -DCMAKE_PREFIX_PATH="$WORK/prefix" -DCMAKE_BUILD_TYPE=Release
run 0 cmake --build plugin
[ -s plugin/libnudge.so ] || fail "the plugin was not built"
run 0 "$WORK/prefix/bin/uavsec" run --plugin ./plugin/libnudge.so --list
has out.txt "nudge"
run 0 "$WORK/prefix/bin/uavsec" run --plugin ./plugin/libnudge.so --planner nudge --option power_share=0.25 \
  --out r --quiet --bound-only
# Its jamming energy by hand: P_J |w|^2 dt per slot, 10 W * 0.25 * 1 s * 40 slots = 100 J.
/usr/bin/python3 - r/summary.json <<'PY' || fail "the plugin's transmit energy is not 100 J"
import json, sys
t = json.load(open(sys.argv[1]))["planned"]["transmit_energy_j"]
assert abs(t - 100.0) < 1e-9, t
PY
run 2 "$WORK/prefix/bin/uavsec" run --plugin ./plugin/libnudge.so --planner nudge --option power_share=2 --out bad
has err.txt "power_share=2: must be in [0, 1]"
# The Python package (docs/python.md), where the README says, when this
# build has it (not the sanitizer builds): importable from there alone.
if [ -e "$BUILD/python/uavsec/__init__.py" ]; then
  pyver=$(/usr/bin/python3 -c 'import sys; print("%d.%d" % sys.version_info[:2])')
  site="$WORK/prefix/lib/python$pyver/dist-packages"
  [ -e "$site/uavsec/__init__.py" ] && ls "$site"/uavsec/_core.*.so >/dev/null 2>&1 ||
    fail "cmake --install did not put the Python package into lib/python$pyver/dist-packages/uavsec"
  (cd "$WORK" && env -u PYTHONPATH PYTHONPATH="$site" /usr/bin/python3 -c '
import sys, uavsec
assert uavsec.__file__.startswith(sys.argv[1]), uavsec.__file__
s = uavsec.Scenario.paper()
print(uavsec.evaluate(s, uavsec.plan(s, "direct")["plan"])["totals"]["see_worst_bit_per_hz_per_j"])' "$site" \
    >py.txt 2>&1) || { cat "$WORK/py.txt"; fail "the installed Python package does not import and evaluate"; }
  # Installed with the default prefix it needs no PYTHONPATH: that folder is
  # on Debian's python3 path (README, docs/python.md).
  env -u PYTHONPATH /usr/bin/python3 -c "import sys; assert '/usr/local/lib/python$pyver/dist-packages' in sys.path" ||
    fail "/usr/local/lib/python$pyver/dist-packages is not on python3's sys.path: README's install path is wrong"
fi
# docs/planners.md shows exactly these two files.
/usr/bin/python3 - "$SRC/docs/planners.md" "$SRC/docs/examples/plugin" <<'PY' || fail "docs/planners.md does not show the example as it is"
import sys, re, pathlib
doc = open(sys.argv[1]).read()
blocks = re.findall(r"```(?:cmake|cpp)\n(.*?)```", doc, re.S)
for name in ("CMakeLists.txt", "nudge.cpp"):
    text = (pathlib.Path(sys.argv[2]) / name).read_text()
    assert text in blocks, f"{name} is not shown verbatim in docs/planners.md"
PY
exit 0
