#!/usr/bin/env bash
# End-to-end tests of `corridor replan` and `corridor simulate --events` (issue 18): exit codes,
# one-line messages, the new plan accepted by simulate, export and view.
#
#   replan_cli_test.sh CASE CORRIDOR SOURCE_DIR WORK_DIR
set -u

case_name=$1
corridor=$2
source_dir=$3
work=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
# shellcheck source=../support/cli_helpers.sh
source "$source_dir/tests/support/cli_helpers.sh"

wall="$source_dir/scenarios/wall.yaml"

plan_wall() {
  run 0 plan "$wall" --modes TEST4 -q -o wall.json
}

CliReplan.BadInputsOneMessage() {
  plan_wall
  local nodes
  nodes=$(python3 -c "import json; print(len(json.load(open('wall.json'))['smoothed']['nodes']))")
  run 1 replan wall.json --scenario "$wall" --at-node "$((nodes - 1))" -o new.json
  stderr_is_one_line_with "is the goal"
  [ -e new.json ] && fail "a refused replan wrote a file"
  run 1 replan wall.json --scenario "$wall" --at-node 99999 -o new.json
  stderr_is_one_line_with "beyond"
  run 1 replan wall.json --scenario "$wall" --at-node -1 -o new.json
  stderr_is_one_line_with "--at-node"
  run 1 replan wall.json --scenario "$wall" -o new.json
  stderr_is_one_line_with "exactly one of --at-node"
  run 1 replan wall.json --scenario "$wall" --at-node 1 --event gps-gone -o new.json
  stderr_is_one_line_with "--event" "gps-gone"
  run 1 replan wall.json --scenario "$wall" --at-node 1 --event landmark-missing:7 -o new.json
  stderr_is_one_line_with "landmark"
  run 1 replan wall.json --scenario "$wall" --at-node 1 -o wall.json
  stderr_is_one_line_with "refusing to write the output"
  printf '{"format": "corridor-events/1", "events": [{"t_s": "soon", "event": "gps-lost"}]}' > bad.json
  run 1 simulate wall.json --scenario "$wall" --events bad.json --runs 10
  stderr_is_one_line_with "bad.json" "events[0].t_s"
  run 1 simulate wall.json --scenario "$wall" --events /dev/zero --runs 10
  stderr_is_one_line_with "/dev/zero"
  return 0
}

CliReplan.NewPlanIsAcceptedEverywhere() {
  plan_wall
  run 0 replan wall.json --scenario "$wall" --at-node 1 --event mode-failed:optical_flow \
    -o new.json
  grep -q "searched again\|still flies" out.txt || fail "no replan line"
  python3 - <<'PY' || fail "new.json does not start at node 1 of wall.json"
import json
a = json.load(open("wall.json"))["smoothed"]["nodes"]
n = json.load(open("new.json"))
b = n["smoothed"]["nodes"]
assert b[0]["index"] == a[1]["index"] and b[0]["P"] == a[1]["P"] and b[0]["E"] == a[1]["E"]
assert b[0]["t_s"] == a[1]["t_s"] and b[0]["navigation"] is None
assert n["replan"]["from_node"] == 1 and n["replan"]["observations"] == ["mode-failed:optical_flow"]
assert all(x["navigation"] != "optical_flow" for x in b[1:])
PY
  # The same replan prepared ahead: returned as it is (same bytes), without a search.
  run 0 replan wall.json --scenario "$wall" --at-node 1 --event mode-failed:optical_flow \
    --prepared new.json -o again.json
  grep -q "prepared replan still holds\|still flies" out.txt || fail "prepared replan not used"
  cmp -s new.json again.json || fail "the prepared replan's bytes differ"
  run 0 simulate new.json --scenario "$wall" --runs 50 --no-baseline
  run 0 export new.json --format csv -o new.csv --origin 52,4,0
  run 0 view new.json --scenario "$wall" -o new.html
  # The replan of the replan, by time.
  run 0 replan new.json --scenario "$wall" --at-time 3 -o newer.json
  printf '{"format": "corridor-events/1", "events": [{"t_s": 2, "event": "mode-failed", "mode": "optical_flow"}]}' > ev.json
  run 0 simulate wall.json --scenario "$wall" --events ev.json --runs 40 -o events
  [ -f events.json ] || fail "no events.json"
  grep -q '"format": "corridor-events-sim/1"' events.json || fail "events.json has no format"
  cp events.json first.json
  run 0 simulate wall.json --scenario "$wall" --events ev.json --runs 40 --threads 2 -o events
  cmp -s events.json first.json || fail "events report differs across thread counts"
  return 0
}

CliReplan.DeadlineAnswersWithFactorOrFallback() {
  plan_wall
  local nodes
  nodes=$(python3 -c "import json; print(len(json.load(open('wall.json'))['smoothed']['nodes']))")
  # Too small a budget: exit 3, one line saying so, the fallback (or none) in the file; the same
  # bytes twice with an expansion budget.
  run 3 replan wall.json --scenario "$wall" --at-node 1 --event gps-lost --deadline-expansions 5 \
    -o small.json
  stderr_is_one_line_with "within the deadline" "5 expansions"
  run 3 replan wall.json --scenario "$wall" --at-node 1 --event gps-lost --deadline-expansions 5 \
    -o small2.json
  cmp -s small.json small2.json || fail "the same deadline replan wrote different bytes"
  # Enough budget near the goal: a plan with its factor, recorded twice.
  run 0 replan wall.json --scenario "$wall" --at-node "$((nodes - 3))" --event gps-lost \
    --deadline-expansions 100000 --deadline-ms 60000 -o big.json
  grep -q "^deadline   plan" out.txt || fail "no deadline line: $(cat out.txt)"
  python3 - <<'PY' || fail "deadline blocks wrong"
import json
s = json.load(open("small.json"))
d = s["replan"]["deadline"]
assert s["status"] == "budget_exceeded" and d["outcome"] in ("descent", "none"), d
assert d["expansions"] == 5 and "factor" not in d and d["expanded"] <= 5
if d["outcome"] == "descent":
    col = [n["index"] for n in s["smoothed"]["nodes"]]
    assert all(c[:2] == col[0][:2] and c[2] == col[0][2] - i for i, c in enumerate(col)), col
b = json.load(open("big.json"))
d = b["replan"]["deadline"]
assert b["status"] == "found" and d["outcome"] == "plan" and d["factor"] >= 1.0, d
assert b["stats"].get("suboptimality", 1.0) == d["factor"]
PY
  run 1 replan wall.json --scenario "$wall" --at-node 1 --event gps-lost --deadline-weights 1,3 \
    -o bad.json
  stderr_is_one_line_with "--deadline-weights"
  run 1 replan wall.json --scenario "$wall" --at-node 1 --event gps-lost --deadline-ms 50 \
    --suboptimality 2 -o bad.json
  stderr_is_one_line_with "--suboptimality"
  return 0
}

declare -F "$case_name" >/dev/null || { echo "unknown case $case_name" >&2; exit 2; }
"$case_name"
echo "PASS: $case_name"
