# The two set-up commands of the README: `make demo` and `make test`.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
CORRIDOR := $(BUILD)/apps/corridor/corridor

.PHONY: all deps configure build demo test clean

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

SUITE := scenarios/wall.yaml scenarios/gap.yaml scenarios/canyon.yaml scenarios/field.yaml \
	scenarios/downtown.yaml

# The paper's experiment (section VI) on the suite: plans, tables and figures in results/.
demo: build
	$(CORRIDOR) check scenarios/canyon.yaml
	$(CORRIDOR) bench $(SUITE) --modes TEST1,TEST2,TEST3,TEST4 --execution-model paper,joint \
	  --jobs $(JOBS) --report -o results
	@echo "report: results/report.md"

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD)
