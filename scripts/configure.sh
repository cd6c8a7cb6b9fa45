#!/usr/bin/env bash
# `make configure`: the Release build's CMake configuration in BUILD (default build/), with the compiler cache
# of scripts/ccache-env.sh. Extra CMake flags: CMAKE_FLAGS. The log goes to BUILD.configure.log.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
source scripts/ccache-env.sh
# shellcheck disable=SC2086  # CMAKE_FLAGS is a list of flags
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release "${GRASPBENCH_CMAKE_LAUNCHER[@]}" ${CMAKE_FLAGS:-} \
  > "$BUILD.configure.log" 2>&1 || { cat "$BUILD.configure.log"; exit 1; }
