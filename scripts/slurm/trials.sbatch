#!/usr/bin/env bash
# One shard of a trials run per array task (docs/scaling.md):
#   sbatch --array=0-3 [--cpus-per-task C] scripts/slurm/trials.sbatch OUT TRIALS_OPTION...
# Task i of n runs `graspbench trials TRIALS_OPTION... --shard i/n --jobs C --out OUT/shard-i-of-n`, with
# --resume when that folder already holds records, so re-submitting the array continues every shard.
# TRIALS_OPTION...: everything but --out, --shard, --jobs, --resume and --overwrite (--scene, --detector,
# --trials, --seed, ...). The same options must be given to every submission of one OUT.
# Environment: GRASPBENCH, the program (default: graspbench on PATH); GRASPBENCH_SHARD_COUNT, n when the
# array submitted is not the whole run (re-submitting only some tasks); default SLURM_ARRAY_TASK_COUNT.
#SBATCH --job-name=graspbench-trials
#SBATCH --cpus-per-task=1
set -euo pipefail
# libgomp's spinning idle threads starve the other tasks on a node (libtorch detectors); see the Makefile.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}

if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "trials.sbatch: not an array task; submit with sbatch --array=0-<n-1>" >&2
  exit 2
fi
if [ $# -lt 1 ]; then
  echo "trials.sbatch: usage: trials.sbatch OUT TRIALS_OPTION..." >&2
  exit 2
fi
out=$1
shift
i=$SLURM_ARRAY_TASK_ID
n=${GRASPBENCH_SHARD_COUNT:-$SLURM_ARRAY_TASK_COUNT}
dir="$out/shard-$i-of-$n"
resume=()
if [ -f "$dir/trials.jsonl" ]; then resume=(--resume); fi
echo "trials.sbatch: job ${SLURM_ARRAY_JOB_ID:-?}_$i on $(hostname): shard $i/$n into $dir ${resume[*]}" >&2
exec "${GRASPBENCH:-graspbench}" trials "$@" --shard "$i/$n" --jobs "${SLURM_CPUS_PER_TASK:-1}" --out "$dir" "${resume[@]}"
