# The two set-up commands of the README: `make demo` and `make test`.
# Reliability (docs/reliability.md): `make test-sanitize`, `make fuzz`, `make lint`.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
CORRIDOR := $(BUILD)/apps/corridor/corridor

.PHONY: all deps configure build demo demo-viewer test test-sanitize fuzz lint clean replan-check risk-check

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

SUITE := scenarios/wall.yaml scenarios/gap.yaml scenarios/canyon.yaml scenarios/field.yaml \
	scenarios/downtown.yaml
# Real cities (issue 13; data/cities/, licences in its README): a section each in the report.
CITIES := scenarios/delfshaven.yaml scenarios/delft.yaml scenarios/munich.yaml

# The paper's experiment (section VI) on the suite: plans, tables and figures in results/.
demo: build
	$(CORRIDOR) check scenarios/canyon.yaml
	@mkdir -p results
	$(CORRIDOR) check scenarios/delfshaven.yaml --figure results/delfshaven_check.png
	$(CORRIDOR) bench $(SUITE) $(CITIES) --modes TEST1,TEST2,TEST3,TEST4 --execution-model paper,joint \
	  --jobs $(JOBS) --simulate 500 --compare-pareto all --report -o results
	@$(MAKE) --no-print-directory demo-viewer
	@echo "report: results/report.md"

# One 3D viewer page per scenario (its TEST4 joint plan with 200 Monte Carlo trajectories'
# worth of runs, 30 drawn), linked from the report: results/viewer/NAME.html, NAME the
# scenario's `name`.
demo-viewer:
	@mkdir -p results/viewer
	@for s in $(SUITE) $(CITIES); do \
	  n=$$(sed -n 's/^name: *//p' $$s | head -n 1); p=results/plans/$$n-TEST4-joint.json; \
	  $(CORRIDOR) simulate $$p --scenario $$s --runs 200 --json-trajectories 30 --no-baseline \
	    --quiet -o results/viewer/$$n-sim >/dev/null && \
	  $(CORRIDOR) view $$p --scenario $$s --simulation results/viewer/$$n-sim.json \
	    -o results/viewer/$$n.html || exit 1; \
	done

# The viewer's browser test (tests/view) needs chromium: the `browser` extra installs it.
test: build
	@scripts/install-deps.sh browser
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The whole suite under AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer,
# built with gcc at -O1 with assertions on, in its own build directory. The planning tests take
# up to ~10 times their Release time, so the per-test timeout is 900 s here (the slowest took
# 224 s, docs/reliability.md). -g1 (line tables only) keeps file:line in the stack traces and
# compiles faster than -g (planner.cc: 67 s against 92 to 134 s, objects 8 MB against 22 MB).
# SANITIZE_EXCLUDE is a ctest -E regex, by default the tests named in tests/sanitize-exclude.txt
# (with the reason for each: the code they run is run sanitized by smaller tests too).
SANITIZE_BUILD ?= build-sanitize
SANITIZE_EXCLUDE ?= ^($(shell sed -e 's/\#.*//' -e 's/[[:space:]]*$$//' -e '/^$$/d' \
  tests/sanitize-exclude.txt | paste -sd '|'))$$
test-sanitize: deps
	@cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" -DCORRIDOR_SANITIZE=ON \
	  -DCORRIDOR_BUILD_BENCHMARKS=OFF -DCORRIDOR_TEST_TIMEOUT=900 \
	  -DCORRIDOR_TEST_DISCOVERY_TIMEOUT=300 $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	@cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=1:detect_stack_use_after_return=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/lsan-suppressions.txt:print_suppressions=0 \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) $(if $(SANITIZE_EXCLUDE),-E '$(SANITIZE_EXCLUDE)')

# libFuzzer targets for the scenario and plan readers (clang), FUZZ_SECONDS each.
FUZZ_SECONDS ?= 60
fuzz:
	@FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_JOBS=$(JOBS) scripts/fuzz.sh

# clang-tidy 14 with the repository's .clang-tidy (bugprone-*, performance-*, as errors) over
# src/ and apps/, using a compile database configured (not built) with clang in LINT_BUILD.
LINT_BUILD ?= build-lint
LINT_SECONDS ?= 1800
lint:
	@scripts/install-deps.sh lint
	@cmake -S . -B $(LINT_BUILD) -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Release \
	  -DCORRIDOR_BUILD_BENCHMARKS=OFF >/dev/null
	@timeout $(LINT_SECONDS) run-clang-tidy-14 -p $(LINT_BUILD) -clang-tidy-binary clang-tidy-14 \
	  -j $(JOBS) -quiet '$(CURDIR)/(src|apps)/.*\.cc$$'

# Issue 18 (docs/replanning.md): GPS lost a quarter into the flight on the suite and Delfshaven,
# flown blind, replanning, and as a contingency plan replanning; REPLAN_RUNS runs each (bounded:
# about 10 minutes on 2 cores at 300 runs). Table in results/replan/replan-check.md.
REPLAN_RUNS ?= 300
replan-check: build
	@timeout 3600 scripts/replan_check.py $(CORRIDOR) results/replan $(REPLAN_RUNS) $(SUITE) \
	  scenarios/delfshaven.yaml

# Chance constraint (issue 17, docs/risk.md): 2-sigma and --risk R plans flown RISK_RUNS times
# (and at least 100 / R times) per scenario of the suite and real city; results/risk/risk-check.md.
# Each plan and simulation has a timeout.
RISK_RUNS ?= 10000
risk-check: build
	@timeout 10800 scripts/risk_check.py $(CORRIDOR) results/risk $(RISK_RUNS) 300 600 $(SUITE) \
	  $(CITIES) -- 1e-2 3e-3 1e-3 --curve 1e-1 3e-2 5e-3 2e-3

clean:
	rm -rf $(BUILD)
