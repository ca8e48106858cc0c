#!/usr/bin/env bash
# A full disk, a failing disk and a read-only output folder (issue 17), made
# for one folder by write_faults.cpp (LD_PRELOAD): exit 1 with a message
# naming the file and the error, no partial file, the folder's earlier
# complete outputs untouched, a read-only or uncreatable folder reported
# before any planning starts; once the disk is good again, the same command
# (resuming its checkpoint) gives the uninterrupted run's results.
# Usage: fault_test.sh UAVSEC_BIN SOURCE_DIR FAULTS_LIBRARY CASE
#   CASE: full_disk disk_fills io_error read_only
set -uo pipefail
UAVSEC=$1
SRC=$2
FAULTS=$3
CASE=$4
source "$(dirname "$0")/cli_helpers.sh"
check() { /usr/bin/python3 "$SRC/tests/tools/kill_check.py" "$@" >check.txt || { cat check.txt; fail "$*"; }; }
# faulty MODE [AFTER_BYTES] cmd...: cmd with MODE for the files under $WORK/work.
faulty() {
  local mode=$1 after=$2; shift 2
  LD_PRELOAD="$FAULTS" UAVSEC_WRITE_FAULT="$mode" UAVSEC_WRITE_FAULT_DIR="$WORK/work" UAVSEC_WRITE_FAULT_AFTER="$after" "$@"
}
same_as_old() { diff -r old work >diff.txt || { cat diff.txt; fail "$1: the earlier outputs changed"; }; }

# Each command, its checkpoint (inside the failing folder), a complete
# earlier run (old: another seed or P_J) and the run the disk fails under.
commands=(compare montecarlo sweep)
declare -A cmd ckpt old
cmd[compare]="compare --planners direct,eve-oriented --quiet"
ckpt[compare]=""
old[compare]="--set jammer.power_w=5"
cmd[montecarlo]="montecarlo --planners direct,eve-oriented --samples 2000 --threads 2 --quiet"
ckpt[montecarlo]=mc.ckpt
old[montecarlo]="--seed 7"
cmd[sweep]="sweep --vary jammer.power_w=1,4,16 --planners direct --mc-samples 200 --threads 2 --quiet"
ckpt[sweep]=sw.ckpt
old[sweep]="--seed 7"
# new CMD: the run into work/ (its checkpoint in work/).
new() { echo "${cmd[$1]}" ${ckpt[$1]:+--checkpoint work/${ckpt[$1]}} --out work; }
# Complete runs: the earlier one into old/ (and work/), the new one into ref/.
prepare() {
  local c=$1
  rm -rf old ref work
  # shellcheck disable=SC2086
  run 0 "$UAVSEC" ${cmd[$c]} ${old[$c]} --out old
  # shellcheck disable=SC2086
  run 0 "$UAVSEC" ${cmd[$c]} ${ckpt[$c]:+--checkpoint ref/${ckpt[$c]}} --out ref
  cp -a old work
}

case "$CASE" in
  full_disk)
    # Full from the start: the claim's first write (the folder's manifest)
    # fails, before any planning; nothing in the folder changes.
    for c in "${commands[@]}"; do
      prepare "$c"
      # shellcheck disable=SC2046
      run 1 faulty enospc 0 timeout 120 "$UAVSEC" $(new "$c")
      has err.txt "cannot write 'work/.uavsec-output.json': write: No space left on device"
      same_as_old "$c"
    done
    # eval --json into a full folder.
    run 0 "$UAVSEC" plan straight --out plan.csv
    rm -rf work && mkdir work && echo '{"earlier": true}' >work/eval.json && cp work/eval.json eval_old.json
    run 1 faulty enospc 0 "$UAVSEC" eval plan.csv --json work/eval.json
    has err.txt "cannot write 'work/eval.json': write: No space left on device"
    cmp work/eval.json eval_old.json || fail "eval --json: the earlier file changed"
    [ "$(ls -A work)" = eval.json ] || fail "eval --json left a partial file: $(ls -A work)"
    ;;
  disk_fills)
    # The disk fills up during the run (after AFTER bytes): exit 1 naming a
    # file of the folder; every file is the earlier run's or the new one's,
    # whole; a checkpoint keeps whole lines. With space again, the command
    # continues from its checkpoint to the uninterrupted run's results.
    for c in "${commands[@]}"; do
      for after in 700 5000 60000; do
        prepare "$c"
        # shellcheck disable=SC2046
        run 1 faulty enospc "$after" "$UAVSEC" $(new "$c")
        grep -q "cannot write .*'work/[^']*': write: No space left on device\|error: work/[^:]*: No space left on device" \
          err.txt || { cat err.txt; fail "$c, full after $after bytes: no message naming the file and the error"; }
        # The checkpoint is checked as a journal, the other files as outputs.
        ck=()
        [ -z "${ckpt[$c]}" ] || ck=(--ignore "${ckpt[$c]}")
        [ -z "${ckpt[$c]}" ] || [ ! -e "work/${ckpt[$c]}" ] || ck+=(--journal "work/${ckpt[$c]}" "ref/${ckpt[$c]}")
        check old ref work "${ck[@]}"
        # shellcheck disable=SC2046
        run 0 "$UAVSEC" $(new "$c")
        check - ref work ${ckpt[$c]:+--ignore ${ckpt[$c]}}
      done
    done
    ;;
  io_error)
    # The writes seem to work and the sync reports the disk's error.
    for c in "${commands[@]}"; do
      prepare "$c"
      # shellcheck disable=SC2046
      run 1 faulty eio 0 "$UAVSEC" $(new "$c")
      has err.txt "cannot write 'work/.uavsec-output.json': write: Input/output error"
      same_as_old "$c"
    done
    ;;
  read_only)
    # A read-only folder, and a folder to create under a read-only one:
    # reported before any planning (the proposed planner would take
    # minutes; the command must end at once, with no result).
    prepare compare
    run 1 faulty erofs 0 timeout 60 "$UAVSEC" compare --planners proposed --out work
    has err.txt "cannot write 'work/.uavsec-output.json': open: Read-only file system"
    grep -q "^proposed " out.txt && fail "a read-only folder was found only after planning"
    same_as_old read_only
    run 1 faulty erofs 0 timeout 60 "$UAVSEC" compare --planners proposed --out work/new/deeper
    has err.txt "cannot use 'work/new/deeper' as the output folder: Read-only file system"
    [ ! -e work/new ] || fail "a folder appeared in the read-only folder"
    for c in montecarlo sweep; do
      prepare "$c"
      # shellcheck disable=SC2046
      run 1 faulty erofs 0 timeout 60 "$UAVSEC" $(new "$c")
      has err.txt "cannot write 'work/.uavsec-output.json': open: Read-only file system"
      same_as_old "read_only $c"
    done
    # A missing folder (no fault) is created; a path through a file is the
    # user's mistake (exit 2), before planning too.
    run 0 "$UAVSEC" compare --planners direct --out fresh/a/b --quiet --no-plots
    [ -s fresh/a/b/compare.csv ] || fail "a missing output folder was not created"
    echo x >afile
    run 2 timeout 60 "$UAVSEC" compare --planners proposed --out afile/sub --quiet
    has err.txt "cannot use 'afile/sub' as the output folder"
    ;;
  *) fail "unknown case" ;;
esac
echo "$CASE: ok"
