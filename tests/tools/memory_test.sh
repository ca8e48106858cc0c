#!/usr/bin/env bash
# Resource limits (issue 17): a run that would need more memory than the
# machine has is refused before any work with the estimate
# (sim/drivers/memory_estimate.hpp); the estimate stays at or above the
# peak RSS a run really reaches, and within 2.5 x of it.
# Usage: memory_test.sh UAVSEC_BIN SOURCE_DIR CASE
#   CASE: refused (every command that plans or scores), bounds_peak_rss
set -uo pipefail
UAVSEC=$1
SRC=$2
CASE=$3
source "$(dirname "$0")/cli_helpers.sh"
# The largest mission the scenario rules allow: 10^6 slots, 32 x 32 elements,
# 616 GB for one run (by hand: 10^6 x (2 000 + 600 x 1 024) B).
huge=(--set mission.num_slots=1000000 --set jammer.nx=32 --set jammer.ny=32)

case "$CASE" in
  refused)
    "$UAVSEC" plan straight --out small.csv >/dev/null || fail "plan straight"
    # refused WHAT cmd...: exit 2, the estimate and the memory available
    # named, and nothing written.
    refused() {
      local what=$1; shift
      run 2 "$@"
      has err.txt "uavsec: $what: this run needs about "
      has err.txt " of memory; "
      has err.txt " are available: fewer slots (mission.num_slots), a smaller array (jammer.nx, jammer.ny)"
      [ ! -e out ] || fail "$what: wrote out/ though it was refused"
    }
    refused run "$UAVSEC" run --planner direct "${huge[@]}" --out out
    has err.txt "616 GB (planning, flying and evaluating 616 GB)"
    refused "plan straight" "$UAVSEC" plan straight "${huge[@]}" --out out
    refused eval "$UAVSEC" eval small.csv "${huge[@]}" --json out
    refused compare "$UAVSEC" compare "${huge[@]}" --planners direct,fixed-antenna --out out
    has err.txt "finished plans"
    has err.txt "fewer --planners"
    refused montecarlo "$UAVSEC" montecarlo "${huge[@]}" --planners direct --mode replan --threads 2 --out out
    has err.txt "fewer --threads"
    # A sweep names its largest point: the first is small, the second is not.
    refused "sweep (all points' maps, and point 1 (mission.num_slots=1000000) on each of 1 worker(s))" \
      "$UAVSEC" sweep --vary mission.num_slots=40,1000000 --set jammer.nx=32 --set jammer.ny=32 --planners direct \
      --threads 1 --out out
    # What each command holds at once, against a budget (UAVSEC_MEMORY_BYTES):
    # 1 000 slots, 16 x 16, the bound only. By hand, one run is
    # 1 000 x (2 000 + 600 x 256) = 155.6 MB, a finished plan held
    # 1 000 x (1 000 + 300 x 256) = 77.8 MB, the program 24 MB:
    mid=(--set mission.num_slots=1000 --set jammer.nx=16 --set jammer.ny=16)
    export UAVSEC_MEMORY_BYTES=250e6
    # a compare of three holds two finished plans: 24 + 155.6 + 2 x 77.8 = 335 MB;
    refused compare "$UAVSEC" compare "${mid[@]}" --bound-only --planners direct,fixed-antenna,eve-oriented --out out
    has err.txt "needs about 335 MB"
    has err.txt "250 MB are available"
    has err.txt "fewer --planners"
    # replan mode plans on every worker at once: 4 x 155.6 + 24 + the trials'
    # prepared plan 1 000 x 16 x 256 = 4.1 MB: 650 MB;
    refused montecarlo "$UAVSEC" montecarlo "${mid[@]}" --planners direct --mode replan --threads 4 --samples 4 --out out
    has err.txt "needs about 650 MB"
    has err.txt "fewer --threads"
    # a sweep of two points on two workers: 24 + 2 x 155.6 = 335 MB;
    refused "sweep (all points' maps, and point 0 (jammer.power_w=1) on each of 2 worker(s))" \
      "$UAVSEC" sweep "${mid[@]}" --vary jammer.power_w=1,2 --bound-only --planners direct --threads 2 --out out
    has err.txt "needs about 335 MB"
    # ... and one run (180 MB) fits and runs.
    run 0 "$UAVSEC" run --planner direct "${mid[@]}" --bound-only --out out
    [ -s out/summary.json ] || fail "run within the budget wrote no summary"
    UAVSEC_MEMORY_BYTES=lots run 2 "$UAVSEC" run --planner direct --out out2
    has err.txt "UAVSEC_MEMORY_BYTES=lots: not a number of bytes > 0"
    unset UAVSEC_MEMORY_BYTES
    # scenario check says what a run will need.
    run 0 "$UAVSEC" scenario check "$SRC/scenarios/paper.yaml"
    has out.txt "memory: about "
    has out.txt " available now"
    ;;
  bounds_peak_rss)
    # Each command in a child whose peak RSS the kernel reports (wait4),
    # against the estimate it prints with UAVSEC_SHOW_MEMORY=1.
    /usr/bin/python3 - "$UAVSEC" <<'PY' || fail "estimate vs peak RSS"
