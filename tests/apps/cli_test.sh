#!/usr/bin/env bash
# End-to-end tests of the `corridor` command line (issue 7): exit codes, one-line messages that
# name the file, limits with partial results, Ctrl-C, byte-identical outputs across thread counts.
#
#   cli_test.sh CASE CORRIDOR SOURCE_DIR WORK_DIR
#
# CASE is one of the functions below (the ctest name, e.g. CliIo.BadScenarios). Every check
# prints what it ran and what it got when it fails; the script exits 1 on the first failure.
set -u

case_name=$1
corridor=$2
source_dir=$3
work=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1

# fail, run and stderr_is_one_line_with: the helpers shared with the export tests.
# shellcheck source=../support/cli_helpers.sh
source "$source_dir/tests/support/cli_helpers.sh"

stderr_has() {
  for text in "$@"; do
    grep -qF -- "$text" err.txt || fail "stderr lacks '$text'"
  done
}

file_has() {
  local file=$1
  shift
  [ -f "$file" ] || fail "$file was not written"
  for text in "$@"; do
    grep -qF -- "$text" "$file" || fail "$file lacks '$text'"
  done
}

minimal_scenario() {
  cat <<'EOF'
name: t
map:
  origin: [0, 0, 0]
  resolution: [1, 1, 1]
  size: [10, 10, 10]
start: [1, 1, 1]
goal: [8, 8, 8]
EOF
}

gap=$source_dir/scenarios/gap.yaml

# --- Input: every bad file is refused with exit 1 and one line naming the file --------------

CliIo.BadScenarios() {
  : >empty.yaml
  printf 'name: t\n\x00\x01\x02\xff\xfe\x80garbage' >binary.yaml
  minimal_scenario | head -c 90 >truncated.yaml
  { minimal_scenario; echo "colour: red"; } >unknown_key.yaml
  minimal_scenario | grep -v '^goal' >missing_key.yaml
  { minimal_scenario; echo "vehicle: {speed: fast}"; } >wrong_type.yaml
  { minimal_scenario; echo "noise: {accel_std: .nan}"; } >nan.yaml
  { minimal_scenario; echo "vehicle: {safety_distance: [8, 0, 6]}"; } >zero_safety.yaml
  minimal_scenario | sed 's/resolution: \[1, 1, 1\]/resolution: [1, -1, 1]/' >negative_res.yaml
  minimal_scenario | sed 's/start: \[1, 1, 1\]/start: [1, 1, 99]/' >outside.yaml
  { minimal_scenario; printf 'description: %s\n' "$(head -c 5000 /dev/zero | tr '\0' '[')"; } \
    >nested.yaml
  for f in empty binary truncated unknown_key missing_key wrong_type nan zero_safety \
    negative_res outside nested; do
    for command in check plan; do
      run 1 "$command" "$f.yaml"
      stderr_is_one_line_with "$f.yaml:"
    done
  done
  run 1 check unknown_key.yaml
  stderr_is_one_line_with "unknown_key.yaml:8:1: key 'colour'"
  run 1 plan nan.yaml
  stderr_is_one_line_with "nan.yaml:8:" "key 'noise.accel_std'" "finite"
  run 1 check no-such-file.yaml
  stderr_is_one_line_with "no-such-file.yaml" "cannot open"
  # A bad flag is bad input too.
  run 1 plan "$gap" --modes TEST9
}

CliIo.OccupiedStartOrGoal() {
  { minimal_scenario; echo "obstacles:"; echo "  - {box: {min: [0, 0, 0], max: [2, 2, 2]}}"; } \
    >occupied.yaml
  run 2 check occupied.yaml
  stderr_is_one_line_with "occupied.yaml:6:8: key 'start'" "occupied (building)"
  run 2 plan occupied.yaml -o occupied.json
  stderr_is_one_line_with "occupied.yaml:6:8: key 'start'"
  file_has occupied.json '"status": "no_path"'
}

CliIo.MaxNodesRefusalSaysNodesLimitAndMemory() {
  minimal_scenario | sed 's/size: \[10, 10, 10\]/size: [2000, 2000, 40]/' >city.yaml
  for command in check plan; do
    run 1 "$command" city.yaml --max-nodes 1000
    stderr_is_one_line_with "city.yaml:5:9: key 'map.size'" "160000000 nodes" "limit of 1000" \
      "8.9 GiB" "--max-nodes"
  done
  # By default the limit is half this machine's memory: the city (8.9 GiB to plan at 60 bytes a
  # node) is refused on a machine of less than ~19 GB, at once.
  local memory_kb
  memory_kb=$(awk '/MemTotal/ {print $2}' /proc/meminfo)
  if [ "$memory_kb" -lt 18750000 ]; then
    run 1 check city.yaml
    stderr_is_one_line_with "city.yaml:5:9:" "160000000 nodes is more than the limit of"
  fi
}

CliIo.BadPlans() {
  "$corridor" plan "$gap" --modes TEST1 -o good.json >/dev/null 2>&1 || fail "planning gap failed"
  file_has good.json '"format": "corridor-plan/1"' '"t_s": 0.0' '"index": ['
  : >empty.json
  printf '\x7fELF\x01\x02\x00\xff' >binary.json
  head -c 700 good.json >truncated.json
  sed 's/"scenario"/"scenery"/' good.json >unknown_key.json
  grep -v '"format"' good.json >missing_key.json
  sed 's/"t_s": 0.0/"t_s": NaN/' good.json >nan.json
  sed '0,/"index": \[/s//"index": [-1, /' good.json >bad_index.json
  printf '%s' "$(head -c 10000 /dev/zero | tr '\0' '[')" >nested.json
  for f in empty binary truncated unknown_key missing_key nan bad_index nested; do
    run 1 simulate "$f.json" --scenario "$gap" --runs 10
    stderr_is_one_line_with "$f.json"
  done
  run 1 simulate unknown_key.json --scenario "$gap"
  stderr_is_one_line_with "unknown_key.json: key 'scenery'"
  # A matrix that is not a covariance: the first E entry made negative.
  python3 - good.json >not_psd.json <<'EOF' || fail "python3 failed"
import json, sys
plan = json.load(open(sys.argv[1]))
for path in ("raw", "smoothed"):
    for node in plan[path]["nodes"]:
        node["E"][0][0] = -1.0
json.dump(plan, sys.stdout, indent=2)
EOF
  run 1 simulate not_psd.json --scenario "$gap"
  stderr_is_one_line_with "not_psd.json: key 'raw.nodes[0].E'" "not positive semi-definite"
}

