#!/usr/bin/env bash
# Outputs that survive SIGKILL (issue 17): a command is killed at KILLS
# (default 50) moments spread over its run; after each kill every file of its
# output folder must be absent, its previous complete version or its new
# complete version (kill_check.py: whole, never torn), and an append-only
# checkpoint a prefix of whole lines; the runs continue from the checkpoint
# the kills leave, and the last one, run to the end, must give the
# uninterrupted run's results byte for byte (all but the wall times).
# Usage: kill_test.sh UAVSEC_BIN SOURCE_DIR CASE   (CASE: compare montecarlo sweep)
set -uo pipefail
UAVSEC=$1
SRC=$2
CASE=$3
source "$(dirname "$0")/cli_helpers.sh"
KILLS=${UAVSEC_KILL_POINTS:-50}
check() { /usr/bin/python3 "$SRC/tests/tools/kill_check.py" "$@" >check.txt || { cat check.txt; fail "${KILL_AT:-}: $*"; }; }

case "$CASE" in
  compare)
    # Figures included: they are written by the plotting tool, a child process.
    cmd=(compare --planners direct,fixed-antenna,eve-oriented --quiet)
    old=(--set jammer.power_w=5)  # the folder's earlier run: another P_J
    ckpt=()
    ;;
  montecarlo)
    cmd=(montecarlo --planners direct,eve-oriented --samples 4000 --threads 2 --no-plots --quiet)
    old=(--seed 7)
    ckpt=(--checkpoint)
    ;;
  sweep)
    cmd=(sweep --vary jammer.power_w=1,2,4,8,16,32 --planners direct,eve-oriented --mc-samples 300 --threads 2
         --no-plots --quiet)
    old=(--seed 7)
    ckpt=(--checkpoint)
    ;;
  *) fail "unknown case" ;;
esac

# The uninterrupted run (its duration sets the kill moments), and the earlier
# complete run the folder holds before the kills.
with_ckpt() { [ ${#ckpt[@]} -eq 0 ] || echo --checkpoint "$1"; }
t0=$(date +%s%N)
# shellcheck disable=SC2046
run 0 "$UAVSEC" "${cmd[@]}" --out ref $(with_ckpt ref.ckpt)
run_ns=$(($(date +%s%N) - t0))
t0=$(date +%s%N)
run 0 "$UAVSEC" "${cmd[@]}" "${old[@]}" --out old
# The faster of the two (the first pays for cold caches).
[ $(($(date +%s%N) - t0)) -ge "$run_ns" ] || run_ns=$(($(date +%s%N) - t0))
reset() { rm -rf work work.ckpt; cp -a old work; }

# The checker's rule for a named temporary FILE.tmp.PID (a kill between
# naming a finished file and renaming it), on made-up folders: a whole copy
# of a version passes after a kill; a torn one, or any after a run that
# finished, does not.
kc() { /usr/bin/python3 "$SRC/tests/tools/kill_check.py" "$@" >check.txt; }
f=$(cd ref && find . -name '*.json' ! -name run-info.json ! -name .uavsec-output.json | head -1)
[ -n "$f" ] || fail "no JSON output to try the checker's temporaries on"
rm -rf t && cp -a old t && cp "ref/$f" "t/$f.tmp.12345"
kc old ref t || { cat check.txt; fail "kill_check refused a whole temporary after a kill"; }
head -c 20 "ref/$f" >"t/$f.tmp.12345"
! kc old ref t || fail "kill_check took a torn temporary"
rm -rf t && cp -a ref t && cp "ref/$f" "t/$f.tmp.12345"
! kc - ref t || fail "kill_check took a temporary left by a run that finished"
rm -rf t
reset

# Kill moments: pseudo-random in (0, 1 x the uninterrupted run], a fixed
# seed so that a failure repeats. A resumed run is shorter, so some
# finish before their moment: then the folder must be the new version, and
# the next kills start over from the earlier run.
RANDOM=17
killed=0 finished=0 tries=0
while [ "$killed" -lt "$KILLS" ]; do
  tries=$((tries + 1))
  [ "$tries" -le $((KILLS * 4)) ] || fail "only $killed of $KILLS runs were still running at their kill moment"
  delay_ns=$((run_ns * (RANDOM % 1000 + 1) / 1000))
  KILL_AT="kill $((killed + 1)) at $((delay_ns / 1000000)) ms"
  # Its own process group: the kill reaches the plotting tool too.
  # shellcheck disable=SC2046
  setsid "$UAVSEC" "${cmd[@]}" --out work $(with_ckpt work.ckpt) >out.txt 2>err.txt &
  pid=$!
  sleep "$(printf '%d.%09d' $((delay_ns / 1000000000)) $((delay_ns % 1000000000)))"
  if kill -KILL -- -"$pid" 2>/dev/null; then
    wait "$pid" 2>/dev/null
    killed=$((killed + 1))
    if [ ${#ckpt[@]} -eq 0 ]; then
      check old ref work
    else
      check old ref work --journal work.ckpt ref.ckpt
    fi
  else
    wait "$pid"
    code=$?
    [ "$code" = 0 ] || { cat out.txt err.txt; fail "$KILL_AT: a run that was not killed exited $code"; }
    finished=$((finished + 1))
    check - ref work
    reset
  fi
done
KILL_AT=

# The last run continues from what the last kill left, to the end.
# shellcheck disable=SC2046
run 0 "$UAVSEC" "${cmd[@]}" --out work $(with_ckpt work.ckpt)
check - ref work
for f in $(cd ref && find . -type f ! -name run-info.json ! -name compare.csv ! -name compare.json \
           ! -name summary.json ! -name iterations.csv); do
  cmp -s "ref/$f" "work/$f" || fail "$f differs from the uninterrupted run's"
done
echo "$CASE: $killed kills checked, $finished runs finished before their kill moment ($tries runs)"
