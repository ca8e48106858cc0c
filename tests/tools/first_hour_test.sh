#!/usr/bin/env bash
# A researcher's first hour (issue 14): no silent wrong answers, outputs that
# explain themselves. One case per numbered complaint of the issue.
# Usage: first_hour_test.sh UAVSEC_BIN SOURCE_DIR CASE
set -uo pipefail
UAVSEC=$1
SRC=$2
CASE=$3
source "$(dirname "$0")/cli_helpers.sh"

case "$CASE" in
  # 1. A plan records the scenario it was made for; eval says which
  # scenario it scores against and warns when it is not the plan's.
  plan_knows_its_scenario)
    run 0 "$UAVSEC" plan straight --out p.csv
    run 0 "$UAVSEC" scenario check "$SRC/scenarios/paper.yaml"
    fp=$(sed -n "s/.*ok (scenario 'paper', fingerprint \([0-9a-f]\{16\}\)).*/\1/p" out.txt)
    [ -n "$fp" ] || fail "scenario check does not print the fingerprint"
    [ "$(head -1 p.csv)" = "# uavsec plan for scenario fingerprint $fp; name: paper" ] ||
      fail "the plan's first line does not name its scenario: $(head -1 p.csv)"
    run 0 "$UAVSEC" eval p.csv --bound-only
    [ "$(head -1 out.txt)" = "scenario: <built-in paper scenario> (none given; for yours: uavsec eval SCENARIO.yaml PLAN.csv)" ] ||
      fail "eval without a scenario does not say which it used first: $(head -1 out.txt)"
    [ ! -s err.txt ] || fail "a plan scored against its own scenario gave a warning: $(cat err.txt)"
    # The same mission with twice the jamming power: scored, with a warning.
    sed 's/^  power_w: 10.0 /  power_w: 20.0 /' "$SRC/scenarios/paper.yaml" >strong.yaml
    grep -q "power_w: 20.0" strong.yaml || fail "could not write strong.yaml"
    run 0 "$UAVSEC" eval strong.yaml p.csv --bound-only
    has err.txt "warning: p.csv was made for scenario 'paper' (fingerprint $fp), not for strong.yaml"
    # Another tool's plan (no origin line) loads without a warning.
    grep -v '^#' p.csv >other_tool.csv
    run 0 "$UAVSEC" eval strong.yaml other_tool.csv --bound-only
    [ ! -s err.txt ] || fail "a plan without an origin line gave a warning: $(cat err.txt)"
    # A plan of the wrong size for the scenario: the error says why.
    sed 's/^  num_slots: 40 /  num_slots: 20 /' "$SRC/scenarios/paper.yaml" >twenty.yaml
    run 2 "$UAVSEC" eval twenty.yaml p.csv
    has err.txt "41 data rows, the scenario needs N + 1 = 21"
    has err.txt "p.csv was made for scenario 'paper'"
    # A copy of the built-in scenario is not 'paper', and a file that keeps
    # the name but changes a value is flagged.
    run 0 "$UAVSEC" scenario show
    has out.txt 'name: "my-scenario"'
    has out.txt "# change it for your own scenario: outputs and plan files record this name"
    run 0 "$UAVSEC" scenario check strong.yaml
    has err.txt "warning: strong.yaml is named 'paper' but is not the paper's scenario"
    ;;
  # 7. Messages that help: did you mean, argument order, every problem of a
  # plan file, unknown columns by name.
  helpful_messages)
    run 2 "$UAVSEC" compare --planner direct --out c
    has err.txt "--planner"; has err.txt "did you mean --planners?"
    run 2 "$UAVSEC" run --planners direct --out r
    has err.txt "did you mean --planner?"
    run 2 "$UAVSEC" montecarlo --sample 10 --out m
    has err.txt "did you mean --samples?"
    [ ! -e c ] && [ ! -e r ] && [ ! -e m ] || fail "a rejected command created its output folder"
    run 2 "$UAVSEC" run --planner proposd --out r
    has err.txt "unknown planner 'proposd'; did you mean 'proposed'?"
    # A nested command is named in full; a word that is no typo gets no guess,
    # and a subcommand is not offered its parent's flags.
    run 2 "$UAVSEC" scenario show --wide
    has err.txt "--wide is not an option of uavsec scenario show; see uavsec scenario show --help"
    run 2 "$UAVSEC" compare --foo --out c
    has err.txt "--foo is not an option of uavsec compare; see uavsec compare --help"
    run 2 "$UAVSEC" run --verbose --out r
    if grep -q "did you mean --version" err.txt; then fail "run was offered the top level's --version"; fi
    run 0 "$UAVSEC" plan straight --out p.csv
    run 2 "$UAVSEC" eval p.csv "$SRC/scenarios/paper.yaml"
    has err.txt "the scenario comes first, then the plan: uavsec eval $SRC/scenarios/paper.yaml p.csv"
    run 2 "$UAVSEC" eval "$SRC/scenarios/paper.yaml"
    has err.txt "looks like a scenario; give the plan too"
    # By what the files hold, whatever their names.
    cp p.csv plan_no_ext; cp "$SRC/scenarios/paper.yaml" scen_no_ext
    run 2 "$UAVSEC" eval plan_no_ext scen_no_ext
    has err.txt "the scenario comes first, then the plan: uavsec eval scen_no_ext plan_no_ext"
    run 2 "$UAVSEC" eval p.csv p.csv
    has err.txt "are both plan files; give one scenario and one plan"
    # Blank lines before the header are fine.
    { echo; echo; cat p.csv; } >blank_first.csv
    run 0 "$UAVSEC" eval blank_first.csv --bound-only
    # A renamed column is named as unknown, with the one it most likely is.
    sed '2s/w3_re/w3_real/' p.csv >renamed.csv
    run 2 "$UAVSEC" eval renamed.csv
    has err.txt "renamed.csv:2: unknown column 'w3_real' (column 15); did you mean 'w3_re'?"
    # Three bad rows in one file: all three reported, each with its line.
    sed -e '4s/^1,1,/1,1,abc/' -e '8s/^5,5,/5,5,inf/' -e '10s/^7,/9,/' p.csv >three.csv
    run 2 "$UAVSEC" eval three.csv
    has err.txt "three.csv:4: row 1, column 'x': 'abc"
    has err.txt "three.csv:8: row 5, column 'x': 'inf"
    has err.txt "three.csv:10: row 7, column 'n': expected n = 7, found 9"
    # Past the cap, the rest is counted.
    awk -F, 'BEGIN{OFS=","} NR>2{$3="bad"} {print}' p.csv >all_bad.csv
    run 2 "$UAVSEC" eval all_bad.csv
    [ "$(grep -c "column 'x': 'bad' is not a number" err.txt)" = 20 ] || fail "not 20 problems listed"
    has err.txt "all_bad.csv: ... and 21 more problems"
    ;;
  # 8. scenario show: shortest round-trip numbers, a comment on every key.
  scenario_show_reads_well)
    run 0 "$UAVSEC" scenario show
    cp out.txt shown.yaml
    if grep -nE '9{6,}|0{6,}[1-9]' shown.yaml; then fail "scenario show prints float noise"; fi
    has shown.yaml "  p0_w: 125.4 "
    has shown.yaml "  v0_mps: 2.5669 "
    has shown.yaml "  rtol: 1.0e-08 "
    # Every key line has its comment.
    if grep -nE '^ *[a-z_0-9]+: [^#]*$' shown.yaml | grep -vE '^[0-9]+:[a-z_]+:$'; then
      fail "a key of scenario show has no comment"
    fi
    has shown.yaml "  radius_m: 50 "; has shown.yaml "# eps, the eve is anywhere within this distance of the estimate [m]"
    # Still exactly the built-in scenario (but for the name).
    sed 's/^name: "my-scenario"/name: "paper"/' shown.yaml >paper_again.yaml
    run 0 "$UAVSEC" scenario check paper_again.yaml
    [ ! -s err.txt ] || fail "scenario show does not round-trip to the paper's scenario: $(cat err.txt)"
    /usr/bin/python3 -c 'import sys, yaml; d = yaml.safe_load(open(sys.argv[1])); assert isinstance(d["dynamics"]["rtol"], float), d["dynamics"]' shown.yaml ||
      fail "a YAML 1.1 reader does not read scenario show's numbers as numbers"
    ;;
  # 3. --out holds exactly one run: a foreign non-empty folder is refused
  # without --force; an earlier output loses what the new run does not write.
  out_folder_holds_one_run)
    mkdir mine; echo "my notes" >mine/notes.txt
    run 2 "$UAVSEC" compare --planners direct --bound-only --no-plots --out mine --quiet
    has err.txt "compare: --out mine is not empty and is not an earlier output of uavsec compare"
    has err.txt "add --force"
    [ "$(ls -A mine)" = notes.txt ] || fail "a refused compare wrote into the folder: $(ls -A mine)"
    run 0 "$UAVSEC" compare --planners direct --bound-only --no-plots --out mine --quiet --force
    [ -s mine/direct/plan.csv ] && [ "$(cat mine/notes.txt)" = "my notes" ] || fail "--force lost a file or wrote none"
    # Two planners, then one: the second run leaves no folder of the first.
    run 0 "$UAVSEC" compare --planners direct,straight --bound-only --no-plots --out c --quiet
    [ -d c/straight ] || fail "compare did not write c/straight"
    run 0 "$UAVSEC" compare --planners direct --bound-only --no-plots --out c --quiet
    [ ! -e c/straight ] || fail "a stale planner folder was left: $(ls c)"
    [ -s c/direct/plan.csv ] && [ -s c/compare.csv ] || fail "the second compare's outputs are missing"
    # Another command's output folder is not compare's, and the reverse.
    run 2 "$UAVSEC" run --planner direct --out c --quiet --bound-only
    has err.txt "run: --out c is not empty and holds the output of uavsec compare"
    run 0 "$UAVSEC" run --planner proposed --option max_iterations=1 --out r --quiet --bound-only
    [ -s r/iterations.csv ] || fail "an AO run wrote no iterations.csv"
    run 0 "$UAVSEC" run --planner straight --out r --quiet --bound-only
    [ ! -e r/iterations.csv ] || fail "a straight run kept the earlier AO run's iterations.csv"
    run 2 "$UAVSEC" montecarlo --planners direct --samples 10 --no-plots --out r --quiet
    has err.txt "holds the output of uavsec run"
    run 0 "$UAVSEC" montecarlo --planners direct --samples 10 --no-plots --out r --quiet --force
    [ ! -e r/plan.csv ] && [ -s r/montecarlo.json ] || fail "--force kept the earlier run's files: $(ls r)"
    # A kill between naming a finished file and renaming it leaves FILE.tmp.PID:
    # the next claim removes those of a process that is gone, and nothing else.
    true & dead=$!; wait "$dead"
    cp r/montecarlo.json "r/montecarlo.json.tmp.$dead"; cp r/montecarlo.json "r/.uavsec-output.json.tmp.$dead"
    cp r/montecarlo.json "r/trials.csv.tmp.$$"  # a live process's (this shell's): kept
    echo "mine" >r/notes.tmp.1x; echo "mine" >"r/notes.tmp.$dead.txt"  # not of that form: kept
    run 0 "$UAVSEC" montecarlo --planners direct --samples 10 --no-plots --out r --quiet --force
    [ ! -e "r/montecarlo.json.tmp.$dead" ] && [ ! -e "r/.uavsec-output.json.tmp.$dead" ] ||
      fail "a dead run's temporaries were left: $(ls -A r)"
    [ -e "r/trials.csv.tmp.$$" ] && [ -e r/notes.tmp.1x ] && [ -e "r/notes.tmp.$dead.txt" ] ||
      fail "the claim removed a file that is not a dead run's temporary: $(ls -A r)"
    ;;
  # 2. "worst" means one thing per name: "worst case (per slot)" in eval and
  # compare, "worst trial" in montecarlo, each said under its table; the
  # bound's finding is one line that says what it means.
  worst_case_words)
    run 0 "$UAVSEC" plan straight --out p.csv
    run 0 "$UAVSEC" eval p.csv
    has out.txt "r_e worst    rate_eve_worst_bps_per_hz: the eve's rate, worst case (per slot) over the disk"
    has out.txt "SEE         bound 0.000000e+00 bit/Hz/J, worst case (per slot) 0.000000e+00 bit/Hz/J"
    # Unjammed, every slot's worst case is the same to ~1e-15: which slot
    # the largest gap names is a tie-break, the gap is not.
    grep -qE "^bound       understates the eve's rate by up to 0\.7216 bit/s/Hz \(slot [0-9]+\): docs/results.md" out.txt ||
      { cat out.txt; fail "eval does not say by how much the bound understates the eve's rate"; }
    if grep -q "NOT an upper bound" out.txt; then fail "the alarming bound line is back"; fi
    run 0 "$UAVSEC" compare --planners straight --option straight:beam=eve --no-plots --out c
    has out.txt "  worst case (per slot): the eve at the worst point of its disk in every slot, a bound on any eve"
    run 0 "$UAVSEC" montecarlo --planners straight --option straight:beam=eve --samples 50 --no-plots --out m
    has out.txt "worst trial"
    has out.txt "  worst trial: the worst of the sampled static eves, not the worst case (per slot) of compare"
    if grep -q "worst SEE" out.txt; then fail "montecarlo still says 'worst SEE'"; fi
    ;;
  # 6. Tables fit 100 columns, every label explained in the CSV's words;
  # --wide shows every column.
  narrow_tables)
    run 0 "$UAVSEC" plan straight --out p.csv
    run 0 "$UAVSEC" eval p.csv; cp out.txt eval.txt
    run 0 "$UAVSEC" compare --planners straight,direct --option direct:max_iterations=1 --no-plots --out c
    cp out.txt compare.txt
    run 0 "$UAVSEC" montecarlo --planners straight --samples 50 --no-plots --out m; cp out.txt mc.txt
    for f in eval.txt compare.txt mc.txt; do
      awk -v f="$f" 'length($0) > 100 { print f ":" NR ": " length($0) " characters: " $0; bad = 1 } END { exit bad }' "$f" ||
        fail "$f has lines over 100 characters"
    done
    # Every label of a header is explained below it with its CSV/JSON key,
    # and the key is one the command's files really have.
    explained() {  # FILE LABEL KEY: a footer line "  LABEL  KEY: meaning" (KEY[0] for a component)
      /usr/bin/python3 - "$@" <<'PY' || { cat "$1"; fail "$1: no footer for '$2' ($3)"; }
import re, sys
f, label, key = sys.argv[1:]
pat = re.compile(r"^  " + re.escape(label) + r" +" + re.escape(key) + r"(\[[01]\])?: ")
sys.exit(0 if any(pat.match(l) for l in open(f)) else 1)
PY
    }
    eval_labels=("v m/s:speed_mps" "P_UAV W:propulsion_power_w" "r_u:rate_user_bps_per_hz"
                 "r_e bound:rate_eve_bound_bps_per_hz" "r_e worst:rate_eve_worst_bps_per_hz"
                 "worst x m:worst_eve_position_m" "worst y m:worst_eve_position_m"
                 "sec bound:secrecy_rate_bound_bps_per_hz" "sec worst:secrecy_rate_worst_bps_per_hz")
    run 0 "$UAVSEC" eval p.csv --json e.json
    for l in "${eval_labels[@]}"; do
      explained eval.txt "${l%%:*}" "${l#*:}"
      grep -q "\"${l#*:}\"" e.json || fail "eval's JSON has no key ${l#*:}"
    done
    n=$(/usr/bin/python3 -c 'import re, sys; print(sum(bool(re.match(r"^  \S.* [a-z_]+(\[[01]\])?: ", l)) for l in open(sys.argv[1])))' eval.txt)
    [ "$n" = "${#eval_labels[@]}" ] || fail "eval's footer explains $n columns, not its ${#eval_labels[@]}"
    for l in "SEE bound:see_bound_bit_per_hz_per_j" "SEE worst:see_worst_bit_per_hz_per_j" \
             "bound %:fraction_of_ceiling_bound" "worst %:fraction_of_ceiling_worst" "secrecy:secrecy_bound_bit_per_hz" \
             "E_total J:total_energy_j" "iter:ao_iterations" "time s:planning_time_s"; do
      explained compare.txt "${l%%:*}" "${l#*:}"
      head -1 c/compare.csv | grep -q "${l#*:}" || fail "compare.csv has no column ${l#*:}"
    done
    for l in "mean SEE:mean_see_bit_per_hz_per_j" "95% CI of mean:ci95_see_bit_per_hz_per_j" \
             "p5 SEE:see_percentiles_bit_per_hz_per_j" "outage:outage_probability_slot" "worst trial:worst_trial" \
             "bound SEE:bound_see_bit_per_hz_per_j"; do
      explained mc.txt "${l%%:*}" "${l#*:}"
      grep -q "\"${l#*:}\"" m/montecarlo.json || fail "montecarlo.json has no key ${l#*:}"
    done
    run 0 "$UAVSEC" compare --planners straight --no-plots --bound-only --out c --wide
    has out.txt "E_transmit J"; has out.txt "transmit_energy_j: jamming (transmit) energy [J]"
    if grep -q "E_com" out.txt; then fail "E_com is not the CSV's word"; fi
    run 0 "$UAVSEC" eval p.csv --wide; has out.txt "E_transmit J"
    ;;
  *) fail "unknown case" ;;
esac
exit 0