CliMovingAi.BadFiles() {
  printf 'voxel 4 3 2\n0 0 0\n3 2 1\n1 1 0\n' >ok.3dmap
  printf 'version 1\nok.3dmap\n1 0 0 3 2 0 3.41421356 1\n' >ok.3dscen
  run 0 movingai ok.3dmap ok.3dscen --summary-only
  : >empty.3dmap
  printf 'voxel 4 3\n' >header.3dmap
  printf 'voxel 4 -3 2\n' >negative.3dmap
  printf 'voxel 100000 100000 100000\n' >huge.3dmap
  printf 'voxel 4 3 2\n0 9 0\n' >range.3dmap
  printf 'voxel 4 3 2\n0 0' >truncated.3dmap
  printf '\x00\xff\xfe\x01garbage\n' >binary.3dmap
  for f in empty header negative huge range truncated binary; do
    run 1 movingai "$f.3dmap" ok.3dscen
    stderr_is_one_line_with "$f.3dmap:"
  done
  run 1 movingai huge.3dmap ok.3dscen
  stderr_is_one_line_with "huge.3dmap:1:" "voxels is larger than the limit" "GiB of memory" \
    "--max-voxels"
  run 1 movingai ok.3dmap ok.3dscen --max-voxels 10
  stderr_is_one_line_with "ok.3dmap:1:" "limit of 10"
  printf 'version 2\nok.3dmap\n' >version.3dscen
  printf 'version 1\nok.3dmap\n1 0 0 3 2 0 3.4\n' >fields.3dscen
  printf 'version 1\nok.3dmap\n1 0 0 3 2 0 nan 1\n' >nan.3dscen
  printf 'version 1\nok.3dmap\n0 0 0 3 2 0 3 1\n' >blocked.3dscen
  for f in version fields nan blocked; do
    run 1 movingai ok.3dmap "$f.3dscen"
    stderr_is_one_line_with "$f.3dscen:"
  done
}

# --- Limits ---------------------------------------------------------------------------------

CliMovingAi.Limits() {
  printf 'voxel 40 40 40\n' >open.3dmap
  { echo "version 1"; echo "open.3dmap";
    for i in 1 2 3 4 5; do echo "0 0 0 39 39 $((i * 7)) 0 1"; done; } >open.3dscen
  # The published costs (0 here) are wrong on purpose: only the limits are tested.
  run 3 movingai open.3dmap open.3dscen --max-expansions 10 --summary-only
  stderr_has "expansion limit of 10 reached on 5 of 5 problems"
  run 3 movingai open.3dmap open.3dscen --time-limit 0.000000001 --summary-only
  stderr_has "time limit of 1e-09 s reached after 0 of 5 problems"
}

CliPlan.LimitsWritePartialPlans() {
  run 3 plan "$gap" --max-expansions 50 -o expansions.json
  stderr_is_one_line_with "expansion limit of 50 reached"
  file_has expansions.json '"status": "budget_exceeded"' '"expanded": 50'
  grep -q '"index"' expansions.json || fail "the partial plan has no raw path"
  run 3 plan "$gap" --time-limit 0.000001 -o time.json
  stderr_is_one_line_with "time limit of"
  file_has time.json '"status": "budget_exceeded"'
  # The maps alone (142,814 nodes at ~20 bytes: 2.7 MiB) exceed 2 MiB: refused before the
  # search.
  run 3 plan "$gap" --memory-limit 2 -o memory.json
  stderr_is_one_line_with "memory limit of 2 MiB reached before the search" "142814 nodes"
  file_has memory.json '"status": "budget_exceeded"' 'memory limit of 2 MiB'
  # 8 MiB leave ~5.3 MiB for the search, less than it needs (11 MiB at its peak); the set-up's
  # own growth (about 4 MiB resident) stays below the limit.
  run 3 plan "$gap" --memory-limit 8 -o search.json
  stderr_is_one_line_with "memory limit of 8 MiB reached (~2 MiB of maps, the rest for the"
  file_has search.json '"status": "budget_exceeded"'
  # The partial plans read back.
  run 1 simulate expansions.json --scenario "$gap"
  stderr_is_one_line_with "budget_exceeded"
}

CliBench.BudgetExitsThree() {
  run 3 bench "$gap" --modes TEST1 --execution-model joint --max-expansions 50 -o out
  stderr_has "budget"
  file_has out/bench.md "budget_exceeded"
  run 3 bench "$gap" --modes TEST1 --execution-model joint --max-expansions 50 --timing \
    --repeat 1 -o timing
  file_has timing/timing.json '"status": "budget_exceeded"'
}

CliBench.CompareParetoRefusesWhatItCannotCompare() {
  run 1 bench "$gap" --modes TEST1 --compare-pareto other.yaml -o out
  stderr_has "--compare-pareto: 'other.yaml' is not one of the scenarios benchmarked"
  run 1 bench "$gap" --modes TEST1 --compare-pareto all --search pareto -o out
  stderr_has "--compare-pareto: the runs themselves must use the single-label search"
  run 1 bench "$gap" --modes TEST1 --compare-pareto all --timing -o out
  stderr_has "--compare-pareto"
  [ ! -e out/plans ] || fail "a refused bench wrote plans"
}

