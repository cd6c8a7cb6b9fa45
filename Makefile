# Thin wrapper over CMake. `make trials` and `make test` do all set-up on a fresh Debian 12 machine.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
# libgomp spins idle threads by default; with libtorch and parallel trial jobs on few cores that starves the
# other threads (a DSGD frame took seconds instead of ~50 ms). It is read when libgomp loads, so it is set here.
export OMP_WAIT_POLICY ?= PASSIVE

.PHONY: deps configure build trials test bench clean

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

trials: build
	@bash scripts/default-trials.sh $(BUILD)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	@bash scripts/bench.sh $(BUILD)

clean:
	@rm -rf $(BUILD)
