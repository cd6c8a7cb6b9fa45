#!/usr/bin/env bash
# `make bench`: every benchmark program, with the machine's core count printed first.
set -euo pipefail
BUILD=${1:-build}
echo "cores: $(nproc)"
for b in "$BUILD"/bench/*_bench; do
  [ -x "$b" ] || continue
  echo "== $(basename "$b")"
  "$b" --benchmark_min_time=0.5
done
