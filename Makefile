# Quick start: `make run` (the main job) and `make test` (the test suite).
# Both install missing Debian packages, configure and build first.
BUILD ?= build
JOBS ?= $(shell nproc)
GRASPSCORE_ARGS ?=
# Warnings as errors (CI sets GRASPSCORE_WERROR=ON in the environment).
GRASPSCORE_WERROR ?= OFF

.PHONY: setup build run test bench clean
setup:
	@bash scripts/setup.sh
build: setup
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRASPSCORE_WERROR=$(GRASPSCORE_WERROR) > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)
	@cmake --build $(BUILD) -j $(JOBS)
run: build
	$(BUILD)/cli/graspscore run $(GRASPSCORE_ARGS)
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
bench: build
	$(BUILD)/experiments/bench_analyzer
clean:
	rm -rf $(BUILD) $(BUILD).configure.log
