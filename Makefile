# Thin wrapper over CMake. `make trials` and `make test` do all set-up on a fresh Debian 12 machine.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
# libgomp spins idle threads by default; with libtorch and parallel trial jobs on few cores that starves the
# other threads (a DSGD frame took seconds instead of ~50 ms). It is read when libgomp loads, so it is set here.
export OMP_WAIT_POLICY ?= PASSIVE

# make fuzz: seconds per fuzz target; FUZZ_TARGETS: a subset (default all). docs/hardening.md.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?=

.PHONY: deps configure build trials test test-sanitize fuzz bench clean

deps:
	@bash scripts/install-deps.sh

# The compiler cache (scripts/ccache-env.sh): objects live outside the clone and a fresh clone reuses them.
export CCACHE_BASEDIR ?= $(CURDIR)

configure: deps
	@CMAKE_FLAGS="$(CMAKE_FLAGS)" bash scripts/configure.sh $(BUILD)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Only the program: the default benchmark needs none of the tests or benchmarks.
trials: configure
	@cmake --build $(BUILD) -j $(JOBS) --target graspbench
	@bash scripts/default-trials.sh $(BUILD)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The ctest suite built with AddressSanitizer + UndefinedBehaviorSanitizer in build-sanitize/ (docs/hardening.md).
test-sanitize: deps
	@JOBS=$(JOBS) bash scripts/test-sanitize.sh build-sanitize

# libFuzzer targets of every parser, built with clang in build-fuzz/, FUZZ_SECONDS each (docs/hardening.md).
fuzz: deps
	@JOBS=$(JOBS) FUZZ_SECONDS=$(FUZZ_SECONDS) bash scripts/fuzz.sh $(FUZZ_TARGETS)

bench: build
	@bash scripts/bench.sh $(BUILD)

clean:
	@rm -rf $(BUILD) build-sanitize build-fuzz
