#!/usr/bin/env bash
# The command line of `corridor view` and of the progress line (issue 14): bad inputs give one
# message and write nothing; progress appears on a terminal only, never in redirected output or
# with --quiet.
#
#   view_progress_test.sh CASE CORRIDOR SOURCE_DIR WORK_DIR
set -u

case_name=$1
corridor=$2
source_dir=$3
work=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1

fail() {
  echo "FAIL: $*" >&2
  for f in out.txt err.txt tty.txt; do
    [ -f "$f" ] && { echo "--- $f" >&2; head -c 3000 "$f" | cat -v >&2; }
  done
  exit 1
}

run() {
  local expected=$1
  shift
  "$corridor" "$@" >out.txt 2>err.txt
  local code=$?
  [ "$code" -eq "$expected" ] || fail "corridor $* exited $code, expected $expected"
}

# No carriage return or escape sequence in a file: no progress line was drawn there.
no_progress_in() {
  if grep -q $'\r\|\x1b' "$1"; then fail "$1 holds a progress line"; fi
}

wall=$source_dir/scenarios/wall.yaml
canyon=$source_dir/scenarios/canyon.yaml

CliView.BadInputsWriteNothing() {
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

"$case_name"
