#!/usr/bin/env bash
# `make trials`: the default benchmark — 200 trials of the default scene with the best detector available
# (DSGD with the shipped model when there is one, the analytic baseline otherwise) — and its summary.
set -euo pipefail
BUILD=${1:-build}
BIN="$BUILD/graspbench"
OUT=${GRASPBENCH_OUT:-out/default}
JOBS=${JOBS:-$(nproc)}
MODEL=$(ls assets/models/*.dsgd 2>/dev/null | head -n 1 || true)
if [ -n "$MODEL" ] && "$BIN" trials --help 2>/dev/null | grep -q -- "--model"; then
  DETECTOR=(--detector dsgd --model "$MODEL")
else
  DETECTOR=(--detector analytic)
fi
if "$BIN" trials --help >/dev/null 2>&1; then
  "$BIN" trials --scene scenes/default.yaml "${DETECTOR[@]}" --trials 200 --seed 1 --jobs "$JOBS" --out "$OUT" --overwrite
  echo "summary: $OUT/summary.json, report: $OUT/report.html"
  cat "$OUT/summary.json"
else
  # Before the trial runner existed this ran the scripted ground-truth pick.
  "$BIN" pick --scene scenes/train_single.yaml --seed 1 --count 40
fi
