# Penumbra: the two commands of the README, and a few helpers.
#   make demo   install dependencies, build Release, run the main job on a shipped scene
#   make test   install dependencies, build, run every test through ctest (make test-fast: label fast only)
#   make asan   the same tests under AddressSanitizer + UndefinedBehaviorSanitizer
#   make bench  build and run the benchmarks
#   make stress the discontinuity mesh and DM/BP solver on 1000 seeded degenerate scenes (STRESS_COUNT=N)
JOBS ?= $(shell nproc)
BUILD := build/release
PENUMBRA := $(BUILD)/src/cli/penumbra

.PHONY: all deps build demo test test-fast asan bench stress clean

all: build

deps:
	@scripts/install-deps.sh

build: deps
	@cmake --preset release >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(PENUMBRA) render scenes/cornell_box/cornell_box.json --direct --out out/demo/cornell_direct
	$(PENUMBRA) solve scenes/desk_chair/desk_chair.json --mesh quadtree --visibility rays --out out/demo/desk_chair
	$(PENUMBRA) study scenes/desk_chair/desk_chair.json --reference-gather 2 --reference-gather-bounces 2 --truth-max-spp 128 --out out/demo/study
	@echo "demo: out/demo/cornell_direct/image.png (direct light), out/demo/desk_chair/image.png and mesh.png (QT/RT solution)"
	@echo "demo: the study's report is out/demo/study/report.html (tables: out/demo/study/table.md)"

test: build
	@scripts/install-npm-tools.sh
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

test-fast: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) -L fast

asan: deps
	@cmake --preset asan >/dev/null
	@cmake --build build/asan -j $(JOBS)
	UBSAN_OPTIONS=suppressions=$(CURDIR)/tests/ubsan.supp:print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
	  ctest --test-dir build/asan --output-on-failure -j $(JOBS)

bench: build
	@for b in $(BUILD)/bench/*_bench; do echo "== $$b"; $$b --benchmark_repetitions=3 --benchmark_report_aggregates_only=true; done

STRESS_COUNT ?= 1000
stress: build
	scripts/stress/run.py --penumbra $(PENUMBRA) --count $(STRESS_COUNT) --jobs $(JOBS) --commands dm,dm_split,solve --out out/stress

clean:
	rm -rf build out
