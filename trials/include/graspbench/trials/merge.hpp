#pragma once
// `graspbench merge` (docs/scaling.md): the shards of one run (`graspbench trials --shard i/n`, each in its own
// folder) combined into one DIR/trials.jsonl, summary.json and report.html, as if the run had been made in one
// piece. A trial's record depends only on the run seed and its index, so the merged records are those of an
// unsharded run apart from timings.

#include <optional>
#include <string>
#include <vector>

#include "graspbench/trials/runner.hpp"

namespace graspbench::trials {

struct MergeOptions {
  /// Folders of `graspbench trials` runs, each with trials.jsonl; their summary.json is read when present (the
  /// shard, the run's trial count, the wall time). A shard killed before its summary still merges by its records.
  std::vector<std::string> shard_dirs;
  std::string out_dir;  ///< created if missing; must not be one of `shard_dirs`
  /// The run's trial count N (indices 0 .. N-1 are expected); unset = `shard.run_trials` of the shards'
  /// summary.json files, which must agree.
  std::optional<int> trials;
  /// Merge although some of 0 .. N-1 are in no shard; summary.json then lists them in `merge.missing`.
  /// Overlapping shards (an index in two records) are refused either way.
  bool allow_partial = false;
  bool overwrite = false;  ///< replace an earlier merge's trials.jsonl and thumbs/ in `out_dir`
  bool thumbnails = true;  ///< copy the shards' thumbs/NNNN.jpg into out_dir/thumbs/ for the report
};

struct MergeResult {
  RunResult run;                         ///< the merged run's figures (run.ran = 0; wall_seconds: the longest shard's)
  int run_trials = 0;                    ///< N
  std::vector<int> missing;              ///< indices of 0 .. N-1 in no shard (empty unless allow_partial)
  std::vector<std::string> git_commits;  ///< distinct commits of the records; more than one deserves a look
};

/// Merges the shards. Throws std::invalid_argument naming the folder, file, line and key for bad input: a
/// folder without trials.jsonl, records of different runs (scene hash, detector, model hash, policy, clutter
/// mode, pose options or seed differ: both values and both places are named), a trial index in two records, an
/// index outside 0 .. N-1, summaries that disagree on N, missing indices without `allow_partial`, an existing
/// merged trials.jsonl without `overwrite`. std::runtime_error for I/O errors.
MergeResult mergeRuns(const MergeOptions& options);

/// "0-3, 7, 9-10": ascending indices as ranges (for messages and summaries).
std::string formatIndexRanges(const std::vector<int>& sorted_indices);

}  // namespace graspbench::trials
