#!/usr/bin/env bash
# The recipe of the DSGD model graspbench ships (assets/models/dsgd-cpu-small.dsgd): physics-labelled data from
# the training objects (plus a test split from the held-out objects), training with the paper's schedule,
# selection thresholds calibrated on images of the val objects (trained on by no network, absent from test),
# evaluation on the held-out split. docs/results/2026-12-21-shipped-model-695460a4.md records the wall times measured on a 2-core machine.
#   scripts/train-shipped-model.sh [BUILD] [WORK]    (WORK: where the dataset and checkpoints go)
# CLUTTER=1 makes the training images 800 of single objects, 100 packed and 100 piled instead of 900 single ones:
# the clutter experiment of docs/training.md, whose model is not the shipped one. CLEAN=1 makes them 450 noisy and
# 450 with perfect depth (scenes/train_single_clean.yaml): the clean-depth experiment there, not shipped either.
# RGN_CONFIDENCE=grasp trains rho_r on whether each region's grasp is right (train --rgn-confidence), another
# experiment of docs/training.md; the default, region, is the paper's and the shipped model's.
set -euo pipefail
BUILD=${1:-build}
WORK=${2:-out/shipped-model}
BIN="$BUILD/graspbench"
EPOCHS=${EPOCHS:-30}
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
mkdir -p "$WORK"
start=$SECONDS
if [ ! -f "$WORK/data/datagen.json" ]; then
  train=(--scene scenes/train_single.yaml --images 900)
  if [ "${CLUTTER:-0}" = 1 ]; then
    train=(--scene scenes/train_single.yaml scenes/train_packed.yaml scenes/train_pile.yaml --images 800 100 100)
  elif [ "${CLEAN:-0}" = 1 ]; then
    train=(--scene scenes/train_single.yaml scenes/train_single_clean.yaml --images 450 450)
  fi
  "$BIN" datagen "${train[@]}" --test-scene scenes/default.yaml --test-images 100 \
      --seed 1 --grasps-per-object 12 --test-grasps-per-object 32 --jobs "$(nproc)" --out "$WORK/data"
fi
echo "datagen: $((SECONDS - start)) s"
t=$SECONDS
resume=()
[ -f "$WORK/dsgd-cpu-small.dsgd.ckpt/state.json" ] && resume=(--resume)
"$BIN" train --data "$WORK/data" --config cpu-small --pgn-orientation vector --epochs "$EPOCHS" --batch 8 --seed 0 --threads "$(nproc)" \
    --crop-fraction 0.6667 --rgn-confidence "${RGN_CONFIDENCE:-region}" --out "$WORK/dsgd-cpu-small.dsgd" "${resume[@]}"
echo "train: $((SECONDS - t)) s"
t=$SECONDS
if [ ! -f "$WORK/calibration/datagen.json" ]; then
  "$BIN" datagen --scene scenes/val_single.yaml --images 300 --val-fraction 1 --seed 1 --grasps-per-object 32 \
      --jobs "$(nproc)" --out "$WORK/calibration"
fi
"$BIN" model calibrate --model "$WORK/dsgd-cpu-small.dsgd" --data "$WORK/calibration" --split val --threads "$(nproc)" \
    --out "$WORK/dsgd-cpu-small.dsgd"
echo "calibration: $((SECONDS - t)) s"
"$BIN" eval --model "$WORK/dsgd-cpu-small.dsgd" --data "$WORK/data" --split test --threads 1 --out "$WORK/eval-test.json"
echo "recipe: $((SECONDS - start)) s in all"
echo "copy $WORK/dsgd-cpu-small.dsgd to assets/models/ to ship it"
