#pragma once
// The batch runner behind `graspbench trials` (docs/trials.md): N independent trials over worker threads,
// one JSON line per trial appended to DIR/trials.jsonl as it ends, resumable, then DIR/summary.json and
// DIR/report.html with a thumbnail per trial under DIR/thumbs/.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "graspbench/sim/scene.hpp"
#include "graspbench/trials/trial.hpp"

namespace graspbench::trials {

struct RunOptions {
  std::string detector = "analytic";                   ///< a DetectorRegistry name
  std::string model_path;                              ///< model file for learned detectors; empty for baselines
  std::map<std::string, std::string> detector_params;  ///< DetectorConfig::params
  int trials = 200;                                    ///< trial indices 0 .. trials-1 (> 0)
  /// Run only shard `shard_index` of `shard_count`: the indices of shardTrials(trials, shard_index, shard_count).
  /// 0/1 (the default) is the whole run. Outcomes do not depend on it; summary.json records it as `shard`.
  int shard_index = 0;
  int shard_count = 1;
  std::uint64_t seed = 1;  ///< run seed
  int jobs = 1;            ///< worker threads (> 0), each with its own detector and renderer
  std::string out_dir;     ///< created if missing
  /// Continue DIR/trials.jsonl: finished trial indices are kept, a truncated last line is dropped and redone.
  /// Without it an existing trials.jsonl is an error (nothing is overwritten).
  bool resume = false;
  /// Start afresh: delete an existing trials.jsonl and thumbs/ first (excludes `resume`).
  bool overwrite = false;
  /// Clutter rounds instead of single-object trials; unset = automatic (the scene places more than one object).
  std::optional<bool> clutter;
  TrialOptions trial;         ///< policy, thresholds, durations (TrialOptions::clutter is set from `clutter`)
  bool thumbnails = true;     ///< write DIR/thumbs/NNNN.jpg
  int thumbnail_width = 320;  ///< pixels
  /// Progress on this stream: a bar with ETA when `progress_tty`, else one plain line every ~5% of the trials.
  std::ostream* progress = nullptr;
  bool progress_tty = false;
};

/// Provenance written into every record.
struct Provenance {
  std::string scene_path, scene_name, scene_hash;  ///< Scene::contentHash()
  std::string detector, model_path, model_hash;    ///< model_hash: fileFnv1a64() of the file, "" without a model
  std::string
      git_commit;  ///< buildGitDescription(): the commit built from, "-dirty" appended when tracked files differed; "unknown" outside git
  std::string policy;
  bool clutter = false;
  double grasp_depth = 0, opening_margin = 0;  ///< RectToPoseOptions of the run, m
  bool reject_wide = false;
  bool round_top_depth = false;   ///< RectToPoseOptions::round_top_depth of the run
  double pad_side_clearance = 0;  ///< RectToPoseOptions::pad_side_clearance of the run, m (0 in records from before it)
  std::uint64_t seed = 0;
  /// The shake's settings when the run shook (`--shake`); unset for the paper's protocol, which records
  /// then carry no `shake` key at all (as before the shake existed).
  std::optional<sim::ShakeOptions> shake;
};

/// The record provenance keys that, with the record's `seed`, make records part of one run: --resume and
/// merge refuse records that differ in any of them (scene path, model path and git commit may differ). A key
/// missing from a record counts as null (`shake` is missing without a shake).
inline constexpr std::array<const char*, 7> kRunIdentityKeys = {"scene_hash", "detector", "model_hash", "policy",
                                                                "clutter",    "pose",     "shake"};

/// What the run ended with (the same figures as summary.json).
struct RunResult {
  int trials = 0;           ///< distinct trials in trials.jsonl (== RunOptions::trials after a full run)
  int ran = 0;              ///< trials run by this call (the rest were resumed)
  int successes = 0;        ///< successful trials (clutter: successful grasps)
  int attempts = 0;         ///< grasp attempts (== trials for single-object scenes)
  double success_rate = 0;  ///< successes / attempts
  std::pair<double, double> wilson95{0, 1};
  std::map<sim::FailureReason, int> reasons;  ///< count per failure reason (every reason but None, zeros included)
  double percent_cleared = 0;                 ///< clutter: objects removed / objects placed, %
  /// With a shake: attempts that passed the hold, and how many of them also survived the shake.
  std::optional<std::pair<int, int>> held_and_survived_shake;
  double wall_seconds = 0;  ///< this call
  std::string summary_path, report_path, records_path;
};

/// The trial indices of shard `index` of `count` over 0 .. trials-1: those with t mod count == index,
/// ascending (interleaved, so every shard draws from the whole run; the same rule as datagen's images). The
/// `count` shards partition 0 .. trials-1. Throws std::invalid_argument naming --shard unless
/// 0 <= index < count <= trials (an empty shard is more likely a mistake than a plan).
std::vector<int> shardTrials(int trials, int index, int count);

/// Runs the batch. Throws std::invalid_argument for bad options (naming the option and value) or a resumed
/// trials.jsonl that does not match this run (naming the file, line and key), std::runtime_error for I/O errors.
RunResult runTrials(const sim::Scene& scene, const RunOptions& options);

/// Registers the baselines and, when built with libtorch, `dsgd` and `torchscript`. Idempotent.
void registerAvailableDetectors();

/// The record of one trial as one line of JSON (no newline).
std::string recordLine(const TrialResult& result, const Provenance& provenance);

/// Reads DIR/trials.jsonl-style records, one JSON object per line. A last line that does not parse (a run
/// killed mid-write) is dropped and its byte offset returned in `valid_bytes` (the length of the valid
/// prefix); any other bad line throws std::invalid_argument naming the file and line.
std::vector<std::string> readRecordLines(const std::string& path, std::uintmax_t* valid_bytes = nullptr);

}  // namespace graspbench::trials
