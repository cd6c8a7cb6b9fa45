#pragma once
// Helpers shared by the subcommands: turning input problems into usage errors (exit code 2).

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "graspbench/detector/dataset.hpp"
#include "graspbench/detector/metric.hpp"
#include "graspbench/sim/scene.hpp"
#include "graspbench/trials/runner.hpp"

namespace graspbench::cli {

/// Loads a scene; every problem in it becomes one UsageError listing them all.
inline sim::Scene loadSceneOrThrow(const std::string& path) {
  if (!std::filesystem::exists(path)) throw UsageError(path + ": scene file not found");
  try {
    return sim::Scene::load(path);
  } catch (const sim::InputError& e) {
    throw UsageError(std::string("invalid scene:\n") + e.what());
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

/// `--param key=value` arguments as a detector's params map; an argument without a key and '=' is a UsageError.
std::map<std::string, std::string> parseParams(const std::vector<std::string>& key_values);

/// `--shard i/n` as (i, n); anything but two unsigned integers with a slash is a UsageError. The range
/// (0 <= i < n) is checked by the command that uses it.
std::pair<int, int> parseShard(const std::string& text);

/// The lines `trials` and `merge` end with: successes with the Wilson interval, percent cleared (clutter),
/// failure reasons.
void printOutcome(const trials::RunResult& r, const std::string& detector, const std::string& scene_name, bool clutter);

/// Creates `dir` (and parents) and checks that a file can be written into it.
void ensureWritableDirectory(const std::string& dir);

/// The dataset at `root` restricted to `split` of its splits.json; "all" = every image (the only choice
/// without splits.json). Every problem becomes a UsageError naming --data or --split and the file.
Dataset loadSplit(const std::string& root, const std::string& split);

/// `--metric`: "exact" or "rasterised" (docs/training.md); anything else is a UsageError.
MetricOptions parseMetric(const std::string& name);

#ifdef GRASPBENCH_HAVE_TORCH
/// The intrinsics in the dataset's camera.json (readDatasetCamera). A note about a missing file goes to stderr;
/// a malformed file becomes a UsageError.
CameraIntrinsics loadDatasetCamera(const std::string& root);
#endif

}  // namespace graspbench::cli
