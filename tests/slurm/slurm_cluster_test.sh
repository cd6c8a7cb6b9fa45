#!/usr/bin/env bash
# ctest `slurm.cluster`: a sharded run through a real single-node Slurm cluster merges to the unsharded run.
#   tests/slurm/slurm_cluster_test.sh SOURCE_DIR BUILD_DIR [REFERENCE_DIR]
# Starts munged, slurmctld and slurmd in a temporary folder (scripts/slurm/local-cluster.sh), submits 40 trials
# of scenes/default.yaml with the analytic detector (seed 1) as a 4-task array with its merge job
# (scripts/slurm/submit-trials.sh), waits, and compares the merged records, minus wall times, with the
# unsharded run in REFERENCE_DIR (the regression gate's run: the same 40 trials) or, without it, one made here.
# Every daemon it started is stopped by pid on exit. Exit 77 (ctest: skipped) with the reason when Slurm
# cannot start here (not root, packages missing); 1 when a daemon fails to start or anything after it fails.
set -euo pipefail

[ $# -ge 2 ] || { echo "usage: slurm_cluster_test.sh SOURCE_DIR BUILD_DIR [REFERENCE_DIR]" >&2; exit 2; }
src=$(realpath "$1")
build=$(realpath "$2")
ref=${3:-}
skip() { echo "SKIPPED: $*"; exit 77; }
fail() { echo "FAILED: $*" >&2; exit 1; }
command -v jq >/dev/null || skip "jq not installed (scripts/install-deps.sh installs it)"
[ -x "$build/graspbench" ] || fail "$build/graspbench: not built"

now() { date +%s%N; }
since() { local ms=$((($(now) - $1) / 1000000)); echo "$((ms / 1000)).$((ms % 1000 / 100))"; }  # seconds, 0.1 s
start=$(now)
work=$(mktemp -d /tmp/gb-slurm.XXXXXX)
chmod 755 "$work"  # the munge user must be able to enter it
cleanup() {
  bash "$src/scripts/slurm/local-cluster.sh" stop "$work/cluster" || true
  if [ -n "${GRASPBENCH_SLURM_TEST_KEEP:-}" ]; then echo "kept $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT

set +e
up=$(bash "$src/scripts/slurm/local-cluster.sh" start "$work/cluster" 2>&1)
rc=$?
set -e
[ $rc -ne 3 ] || skip "$up"
[ $rc -eq 0 ] || fail "local-cluster.sh start exited $rc: $up"
export SLURM_CONF="$work/cluster/slurm.conf"
echo "cluster up in $(since "$start") s: $(sinfo -h -o '%P %D node(s) %c CPUs %T')"

n_trials=40 n_shards=4
run="$work/run"
submitted=$(now)
ids=$(GRASPBENCH="$build/graspbench" bash "$src/scripts/slurm/submit-trials.sh" "$src/scenes/default.yaml" analytic \
  $n_trials $n_shards "$run" --seed 1 --no-thumbnails)
eval "$ids"  # trials_job=..., merge_job=...
echo "submitted array job $trials_job and merge job $merge_job"
for _ in $(seq 1200); do
  [ -n "$(squeue -h -j "$trials_job,$merge_job" 2>/dev/null || true)" ] || break
  sleep 0.5
done
[ -z "$(squeue -h -j "$trials_job,$merge_job" 2>/dev/null || true)" ] || fail "jobs still queued after 600 s: $(squeue -j "$trials_job,$merge_job")"
slurm_wall=$(since "$submitted")

show_logs() { for f in "$run"/logs/*; do echo "== $f"; tail -n 20 "$f"; done >&2; }
for ((i = 0; i < n_shards; i++)); do
  s="$run/shard-$i-of-$n_shards/summary.json"
  [ -f "$s" ] || { show_logs; fail "shard $i/$n_shards wrote no summary.json"; }
  [ "$(jq '.trials' "$s")" -eq $((n_trials / n_shards)) ] || { show_logs; fail "$s: expected $((n_trials / n_shards)) trials, got $(jq .trials "$s")"; }
done
merged="$run/merged"
[ -f "$merged/summary.json" ] || { show_logs; fail "the merge job wrote no $merged/summary.json"; }

if [ -z "$ref" ] || [ ! -f "$ref/trials.jsonl" ] || [ "$(jq -s length "$ref/trials.jsonl")" -ne $n_trials ]; then
  ref="$work/whole"
  echo "making the unsharded reference run in $ref"
  "$build/graspbench" trials --scene "$src/scenes/default.yaml" --detector analytic --trials $n_trials --seed 1 --jobs 2 \
    --no-thumbnails --out "$ref" > "$work/whole.log" 2>&1 || { tail -n 20 "$work/whole.log" >&2; fail "the unsharded run failed"; }
fi
# Records by trial without what depends on the machine and the moment: wall times, the scene's path (its hash
# stays) and the commit (read from the source tree when a run starts: "-dirty" once a file is edited meanwhile).
norm() {
  jq -s -c 'sort_by(.trial)[] | del(.wall_seconds, .times.reset, .times.render, .times.detect, .times.execute,
                                     .provenance.scene, .provenance.git_commit)' "$1"
}
if ! diff <(norm "$ref/trials.jsonl") <(norm "$merged/trials.jsonl") > "$work/diff.txt"; then
  head -c 4000 "$work/diff.txt" >&2
  fail "merged records differ from the unsharded run's in $ref"
fi
[ "$(norm "$merged/trials.jsonl" | wc -l)" -eq $n_trials ] || fail "merged: expected $n_trials records"
for key in trials successes reasons per_object; do
  [ "$(jq -c ".$key" "$ref/summary.json")" = "$(jq -c ".$key" "$merged/summary.json")" ] || fail "summary.$key differs"
done
echo "merged $n_trials trials from $n_shards shards: $(jq -r '"\(.successes)/\(.trials) successes, longest shard \(.wall_seconds | . * 10 | round / 10) s"' "$merged/summary.json")"
echo "Slurm array + merge: $slurm_wall s from submission; test total $(since "$start") s"
echo "PASS: records equal the unsharded run's ($ref)"
