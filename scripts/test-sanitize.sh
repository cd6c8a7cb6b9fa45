#!/usr/bin/env bash
# `make test-sanitize`: builds every target with AddressSanitizer and UndefinedBehaviorSanitizer (gcc, -O1 with
# debug info) into build-sanitize/ and runs the whole ctest suite there.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build-sanitize}"
JOBS="${JOBS:-$(nproc)}"
source scripts/sanitizer-env.sh
source scripts/ccache-env.sh

cmake -S . -B "$BUILD" "${GRASPBENCH_CMAKE_LAUNCHER[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" \
      -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" \
      -DGRASPBENCH_SANITIZE=ON -DGRASPBENCH_BUILD_BENCH=OFF > "$BUILD.configure.log" 2>&1 \
  || { cat "$BUILD.configure.log"; exit 1; }
cmake --build "$BUILD" -j "$JOBS"
# SANITIZE_EXCLUDE: a ctest -E regular expression of tests to leave out. None by default: the whole suite, the
# 40-trial regression gates and DSGD training included, fits (docs/hardening.md has the times).
EXCLUDE="${SANITIZE_EXCLUDE:-}"
cd "$BUILD"
if [ -n "$EXCLUDE" ]; then
  ctest --output-on-failure -j "$JOBS" -E "$EXCLUDE"
else
  ctest --output-on-failure -j "$JOBS"
fi
