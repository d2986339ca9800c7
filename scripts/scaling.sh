#!/usr/bin/env bash
# The scaling measurement and figure of docs/performance.md (issue 16): TEST4 joint across a
# synthetic block city (scripts/synthetic_city.py) at several lattice sizes, one `corridor plan`
# after the other on one thread, timed with /usr/bin/time (wall clock, maximum RSS) and the
# plan's own search time (--record-time); then bench/scaling_figure draws scaling.png.
#
# usage: scripts/scaling.sh [-b BUILD_DIR] [-o OUT_DIR] [-t TIME_LIMIT_S] [-w W] [-r] [SIZE ...]
#   -t: the plan's --time-limit (set-up and search; 0: none)
#   -w: the plan's --suboptimality (weighted A*, the plan's cost within W of the optimum; 1: the
#       exact search), so that the crossings of the large lattices can finish
#   -r: do not plan again the sizes OUT_DIR already holds a run of (plan and timing files);
#       tabulate them and draw the figure
#   SIZE is NIxNJxNK (default: 101x101x14 221x221x17 500x500x20 1000x1000x30 2000x2000x40)
# Writes OUT_DIR/scaling.tsv (label nodes setup_s search_s total_s peak_rss_mib status),
# OUT_DIR/scaling.png and, per size, the scenario, the plan and the command's stderr.
# A size whose search hits the time limit is drawn with its status (budget_exceeded): the
# limit ends the search cleanly with the partial path it reached.
set -euo pipefail

build=build
out=scaling
time_limit=0
weight=1
reuse=0
while getopts "b:o:t:w:r" opt; do
  case "$opt" in
    b) build=$OPTARG ;;
    o) out=$OPTARG ;;
    t) time_limit=$OPTARG ;;
    w) weight=$OPTARG ;;
    r) reuse=1 ;;
    *) echo "usage: $0 [-b BUILD_DIR] [-o OUT_DIR] [-t TIME_LIMIT_S] [-w W] [-r] [SIZE ...]" >&2; exit 1 ;;
  esac
done
shift $((OPTIND - 1))
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(101x101x14 221x221x17 500x500x20 1000x1000x30 2000x2000x40)

here=$(cd "$(dirname "$0")" && pwd)
corridor=$build/apps/corridor/corridor
figure=$build/bench/scaling_figure
for tool in "$corridor" "$figure" /usr/bin/time; do
  [ -x "$tool" ] || { echo "scaling.sh: $tool is missing (build the corridor and scaling_figure targets)" >&2; exit 1; }
done
mkdir -p "$out"
table=$out/scaling.tsv
printf 'label\tnodes\tsetup_s\tsearch_s\ttotal_s\tpeak_rss_mib\tstatus\n' >"$table"

for size in "${sizes[@]}"; do
  IFS=x read -r ni nj nk <<<"$size"
  nodes=$((ni * nj * nk))
  scenario=$out/city-$size.yaml
  if [ "$reuse" = 1 ] && [ -s "$out/plan-$size.json" ] && [ -s "$out/time-$size.txt" ]; then
    echo "scaling.sh: $size ($nodes nodes): the run in $out" >&2
  else
    python3 "$here/synthetic_city.py" "$ni" "$nj" "$nk" -o "$scenario"
    echo "scaling.sh: $size ($nodes nodes)" >&2
    set +e
    /usr/bin/time -f '%e %M' -o "$out/time-$size.txt" "$corridor" plan "$scenario" --modes TEST4 \
      --execution-model joint --threads 1 --record-time --time-limit "$time_limit" \
      --suboptimality "$weight" --max-nodes $((nodes + 1)) -q -o "$out/plan-$size.json" >"$out/stdout-$size.txt" 2>"$out/stderr-$size.txt"
    code=$?
    set -e
  fi
  if [ ! -s "$out/plan-$size.json" ]; then
    echo "scaling.sh: $size: no plan written (exit ${code:-?}), see $out/stderr-$size.txt" >&2
    continue
  fi
  # The last line: /usr/bin/time puts "Command exited with non-zero status N" before it when the
  # plan ends with budget_exceeded (exit 3).
  read -r wall_s rss_kib < <(tail -n 1 "$out/time-$size.txt")
  python3 - "$out/plan-$size.json" "$size" "$nodes" "$wall_s" "$rss_kib" >>"$table" <<'PY'
import json, sys
plan, label, nodes, wall_s, rss_kib = sys.argv[1:]
d = json.load(open(plan))
search_s = d["stats"]["time_ms"] / 1000.0
wall = float(wall_s)
# set-up: everything of the command before the search (map, availability, distance field,
# cost-to-go), taken as the wall time minus the search; smoothing and output are in it too.
print(f"{label}\t{nodes}\t{max(wall - search_s, 0.0):.3f}\t{search_s:.3f}\t{wall:.3f}\t{int(rss_kib) / 1024:.1f}\t{d['status']}")
PY
done
caption="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) cores; load average $(cut -d' ' -f1-3 /proc/loadavg) at the end; $(date -u +%Y-%m-%dT%H:%MZ)"
"$figure" "$table" "$out/scaling.png" "$caption"
echo "scaling.sh: wrote $table and $out/scaling.png" >&2