# Runs "$corridor" with the arguments after `--` in the background and sends it Ctrl-C after
# the first of the waits (seconds) before `--`; when that Ctrl-C still met the set-up (a loaded
# machine, the sanitizers: the set-up has its own test, CliIssue12.SetUpStopsAtTheTimeLimitAndCtrlC),
# again with the next wait. Exit code in $interrupted_code, the outputs in out.txt and err.txt.
interrupt_after_setup() {
  local waits=()
  while [ "$1" != "--" ]; do waits+=("$1"); shift; done
  shift
  local wait_s pid
  for wait_s in "${waits[@]}"; do
    "$corridor" "$@" >out.txt 2>err.txt &
    pid=$!
    sleep "$wait_s"
    kill -INT "$pid"
    wait "$pid"
    interrupted_code=$?
    grep -q "(set-up;" err.txt || return 0
  done
}

CliPlan.CtrlCStopsCleanlyWithAPartialPlan() {
  interrupt_after_setup 2 6 15 -- plan "$source_dir/scenarios/downtown.yaml" -o interrupted.json
  local code=$interrupted_code
  [ "$code" -eq 130 ] || fail "plan after Ctrl-C exited $code, expected 130"
  stderr_is_one_line_with "interrupted after"
  file_has interrupted.json '"status": "budget_exceeded"' '"message": "interrupted after'
}

CliSimulate.LimitsWritePartialReports() {
  "$corridor" plan "$gap" --modes TEST1 -o gap.json >/dev/null 2>&1 || fail "planning gap failed"
  run 3 simulate gap.json --scenario "$gap" --runs 20000 --time-limit 0.3 -o time
  stderr_is_one_line_with "time limit of 0.300 s reached after" "of 20000 runs"
  file_has time.json '"requested_runs": 20000' '"stopped": "time limit of 0.300 s reached'
  file_has time.md "**Partial result**"
  # (6 MiB: 2.7 MiB of maps at 20 bytes a node, the rest for the run records.)
  run 3 simulate gap.json --scenario "$gap" --runs 5000 --memory-limit 6 -o memory
  stderr_is_one_line_with "memory limit of" "of 5000 runs" "--memory-limit 6 MiB"
  file_has memory.json '"requested_runs": 5000' '"stopped": "memory limit of'
  # The maps alone do not fit.
  run 3 simulate gap.json --scenario "$gap" --runs 10 --memory-limit 2
  stderr_is_one_line_with "memory limit of 2 MiB reached before the first run"
}

CliSimulate.CtrlCStopsCleanlyWithAPartialReport() {
  "$corridor" plan "$gap" --modes TEST1 -o gap.json >/dev/null 2>&1 || fail "planning gap failed"
  interrupt_after_setup 1.5 4 10 -- simulate gap.json --scenario "$gap" --runs 30000 -o interrupted
  local code=$interrupted_code
  [ "$code" -eq 130 ] || fail "simulate after Ctrl-C exited $code, expected 130"
  stderr_is_one_line_with "interrupted after" "of 30000 runs"
  file_has interrupted.json '"requested_runs": 30000' '"stopped": "interrupted after'
}

# --- Determinism ----------------------------------------------------------------------------

CliPlan.SameBytesForAnyThreadCount() {
  for threads in 1 2 4; do
    run 0 plan "$gap" --threads "$threads" -o "plan-$threads.json"
  done
  cmp plan-1.json plan-2.json || fail "plans differ between --threads 1 and 2"
  cmp plan-1.json plan-4.json || fail "plans differ between --threads 1 and 4"
  run 0 plan "$gap" --threads 1 -o again.json
  cmp plan-1.json again.json || fail "plans differ between two runs"
}

CliSimulate.SameBytesForAnyThreadCount() {
  "$corridor" plan "$gap" --modes TEST3 -o gap.json >/dev/null 2>&1 || fail "planning gap failed"
  for threads in 1 3; do
    mkdir -p "threads-$threads"
    run 0 simulate gap.json --scenario "$gap" --runs 200 --seed 7 --threads "$threads" \
      -o "threads-$threads/sim"
  done
  for f in sim.json sim.md sim.png; do
    cmp "threads-1/$f" "threads-3/$f" || fail "$f differs between --threads 1 and 3"
  done
  # A memory-capped simulation is the same prefix of runs for any thread count.
  for threads in 1 3; do
    run 3 simulate gap.json --scenario "$gap" --runs 2000 --seed 7 --threads "$threads" \
      --memory-limit 6 -o "cut-$threads"
  done
  cmp cut-1.json cut-3.json || fail "capped reports differ between --threads 1 and 3"
}

# --- Issue 12: hostile input to every command, one table per class -------------------------

# check_table: reads "CODE<TAB>TEXT-IN-STDERR<TAB>ARGS..." lines (ARGS split on spaces) from stdin
# and runs each under a 30 s timeout: the exit code, one stderr line holding TEXT.
check_table() {
  local code text args got
  while IFS=$'\t' read -r code text args; do
    [ -z "$code" ] && continue
    # shellcheck disable=SC2086
    timeout 30 "$corridor" $args >out.txt 2>err.txt </dev/null
    got=$?
    [ "$got" -eq "$code" ] || fail "corridor $args exited $got, expected $code"
    stderr_is_one_line_with "$text"
  done
}