import os, re, subprocess, sys, tempfile
uavsec = sys.argv[1]
cases = [
    ("run direct, 1000 slots, 4x4", "mission.num_slots=1000", "run --planner direct --out o"),
    ("run direct --bound-only, 1000 slots, 16x16", "mission.num_slots=1000 jammer.nx=16 jammer.ny=16",
     "run --planner direct --bound-only --out o"),
    # the worst-case grid the largest part: eps = 100 m at 16 x 16, 619 369 cells
    ("run direct, 40 slots, 16x16, eps 100 m", "jammer.nx=16 jammer.ny=16 eve.radius_m=100",
     "run --planner direct --out o"),
    ("run proposed --bound-only, 500 slots, 8x8", "mission.num_slots=500 jammer.nx=8 jammer.ny=8",
     "run --planner proposed --bound-only --out o"),
    ("compare of three --bound-only, 1000 slots, 8x8", "mission.num_slots=1000 jammer.nx=8 jammer.ny=8",
     "compare --bound-only --no-plots --planners direct,fixed-antenna,eve-oriented --out o"),
    ("compare of two, 300 slots, 8x8", "mission.num_slots=300 jammer.nx=8 jammer.ny=8",
     "compare --no-plots --planners direct,fixed-antenna --out o"),
    ("montecarlo of two, 1000 slots, 8x8, 2 threads", "mission.num_slots=1000 jammer.nx=8 jammer.ny=8",
     "montecarlo --no-plots --planners direct,fixed-antenna --samples 2000 --threads 2 --out o"),
]
bad = []
for name, sets, cmd in cases:
    args = [uavsec] + cmd.split() + [x for kv in sets.split() for x in ("--set", kv)]
    work = tempfile.mkdtemp(dir=".")
    p = subprocess.Popen(args, cwd=work, env=dict(os.environ, UAVSEC_SHOW_MEMORY="1"),
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    err = p.stderr.read()
    _, status, usage = os.wait4(p.pid, 0)
    m = re.search(r"memory estimate (\d+) bytes", err)
    if status != 0 or not m:
        bad.append(f"{name}: exit status {status}, {err[-400:]}")
        continue
    rss, est = usage.ru_maxrss * 1024.0, float(m.group(1))
    print(f"{name}: peak RSS {rss / 1e6:.1f} MB, estimate {est / 1e6:.1f} MB ({est / rss:.2f} x)")
    if not rss <= est <= 2.5 * rss:
        bad.append(f"{name}: estimate {est / 1e6:.1f} MB against a peak RSS of {rss / 1e6:.1f} MB")
if bad:
    sys.exit("\n".join(bad))
PY
    ;;
  *) fail "unknown case" ;;
esac
echo "PASS [$CASE]"
