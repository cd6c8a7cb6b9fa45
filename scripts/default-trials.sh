#!/usr/bin/env bash
# `make trials`: the default benchmark — 200 trials of the default scene with the best detector available
# (DSGD with the shipped model when there is one, the analytic baseline otherwise) — and its summary.
set -euo pipefail
BUILD=${1:-build}
BIN="$BUILD/graspbench"
OUT=${GRASPBENCH_OUT:-out/default}
JOBS=${JOBS:-$(nproc)}
MODEL=assets/models/dsgd-cpu-small.dsgd
if [ -f "$MODEL" ] && "$BIN" model info "$MODEL" >/dev/null 2>&1; then
  DETECTOR=(--detector dsgd --model "$MODEL")
else
  # A build without libtorch (or without the shipped model) falls back to the non-learned baseline.
  DETECTOR=(--detector analytic)
fi
"$BIN" trials --scene scenes/default.yaml "${DETECTOR[@]}" --trials 200 --seed 1 --jobs "$JOBS" --out "$OUT" --overwrite
echo "summary: $OUT/summary.json, report: $OUT/report.html"
cat "$OUT/summary.json"
