#!/usr/bin/env bash
# The job that joins the shards once the array has succeeded (docs/scaling.md):
#   sbatch --dependency=afterok:ARRAY_JOB scripts/slurm/merge.sbatch trials OUT N_SHARDS [MERGE_OPTION...]
#     -> graspbench merge --overwrite --out OUT/merged OUT/shard-0-of-N ... OUT/shard-(N-1)-of-N
#   sbatch --dependency=afterok:ARRAY_JOB scripts/slurm/merge.sbatch datagen OUT
#     -> graspbench merge --datagen OUT (the dataset's root files)
# Environment: GRASPBENCH, the program (default: graspbench on PATH).
#SBATCH --job-name=graspbench-merge
#SBATCH --cpus-per-task=1
set -euo pipefail

usage() {
  echo "merge.sbatch: usage: merge.sbatch trials OUT N_SHARDS [MERGE_OPTION...] | merge.sbatch datagen OUT" >&2
  exit 2
}
[ $# -ge 2 ] || usage
kind=$1
out=$2
shift 2
case "$kind" in
  trials)
    [ $# -ge 1 ] || usage
    n=$1
    shift
    dirs=()
    for ((i = 0; i < n; i++)); do dirs+=("$out/shard-$i-of-$n"); done
    exec "${GRASPBENCH:-graspbench}" merge --overwrite "$@" --out "$out/merged" "${dirs[@]}"
    ;;
  datagen)
    exec "${GRASPBENCH:-graspbench}" merge --datagen "$out"
    ;;
  *) usage ;;
esac
