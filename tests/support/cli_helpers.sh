# Helpers of the command-line tests (sourced by tests/mission/export_cli_test.sh; the same as
# tests/apps/cli_test.sh's, which can source this file too). Expects $corridor; works in the
# current folder: stdout to out.txt, stderr to err.txt.

# fail MESSAGE: prints it with the head of out.txt and err.txt and exits 1.
fail() {
  echo "FAIL: $*" >&2
  for f in out.txt err.txt; do
    [ -f "$f" ] && { echo "--- $f" >&2; head -c 3000 "$f" >&2; }
  done
  exit 1
}

# run EXPECTED_CODE ARGS...: runs corridor with ARGS; fails unless it exits EXPECTED_CODE.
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
