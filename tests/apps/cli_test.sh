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

fail() {
  echo "FAIL: $*" >&2
  for f in out.txt err.txt; do
    [ -f "$f" ] && { echo "--- $f" >&2; head -c 3000 "$f" >&2; }
  done
  exit 1
}

# run EXPECTED_CODE ARGS...: runs corridor with ARGS, stdout to out.txt, stderr to err.txt.
run() {
  local expected=$1
  shift
  "$corridor" "$@" >out.txt 2>err.txt
  local code=$?
  [ "$code" -eq "$expected" ] || fail "corridor $* exited $code, expected $expected"
}

# stderr_is_one_line_with TEXT...: stderr is exactly one line and contains every TEXT.
stderr_is_one_line_with() {
  local lines
  lines=$(wc -l <err.txt)
  [ "$lines" -eq 1 ] || fail "stderr has $lines lines, expected 1"
  for text in "$@"; do
    grep -qF -- "$text" err.txt || fail "stderr lacks '$text'"
  done
}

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
      "24.7 GiB" "--max-nodes"
  done
  # By default the limit is half this machine's memory: the city (24.7 GiB to plan) is refused
  # on a machine of less than ~50 GB, at once.
  local memory_kb
  memory_kb=$(awk '/MemTotal/ {print $2}' /proc/meminfo)
  if [ "$memory_kb" -lt 50000000 ]; then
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
  # The maps alone (142,814 nodes at ~126 bytes: 17.2 MiB) exceed 10 MiB: refused before the
  # search.
  run 3 plan "$gap" --memory-limit 10 -o memory.json
  stderr_is_one_line_with "memory limit of 10 MiB reached before the search" "142814 nodes"
  file_has memory.json '"status": "budget_exceeded"' 'memory limit of 10 MiB'
  # 20 MiB leave ~2.8 MiB for the search, less than its per-node tables (40 bytes a node).
  run 3 plan "$gap" --memory-limit 20 -o search.json
  stderr_is_one_line_with "memory limit of 20 MiB reached (~17 MiB of maps, the rest for the"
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

CliPlan.CtrlCStopsCleanlyWithAPartialPlan() {
  "$corridor" plan "$source_dir/scenarios/downtown.yaml" -o interrupted.json >out.txt 2>err.txt &
  local pid=$!
  sleep 2
  kill -INT "$pid"
  wait "$pid"
  local code=$?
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
  run 3 simulate gap.json --scenario "$gap" --runs 5000 --memory-limit 20 -o memory
  stderr_is_one_line_with "memory limit of" "of 5000 runs" "--memory-limit 20 MiB"
  file_has memory.json '"requested_runs": 5000' '"stopped": "memory limit of'
  # The maps alone do not fit.
  run 3 simulate gap.json --scenario "$gap" --runs 10 --memory-limit 5
  stderr_is_one_line_with "memory limit of 5 MiB reached before the first run"
}

CliSimulate.CtrlCStopsCleanlyWithAPartialReport() {
  "$corridor" plan "$gap" --modes TEST1 -o gap.json >/dev/null 2>&1 || fail "planning gap failed"
  "$corridor" simulate gap.json --scenario "$gap" --runs 30000 -o interrupted >out.txt 2>err.txt &
  local pid=$!
  sleep 1.5
  kill -INT "$pid"
  wait "$pid"
  local code=$?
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
      --memory-limit 20 -o "cut-$threads"
  done
  cmp cut-1.json cut-3.json || fail "capped reports differ between --threads 1 and 3"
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