CliIssue12.UnsafeParametersAreRefusedNotPlanned() {
  local spec name line text command started
  for spec in "accel|noise: {accel_std: 1e155}|key 'noise.accel_std'" \
    "accel160|noise: {accel_std: 1e160}|key 'noise.accel_std'" \
    "speed|vehicle: {speed: 1e300}|key 'vehicle.speed'" \
    "crawl|vehicle: {speed: 1e-300}|key 'vehicle.speed'" \
    "slow|vehicle: {speed: 1e-4}|key 'vehicle.speed'" \
    "substep|filter: {substep_s: 1e-9}|key 'filter.substep_s'" \
    "steps|vehicle: {speed: 0.01}\nfilter: {substep_s: 0.01}|sub-steps"; do
    IFS='|' read -r name line text <<<"$spec"
    { minimal_scenario; printf '%b\n' "$line"; } >"$name.yaml"
    for command in check plan; do
      started=$SECONDS
      if [ "$command" = plan ]; then
        run 1 plan "$name.yaml" --time-limit 15 -o "$name.json"
      else
        run 1 check "$name.yaml"
      fi
      stderr_is_one_line_with "$name.yaml:8:" "$text"
      [ $((SECONDS - started)) -le 2 ] || fail "$command $name.yaml took $((SECONDS - started)) s"
      [ ! -e "$name.json" ] || fail "$name.json written for a refused scenario"
    done
  done
}

CliIssue12.OutputsStayInTheirFolder() {
  mkdir -p deep/a/b && cd deep/a/b || fail "mkdir"
  minimal_scenario | sed 's|^name: t|name: ../../../escaped|' >up.yaml
  minimal_scenario | sed "s|^name: t|name: $PWD/abs|" >abs.yaml
  run 0 bench up.yaml abs.yaml --modes TEST1 --execution-model joint -o out --report
  local f
  for f in ../../../escaped* ../escaped* "$PWD"/abs-* /tmp/abs-TEST1*; do
    [ -e "$f" ] && fail "$f written outside out/"
  done
  [ -f "out/plans/_._.._.._escaped-TEST1-joint.json" ] ||
    fail "the made-safe plan name is missing: $(ls out/plans)"
  ls out/figures | grep -q '^_._.._.._escaped-joint.png$' || fail "the made-safe figure is missing"
  # Nothing anywhere in the test's folder but the inputs, the captured output and out/.
  local outside
  outside=$(cd "$work" && find . -type f ! -path './deep/a/b/out/*' | sort | tr '\n' ' ')
  [ "$outside" = "./deep/a/b/abs.yaml ./deep/a/b/err.txt ./deep/a/b/out.txt ./deep/a/b/up.yaml " ] ||
    fail "files outside out/: $outside"
  # Names with control characters are refused, shown escaped.
  minimal_scenario | sed 's|^name: t|name: "\\e[2Jt"|' >ansi.yaml
  minimal_scenario | sed 's|^name: t|name: "a\\0b"|' >nul.yaml
  run 1 bench ansi.yaml -o out2
  stderr_is_one_line_with "ansi.yaml:1:" "control characters" '\x1b[2Jt'
  grep -q $'\x1b' err.txt && fail "an escape reached stderr"
  run 1 check nul.yaml
  stderr_is_one_line_with "nul.yaml:1:" '\x00'
  [ ! -e out2/plans ] || [ -z "$(ls out2/plans)" ] || fail "plans written for a refused scenario"
  # Two names that make the same file name would overwrite each other's plans: refused.
  minimal_scenario | sed 's|^name: t|name: a/b|' >slash.yaml
  minimal_scenario | sed 's|^name: t|name: a_b|' >underscore.yaml
  run 1 bench slash.yaml underscore.yaml --modes TEST1 -o out3
  # (after the progress lines of the first scenario's runs)
  tail -n 1 err.txt | grep -q "^underscore.yaml: key 'name'.*slash.yaml.*overwrite each other" ||
    fail "no collision message"
}

CliIssue12.OutputsAreAtomicAndNeverOverwriteInputs() {
  minimal_scenario >x.yaml
  cp x.yaml x.orig
  run 1 plan x.yaml -o x.yaml
  stderr_is_one_line_with "x.yaml: refusing to write the output (-o) over the input file x.yaml"
  cmp x.yaml x.orig || fail "plan overwrote its input"
  run 1 plan x.yaml -o ./sub/../x.yaml
  run 0 plan "$gap" --modes TEST1 -o p.json
  cp p.json p.orig
  run 1 simulate p.json --scenario "$gap" --runs 10 -o p.json
  stderr_is_one_line_with "refusing to write the output (-o) over the input file p.json"
  run 1 simulate p.json --scenario "$gap" --runs 10 -o p
  stderr_is_one_line_with "p.json: refusing"
  cmp p.json p.orig || fail "simulate overwrote its input"
  # A symbolic link at the output path is not followed (docs/cli.md).
  echo precious >target.txt
  ln -s target.txt link.json
  run 4 plan "$gap" --modes TEST1 -o link.json
  stderr_is_one_line_with "link.json: is a symbolic link"
  [ "$(cat target.txt)" = precious ] || fail "the link's target was overwritten"
  # A write that fails (ulimit -f: 1 KiB) leaves the previous plan whole and valid.
  (ulimit -f 1; "$corridor" plan "$gap" --modes TEST1 -o p.json >out.txt 2>err.txt)
  local code=$?
  [ "$code" -eq 4 ] || fail "plan under ulimit -f exited $code, expected 4"
  stderr_is_one_line_with "p.json: write failed" "unchanged"
  cmp p.json p.orig || fail "a failed write changed the previous plan"
  ls -A | grep -q '\.tmp-' && fail "a temporary file was left: $(ls -A)"
  run 0 simulate p.json --scenario "$gap" --runs 10
}

