#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (CORRIDOR_FUZZ=ON) and runs each for a bounded time.
#
#   scripts/fuzz.sh [TARGET...]      TARGET: scenario, plan, cityjson, osm (default: all)
#
# Environment: FUZZ_BUILD (build-fuzz), FUZZ_SECONDS (60, per target), FUZZ_JOBS (build jobs,
# nproc). The corpus a run grows is kept in $FUZZ_BUILD/corpus/<target>/ (not in the repository);
# the committed seeds are fuzz/corpus/<target>/ and, for scenarios, scenarios/. A crash leaves
# its input in $FUZZ_BUILD/artifacts/<target>/ and makes this script exit non-zero: turn it into
# a test in tests/io/fuzz_regression_test.cc (docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${FUZZ_BUILD:-build-fuzz}
seconds=${FUZZ_SECONDS:-60}
jobs=${FUZZ_JOBS:-$(nproc)}
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(scenario plan cityjson osm)

scripts/install-deps.sh fuzz
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" -DCORRIDOR_FUZZ=ON -DCORRIDOR_BUILD_TESTS=OFF \
  -DCORRIDOR_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j "$jobs" --target "${targets[@]/#/fuzz_}"

status=0
for t in "${targets[@]}"; do
  case "$t" in
    scenario) seeds=(fuzz/corpus/scenario scenarios); max_len=8192 ;;
    plan) seeds=(fuzz/corpus/plan); max_len=16384 ;;
    cityjson) seeds=(fuzz/corpus/cityjson); max_len=16384 ;;
    osm) seeds=(fuzz/corpus/osm); max_len=16384 ;;
    *) echo "unknown fuzz target '$t' (scenario, plan, cityjson, osm)" >&2; exit 2 ;;
  esac
  corpus="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  log="$build/fuzz_$t.log"
  echo "fuzz_$t: ${seconds} s, log $log"
  # halt_on_error etc. come from -fno-sanitize-recover=all; detect_leaks makes a leak a finding.
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" \
      "$corpus" "${seeds[@]}" >"$log" 2>&1; then
    echo "fuzz_$t: FAILED, input in $artifacts/:" >&2
    grep -E "ERROR|SUMMARY|Test unit written" "$log" >&2 || tail -30 "$log" >&2
    status=1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE" "$log" || true
  echo "fuzz_$t: corpus $(find "$corpus" -type f | wc -l) inputs"
done
exit $status
