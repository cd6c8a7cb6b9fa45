#!/usr/bin/env bash
# One shard of a datagen run per array task (docs/scaling.md, docs/datasets.md):
#   sbatch --array=0-3 [--cpus-per-task C] scripts/slurm/datagen.sbatch OUT DATAGEN_OPTION...
# Task i of n runs `graspbench datagen DATAGEN_OPTION... --shard i/n --jobs C --out OUT` into OUT/shard-i-of-n/.
# A shard with its shard.json is finished and skipped, so re-submitting the array makes only the others; an
# unfinished one (killed: no shard.json yet) is made again from its start, since datagen has no per-image resume.
# DATAGEN_OPTION...: everything but --out, --shard, --jobs and --overwrite (--scene, --images, --seed, ...).
# Environment: GRASPBENCH, the program (default: graspbench on PATH); GRASPBENCH_SHARD_COUNT, n when the
# array submitted is not the whole run; default SLURM_ARRAY_TASK_COUNT.
#SBATCH --job-name=graspbench-datagen
#SBATCH --cpus-per-task=1
set -euo pipefail
# libgomp's spinning idle threads starve the other tasks on a node (libtorch detectors); see the Makefile.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}

if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "datagen.sbatch: not an array task; submit with sbatch --array=0-<n-1>" >&2
  exit 2
fi
if [ $# -lt 1 ]; then
  echo "datagen.sbatch: usage: datagen.sbatch OUT DATAGEN_OPTION..." >&2
  exit 2
fi
out=$1
shift
i=$SLURM_ARRAY_TASK_ID
n=${GRASPBENCH_SHARD_COUNT:-$SLURM_ARRAY_TASK_COUNT}
dir="$out/shard-$i-of-$n"
if [ -f "$dir/shard.json" ]; then
  echo "datagen.sbatch: shard $i/$n is already made ($dir/shard.json)" >&2
  exit 0
fi
overwrite=()
if [ -d "$dir" ]; then overwrite=(--overwrite); fi
echo "datagen.sbatch: job ${SLURM_ARRAY_JOB_ID:-?}_$i on $(hostname): shard $i/$n into $dir ${overwrite[*]}" >&2
exec "${GRASPBENCH:-graspbench}" datagen "$@" --shard "$i/$n" --jobs "${SLURM_CPUS_PER_TASK:-1}" --out "$out" "${overwrite[@]}"