CliIssue12.NonRegularInputsAreRefusedAtOnce() {
  mkfifo fifo.yaml fifo.json fifo.3dmap
  printf 'voxel 4 3 2\n' >ok.3dmap
  printf 'version 1\nok.3dmap\n' >ok.3dscen
  check_table <<TABLE
1	fifo.yaml: is a FIFO (named pipe), not a regular file	check fifo.yaml
1	fifo.yaml: is a FIFO	plan fifo.yaml
1	fifo.json: is a FIFO	simulate fifo.json --scenario $gap
1	fifo.3dmap: is a FIFO	movingai fifo.3dmap ok.3dscen
1	/dev/zero: is a character device	movingai /dev/zero ok.3dscen
1	/dev/zero: is a character device	check /dev/zero
TABLE
  # A piped endless scenario: /dev/stdin is a pipe, refused without reading.
  yes 'x' | timeout 10 "$corridor" check /dev/stdin >out.txt 2>err.txt
  local code=${PIPESTATUS[1]}
  [ "$code" -eq 1 ] || fail "check of an endless pipe exited $code"
  stderr_is_one_line_with "/dev/stdin: is a FIFO"
}

CliIssue12.EveryFlagIsRangeChecked() {
  minimal_scenario >t.yaml
  printf 'voxel 4 3 2\n' >ok.3dmap
  printf 'version 1\nok.3dmap\n' >ok.3dscen
  check_table <<TABLE
1	--time-limit: expected a number in [0, 1000000000], got 'nan'	plan t.yaml --time-limit nan
1	--time-limit: expected a number in	plan t.yaml --time-limit inf
1	--time-limit: expected a number in	plan t.yaml --time-limit -1
1	--time-limit: expected a number in	simulate x.json --scenario t.yaml --time-limit nan
1	--time-limit: expected a number in	bench t.yaml --time-limit 1e400
1	--time-limit: expected a number in	movingai ok.3dmap ok.3dscen --time-limit nan
1	--max-nodes: expected an integer in [1, 4294967295], got '-1'	plan t.yaml --max-nodes -1
1	--max-nodes: expected an integer in [1, 4294967295], got '18446744073709551616'	check t.yaml --max-nodes 18446744073709551616
1	--max-nodes: expected an integer in	check t.yaml --max-nodes 0
1	--max-expansions: expected an integer in	plan t.yaml --max-expansions -1
1	--max-expansions: expected an integer in	plan t.yaml --max-expansions 1e3
1	--memory-limit: expected an integer in	plan t.yaml --memory-limit -5
1	--seed: expected an integer in [0, 18446744073709551615], got '-1'	simulate x.json --scenario t.yaml --seed -1
1	--runs: expected an integer in [2, 10000000]	simulate x.json --scenario t.yaml --runs 3000000000
1	--simulate: expected an integer in [0, 10000000], got '-5'	bench t.yaml --simulate -5
1	--simulate: expected an integer in [0, 10000000], got '1000000000'	bench t.yaml --simulate 1000000000
1	--jobs: expected an integer in [1, 64]	bench t.yaml --jobs 0
1	--threads: expected an integer in [1, 256]	plan t.yaml --threads 1.5
1	--tolerance: expected a number in [0, 1000000000], got 'nan'	movingai ok.3dmap ok.3dscen --tolerance nan
1	--max-voxels: expected an integer in [1, 4611686018427387904], got '0'	movingai ok.3dmap ok.3dscen --max-voxels 0
1	is given twice	plan t.yaml --modes nav=ins;guid=waypoint;guid=wall_following
1	is given twice	plan t.yaml --modes nav=ins;nav=gps
1	is not nav=... or guid=...	plan t.yaml --modes nav=ins;oops
1	--no-such-flag	plan t.yaml --no-such-flag
1	scenario is required	plan
TABLE
  run 0 plan --help
  run 0 --version
}

CliIssue12.SetupLargeInputsAreCappedBeforeTheSetUp() {
  # 20 000 landmarks on the 142 814-node gap map: 2.9e9 visibility tests, refused at once.
  python3 - "$gap" >landmarks.yaml <<'PY' || fail "python3"
import sys
print(open(sys.argv[1]).read())
print("landmarks:")
for i in range(20000):
    print(f"  - [{i % 200}, {(i // 200) % 100}, 0]")
PY
  local started=$SECONDS
  run 1 plan landmarks.yaml --time-limit 1 --memory-limit 50
  stderr_is_one_line_with "landmarks.yaml:" "20000 landmarks x 142814 nodes" "visibility tests"
  run 1 check landmarks.yaml
  # Hundreds of thousands of aliases of one landmark or of one full-map box.
  { minimal_scenario
    printf 'landmarks: [&l [1, 1, 1]'
    for _ in $(seq 200000); do printf ', *l'; done
    echo ']'; } >alias_landmarks.yaml
  run 1 check alias_landmarks.yaml
  stderr_is_one_line_with "alias_landmarks.yaml:" "200001 landmarks are more than the limit of 100000"
  { minimal_scenario
    printf 'obstacles: [&b {box: {min: [0, 0, 5], max: [9, 9, 9]}}'
    for _ in $(seq 99999); do printf ', *b'; done
    echo ']'; } >alias_boxes.yaml
  minimal_scenario | sed 's/size: \[10, 10, 10\]/size: [300, 300, 300]/' >big.yaml
  sed -n '/^obstacles/p' alias_boxes.yaml | sed 's/max: \[9, 9, 9\]/max: [299, 299, 299]/' >>big.yaml
  run 1 check big.yaml
  stderr_is_one_line_with "big.yaml:8:" "the boxes cover" "more than the limit"
  # One 2.1-million-item flow list in a 4 MB file (yaml-cpp would hold ~1 GB for it).
  { minimal_scenario
    printf 'description: ['
    head -c 2100000 /dev/zero | tr '\0' '1' | sed 's/1/1,/g'
    echo '1]'; } >flow.yaml
  run 1 check flow.yaml
  stderr_is_one_line_with "flow.yaml: the file holds" "YAML values" "more than the 2000000"
  [ $((SECONDS - started)) -le 60 ] || fail "the refusals took $((SECONDS - started)) s"
  # The run's --time-limit bounds bench's Monte Carlo too, and simulate's records grow with the
  # runs flown (3e6 asked: 2.6 GB allocated before the first run, 10 s, before issue 12).
  # The limit is 8 s so that the search (0.2 s here) ends well inside it and the Monte Carlo
  # (over 50 s for these runs) is cut; 30 s under the sanitizers of `make test-sanitize`, where
  # the search took 2 to 3 s on a quiet machine and 8 s on a loaded one (the Monte Carlo ~10x).
  local bench_limit=8 within_s=60
  [ -n "${ASAN_OPTIONS:-}" ] && bench_limit=30 within_s=120
  started=$SECONDS
  run 3 bench "$gap" --modes TEST1 --execution-model joint --simulate 300000 \
    --time-limit "$bench_limit" -o b
  stderr_has "the simulation of gap TEST1 stopped: time limit of $bench_limit.000 s reached"
  "$corridor" plan "$gap" --modes TEST1 -o gap.json >/dev/null 2>&1 || fail "planning gap failed"
  # AddressSanitizer reserves terabytes of address space for its shadow memory, so a
  # sanitizer build (ASAN_OPTIONS set by `make test-sanitize`) runs this without the 1 GB cap.
  local cap_kib=1000000
  [ -n "${ASAN_OPTIONS:-}" ] && cap_kib=unlimited
  (ulimit -v "$cap_kib"; "$corridor" simulate gap.json --scenario "$gap" --runs 3000000 \
    --time-limit 1 -o sim >out.txt 2>err.txt)
  local code=$?
  [ "$code" -eq 3 ] || fail "simulate --runs 3000000 under a $cap_kib KiB cap exited $code, expected 3"
  stderr_is_one_line_with "time limit of 1.000 s reached after"
  [ $((SECONDS - started)) -le "$within_s" ] ||
    fail "the limited runs took $((SECONDS - started)) s"
}

