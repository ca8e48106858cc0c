# The helpers of the command-line tests (cli_test.sh, first_hour_test.sh):
# a scratch folder, fail, run (exit code checked, output captured), has.
# Sourced with CASE set.
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"

fail() { echo "FAIL [$CASE]: $*"; exit 1; }
# run EXPECTED_CODE cmd...: runs, captures stdout/stderr, checks the exit code.
run() {
  local want=$1; shift
  "$@" >out.txt 2>err.txt
  local got=$?
  [ "$got" = "$want" ] || { cat out.txt err.txt; fail "'$*' exited $got, expected $want"; }
}
has() { grep -qF -- "$2" "$1" || { cat "$1"; fail "$1 lacks: $2"; }; }

