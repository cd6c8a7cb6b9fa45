#!/usr/bin/env bash
# Submits a sharded trials run and its merge to Slurm, prints the job ids (docs/scaling.md):
#   scripts/slurm/submit-trials.sh SCENE DETECTOR N_TRIALS N_SHARDS OUT [TRIALS_OPTION...]
# An array of N_SHARDS tasks (scripts/slurm/trials.sbatch) writes OUT/shard-i-of-N_SHARDS/, then a job that
# starts only when every task succeeded (--dependency=afterok) merges them into OUT/merged/. Logs go to OUT/logs/.
# Running the same command again resumes every shard and merges again.
# TRIALS_OPTION...: more `graspbench trials` options (--seed, --model, --no-thumbnails, ...).
# Environment: GRASPBENCH (default: build/graspbench of this checkout), CPUS_PER_TASK (default 1; also each
# shard's --jobs); any SBATCH_* variable sbatch reads (SBATCH_PARTITION, SBATCH_TIMELIMIT, SBATCH_ACCOUNT, ...).
# Prints `trials_job=ID` and `merge_job=ID` on stdout.
set -euo pipefail

if [ $# -lt 5 ]; then
  echo "usage: submit-trials.sh SCENE DETECTOR N_TRIALS N_SHARDS OUT [TRIALS_OPTION...]" >&2
  exit 2
fi
scene=$1 detector=$2 trials=$3 shards=$4 out=$5
shift 5
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
for v in "$trials" "$shards"; do
  if ! [[ "$v" =~ ^[1-9][0-9]*$ ]]; then echo "submit-trials.sh: N_TRIALS and N_SHARDS: expected positive integers, got '$v'" >&2; exit 2; fi
done
if [ "$shards" -gt "$trials" ]; then echo "submit-trials.sh: N_SHARDS ($shards) exceeds N_TRIALS ($trials)" >&2; exit 2; fi
if [ ! -f "$scene" ]; then echo "submit-trials.sh: $scene: scene file not found" >&2; exit 2; fi
# Absolute paths: the jobs may start in another folder, on another node of the shared file system.
scene=$(realpath "$scene")
mkdir -p "$out/logs"
out=$(realpath "$out")
GRASPBENCH=$(realpath -m "${GRASPBENCH:-$here/../../build/graspbench}")
export GRASPBENCH
if [ ! -x "$GRASPBENCH" ]; then echo "submit-trials.sh: $GRASPBENCH: not an executable (build it, or set GRASPBENCH)" >&2; exit 2; fi
export GRASPBENCH_SHARD_COUNT=$shards
cpus=${CPUS_PER_TASK:-1}

array=$(sbatch --parsable --array="0-$((shards - 1))" --cpus-per-task="$cpus" --output="$out/logs/trials-%A_%a.out" \
  "$here/trials.sbatch" "$out" --scene "$scene" --detector "$detector" --trials "$trials" "$@")
array=${array%%;*}  # "ID;cluster" on multi-cluster set-ups
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes --output="$out/logs/merge-%j.out" \
  "$here/merge.sbatch" trials "$out" "$shards")
merge=${merge%%;*}
echo "trials_job=$array"
echo "merge_job=$merge"
echo "submit-trials.sh: $shards shards of $trials trials -> $out/shard-*-of-$shards; merged into $out/merged when all succeed" >&2