CliIssue12.BenchInterruptedLeavesWhatItDidNotProduce() {
  local downtown=$source_dir/scenarios/downtown.yaml
  # Earlier plans of every run (cut at 2000 expansions: quick, and different from a full run).
  # TEST4 first: planning it takes longer than the 3 s before Ctrl-C (CliPlan.CtrlC...).
  local flags=(--modes TEST4,TEST1 --execution-model joint --jobs 1 -o out)
  local started=$(date +%s.%N)
  run 3 bench "$downtown" "${flags[@]}" --max-expansions 2000
  # That run is about one set-up: Ctrl-C goes in at 1.5 times it, after the set-up and early in
  # the TEST4 search (about 4 s alone), on a quiet machine as on a loaded one.
  local wait_s
  wait_s=$(python3 -c 'import sys, time; print(round(1.5 * (time.time() - float(sys.argv[1])) + 0.5, 2))' "$started")
  mkdir before && cp out/plans/*.json before/ || fail "no earlier plans"
  [ "$(ls before | wc -l)" -eq 2 ] || fail "expected 2 earlier plans: $(ls before)"
  "$corridor" bench "$downtown" "${flags[@]}" >out.txt 2>err.txt &
  local pid=$!
  sleep "$wait_s"
  kill -INT "$pid"
  wait "$pid"
  local code=$?
  [ "$code" -eq 130 ] || fail "bench after Ctrl-C exited $code, expected 130"
  # The run under way wrote its partial plan; the runs that never started left theirs alone.
  local same=0 f
  for f in before/*.json; do
    cmp -s "$f" "out/plans/${f#before/}" && same=$((same + 1))
    python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "out/plans/${f#before/}" ||
      fail "out/plans/${f#before/} is not valid JSON"
  done
  [ "$same" -eq 1 ] || fail "$same of 2 earlier plans left as they were, expected 1"
  cmp -s before/downtown-TEST1-joint.json out/plans/downtown-TEST1-joint.json ||
    fail "the TEST1 run never started but its plan changed"
  grep -l '"message": "interrupted after' out/plans/*.json >/dev/null ||
    fail "the interrupted run's partial plan is missing"
}

# downtown at 2 m x 2 m x 1 m with 100 landmarks: 2,393,209 nodes, about 28 s of set-up
# (availability maps, distance field, cost-to-go) on the shared 2-core machine.
big_setup_scenario() {
  python3 - "$source_dir/scenarios/downtown.yaml" <<'PY' || fail "python3"
import sys
text = open(sys.argv[1]).read()
text = text.replace("resolution: [4, 4, 3]", "resolution: [2, 2, 1]")
text = text.replace("size: [111, 111, 17]", "size: [221, 221, 49]")
print(text)
print("landmarks:")
for x in range(0, 400, 40):
    for y in range(0, 400, 40):
        print(f"  - [{x}, {y}, 2]")
PY
}

now_ms() { echo $(($(date +%s%N) / 1000000)); }

CliIssue12.SetUpStopsAtTheTimeLimitAndCtrlC() {
  big_setup_scenario >big.yaml
  local downtown=$source_dir/scenarios/downtown.yaml t0 ms code pid
  # --time-limit bounds the set-up: stopped in the stage it reached, a plan file with the status.
  t0=$(now_ms)
  run 3 plan big.yaml --time-limit 0.5 -o time.json
  ms=$(($(now_ms) - t0))
  [ "$ms" -le 6000 ] || fail "--time-limit 0.5 ended the set-up after $ms ms"
  stderr_is_one_line_with "time limit of 0.500 s reached during the" "(set-up; no search was run)"
  file_has time.json '"status": "budget_exceeded"' '"message": "time limit of 0.500 s reached during the'
  # corridor's own reader accepts it (simulate reads the plan, then refuses a plan not found).
  run 1 simulate time.json --scenario "$downtown" --runs 10
  stderr_is_one_line_with "budget_exceeded"
  # Ctrl-C in the middle of the set-up: exit 130 within about a second, the file says where.
  "$corridor" plan big.yaml -o interrupted.json >out.txt 2>err.txt &
  pid=$!
  sleep 2
  t0=$(now_ms)
  kill -INT "$pid"
  wait "$pid"
  code=$?
  ms=$(($(now_ms) - t0))
  [ "$code" -eq 130 ] || fail "plan after Ctrl-C in the set-up exited $code, expected 130"
  [ "$ms" -le 1500 ] || fail "plan took $ms ms from Ctrl-C to exit"
  echo "Ctrl-C to exit in the set-up: $ms ms" >&2
  stderr_is_one_line_with "interrupted during the" "(set-up; no search was run)"
  file_has interrupted.json '"status": "budget_exceeded"' '"message": "interrupted during the'
  run 1 simulate interrupted.json --scenario "$downtown" --runs 10
  stderr_is_one_line_with "budget_exceeded"
  # check and simulate stop their set-up on Ctrl-C as well.
  "$corridor" check big.yaml >out.txt 2>err.txt &
  pid=$!
  sleep 2
  kill -INT "$pid"
  wait "$pid"
  code=$?
  [ "$code" -eq 130 ] || fail "check after Ctrl-C in the set-up exited $code, expected 130"
  stderr_is_one_line_with "big.yaml: interrupted during the"
}

CliIssue12.OutOfMemoryWritesTheStatus() {
  # AddressSanitizer reserves terabytes of address space: no address-space cap under it.
  [ -n "${ASAN_OPTIONS:-}" ] && return 0
  # An open 500 x 500 x 200 map: 50,000,000 nodes, about 1 GB of set-up tables at the measured
  # 20 bytes a node (kApproxSessionBytesPerNode), in 600 MB of address space.
  minimal_scenario | sed 's/size: \[10, 10, 10\]/size: [500, 500, 200]/' >wide.yaml
  local threads code
  for threads in 1 2; do
    (ulimit -v 600000; "$corridor" plan wide.yaml --threads $threads -o oom$threads.json \
      >out.txt 2>err.txt)
    code=$?
    [ "$code" -eq 3 ] || fail "plan out of memory (--threads $threads) exited $code, expected 3"
    stderr_is_one_line_with "out of memory during the set-up"
    file_has oom$threads.json '"status": "budget_exceeded"' 'out of memory during the set-up'
  done
  # corridor's own reader accepts the file (simulate reads it, then refuses a plan not found).
  minimal_scenario >t.yaml
  run 1 simulate oom1.json --scenario t.yaml --runs 10
  stderr_is_one_line_with "budget_exceeded"
}

# A city scenario on the file $1 (a CityJSON, OSM or OctoMap file), 4 m nodes.
city_scenario_on() {
  printf 'name: c\nmap:\n  source: %s\n  resolution: [4, 4, 3]\n  height: 24\nstart: [1, 1, 9]\ngoal: [9, 9, 9]\n' "$1"
}

CliIssue12.CityMissionAndViewFilesFollowTheFileRules() {
  local wall=$source_dir/scenarios/wall.yaml cities=$source_dir/data/cities f
  mkfifo fifo.json fifo.osm fifo.bt fifo_sim.json
  ln -s /dev/zero zero.json
  truncate -s 600M huge.json
  for f in fifo.json fifo.osm fifo.bt zero.json huge.json; do city_scenario_on "$f" >"on_$f.yaml"; done
  # City files: regular files only, refused at once; a file above its cap refused unread.
  check_table <<TABLE
1	fifo.json: is a FIFO (named pipe), not a regular file	check on_fifo.json.yaml
1	fifo.osm: is a FIFO (named pipe), not a regular file	check on_fifo.osm.yaml
1	fifo.bt: is a FIFO (named pipe), not a regular file	plan on_fifo.bt.yaml
1	zero.json: is a character device	check on_zero.json.yaml
1	huge.json: the file is 600.0 MiB, more than the 512.0 MiB a CityJSON file may have	check on_huge.json.yaml
TABLE
  # Hostile content of the city files: one message naming the file, exit 1.
  python3 - "$cities/multi_lod.json" <<'PY' || fail "python3"
import json, sys
src = json.load(open(sys.argv[1]))
for name, edit in [("scale", lambda j: j["transform"].__setitem__("scale", [1e308, 1e308, 1e308])),
                   ("vertex", lambda j: j["vertices"].__setitem__(0, [10**308, 0, 0]))]:
    j = json.loads(json.dumps(src))
    edit(j)
    json.dump(j, open(f"{name}.city.json", "w"))
PY
  python3 - <<'PY' || fail "python3"
corners = [(48.1350, 10.0680), (48.1352, 10.0680), (48.1352, 10.0683), (48.1350, 10.0683)]
ring = "".join(f'<node id="{i + 1}" lat="{a}" lon="{b}"/>' for i, (a, b) in enumerate(corners))
for name, tag in [("huge_height", 'k="height" v="1e308"'), ("huge_levels", 'k="building:levels" v="1e306"')]:
    with open(f"{name}.osm", "w") as f:
        f.write('<osm version="0.6">' + ring + '<way id="7"><nd ref="1"/><nd ref="2"/><nd ref="3"/>'
                f'<nd ref="4"/><nd ref="1"/><tag k="building" v="yes"/><tag {tag}/></way></osm>')
with open("long_way.osm", "w") as f:
    f.write('<osm version="0.6"><node id="1" lat="48.135" lon="10.068"/>'
            '<node id="2" lat="48.136" lon="10.069"/><node id="3" lat="48.135" lon="10.069"/>'
            '<way id="9">' + '<nd ref="1"/><nd ref="2"/><nd ref="3"/>' * 333334 +
            '<nd ref="1"/><tag k="building" v="yes"/></way></osm>')
PY
  for f in scale.city.json vertex.city.json huge_height.osm huge_levels.osm long_way.osm; do
    city_scenario_on "$f" >"on_$f.yaml"
    timeout 30 "$corridor" check "on_$f.yaml" >out.txt 2>err.txt </dev/null
    local code=$?
    [ "$code" -eq 1 ] || fail "check on_$f.yaml exited $code, expected 1"
    stderr_is_one_line_with "$f"
  done
  # The viewer's and the exports' inputs and outputs: the same rules as plan files.
  run 0 plan "$wall" --modes TEST1 -o wall.json
  cp wall.json wall.orig
  run 1 view wall.json --simulation fifo_sim.json -o page.html
  stderr_is_one_line_with "fifo_sim.json: is a FIFO"
  run 1 view wall.json -o wall.json
  stderr_is_one_line_with "refusing to write the output (-o) over the input file wall.json"
  run 1 export wall.json --origin 52,4,0 --format geojson -o wall.json
  stderr_is_one_line_with "refusing to write the output (-o) over the input file wall.json"
  cmp wall.json wall.orig || fail "an input was overwritten"
  echo precious >target.txt
  ln -s target.txt page.html
  ln -s target.txt mission.geojson
  run 4 view wall.json -o page.html
  stderr_is_one_line_with "page.html: is a symbolic link"
  run 4 export wall.json --origin 52,4,0 -o mission.geojson
  stderr_is_one_line_with "mission.geojson: is a symbolic link"
  [ "$(cat target.txt)" = precious ] || fail "a link's target was overwritten"
  # Written atomically: no temporary file left, the page and the export whole.
  run 0 view wall.json -o real.html
  run 0 export wall.json --origin 52,4,0 -o real.geojson
  ls -A | grep -q '\.tmp' && fail "a temporary file was left: $(ls -A)"
  return 0
}

# --- corridor view and the progress line (issue 14) ---

# No carriage return or escape sequence in a file: no progress line was drawn there.
no_progress_in() {
  if grep -q $'\r\|\x1b' "$1"; then fail "$1 holds a progress line"; fi
}

CliView.BadInputsWriteNothing() {
  local wall=$source_dir/scenarios/wall.yaml canyon=$source_dir/scenarios/canyon.yaml
  run 0 plan "$wall" --modes TEST1 -o wall.json
  run 1 view missing.json -o page.html
  grep -qF "missing.json" err.txt || fail "the message does not name the plan"
  [ "$(wc -l <err.txt)" -eq 1 ] || fail "more than one line on stderr"
  run 1 view wall.json --scenario "$canyon" -o page.html
  grep -qF "'wall'" err.txt && grep -qF "'canyon'" err.txt || fail "mismatch not named"
  run 1 view wall.json --simulation wall.json -o page.html
  grep -qF "corridor-sim/1" err.txt || fail "a plan taken for a simulation report"
  [ -e page.html ] && fail "a page was written on bad input"
  run 4 view wall.json -o no/such/dir/page.html
  grep -qF "no/such/dir/page.html" err.txt || fail "the I/O message does not name the page"
  ls no 2>/dev/null && fail "something was written"
  # A good page, twice: the same bytes.
  run 0 view wall.json --scenario "$wall" -o a.html
  run 0 view wall.json --scenario "$wall" -o b.html
  cmp -s a.html b.html || fail "the same input wrote different pages"
  [ -e a.html.tmp ] && fail "the temporary file was left"
  grep -q '<script src=\|<link ' a.html && fail "the page loads something"
  return 0
}

CliProgress.NothingWhenStderrIsNotATerminal() {
  local wall=$source_dir/scenarios/wall.yaml canyon=$source_dir/scenarios/canyon.yaml
  run 0 plan "$canyon" --modes TEST4 -o canyon.json
  no_progress_in err.txt
  run 0 simulate canyon.json --scenario "$canyon" --runs 300 --no-baseline
  no_progress_in err.txt
  [ -s err.txt ] && fail "simulate wrote to stderr"
  run 0 bench "$wall" --modes TEST1,TEST3 --execution-model joint -o bench
  no_progress_in err.txt
  [ "$(grep -c '^\[[0-9]/2\]' err.txt)" -eq 2 ] || fail "bench's per-run lines are missing"
  return 0
}

CliProgress.OnATerminalRedrawnInPlace() {
  local wall=$source_dir/scenarios/wall.yaml
  run 0 plan "$wall" --modes TEST4 -o wall.json
  # script(1) gives the command a terminal; the typescript holds what it drew.
  script -q -e -c "'$corridor' simulate wall.json --scenario '$wall' --runs 200 --no-baseline" \
    tty.txt >/dev/null || fail "simulate on a terminal failed"
  grep -qa $'\r\x1b\[K' tty.txt || fail "no line redrawn in place"
  grep -qa "200/200 runs" tty.txt || fail "no final count of runs"
  grep -qa "elapsed" tty.txt || fail "no elapsed time"
  script -q -e -c "'$corridor' bench '$wall' --modes TEST1,TEST3 --execution-model joint -o b" \
    tty.txt >/dev/null || fail "bench on a terminal failed"
  grep -qa "corridor bench: 2/2 runs" tty.txt || fail "bench shows no count of runs"
  grep -qa "expansions" tty.txt || fail "bench shows no expansions"
  script -q -e -c "'$corridor' simulate wall.json --scenario '$wall' --runs 200 --no-baseline --quiet" \
    tty.txt >/dev/null || fail "simulate --quiet on a terminal failed"
  # (the terminal turns every newline into \r\n: look for the erase sequence)
  if grep -qa $'\x1b\[K' tty.txt; then fail "--quiet drew a progress line"; fi
  grep -qa "simulated" tty.txt || fail "simulate --quiet printed no result"
  return 0
}

declare -F "$case_name" >/dev/null || { echo "unknown case $case_name" >&2; exit 2; }
"$case_name"
echo "PASS: $case_name"
