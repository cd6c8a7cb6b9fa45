#include "command_helpers.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <regex>

#include "graspbench/detector/dataset.hpp"

#ifdef GRASPBENCH_HAVE_TORCH
#include "graspbench/detector/dsgd_training.hpp"
#endif

namespace graspbench::cli {

std::map<std::string, std::string> parseParams(const std::vector<std::string>& key_values) {
  std::map<std::string, std::string> out;
  for (const std::string& kv : key_values) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("--param: expected key=value, got '" + kv + "'");
    out[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  return out;
}

std::pair<int, int> parseShard(const std::string& text) {
  std::smatch m;
  static const std::regex shard_re(R"((\d{1,9})/(\d{1,9}))");
  if (!std::regex_match(text, m, shard_re)) throw UsageError("--shard: expected i/n (e.g. 0/2), got '" + text + "'");
  return {std::stoi(m[1]), std::stoi(m[2])};
}

void printOutcome(const trials::RunResult& r, const std::string& detector, const std::string& scene_name,
                  bool clutter) {
  std::printf("%s on %s: %d of %d %s successful (%.1f%%, Wilson 95%% [%.1f%%, %.1f%%])\n", detector.c_str(),
              scene_name.c_str(), r.successes, r.attempts, clutter ? "grasp attempts" : "trials", 100 * r.success_rate,
              100 * r.wilson95.first, 100 * r.wilson95.second);
  if (clutter) std::printf("percent cleared: %.1f%% over %d rounds\n", r.percent_cleared, r.trials);
  std::printf("failure reasons:");
  bool any = false;
  for (const auto& [k, v] : r.reasons)
    if (v) std::printf(" %s %d", sim::toString(k).c_str(), v), any = true;
  std::printf("%s\n", any ? "" : " none");
}

void ensureWritableDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw UsageError(dir + ": cannot create output folder: " + ec.message());
  const auto probe = std::filesystem::path(dir) / ".graspbench_write_test";
  {
    std::ofstream out(probe);
    if (!out) throw UsageError(dir + ": output folder is not writable");
  }
  std::filesystem::remove(probe, ec);
}

Dataset loadSplit(const std::string& root, const std::string& split) {
  if (!std::filesystem::is_directory(root)) throw UsageError(root + ": --data: no such folder");
  Dataset all;
  try {
    all = readDataset(root);
  } catch (const std::runtime_error& e) {
    throw UsageError(root + ": --data: " + e.what());
  }
  try {
    return datasetSplit(all, split);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--split: ") + e.what());
  }
}

MetricOptions parseMetric(const std::string& name) {
  MetricOptions metric;
  if (name == "exact")
    metric.mode = IouMode::kExact;
  else if (name == "rasterised")
    metric.mode = IouMode::kRasterised;
  else
    throw UsageError("--metric: expected exact or rasterised, got '" + name + "'");
  return metric;
}

#ifdef GRASPBENCH_HAVE_TORCH
CameraIntrinsics loadDatasetCamera(const std::string& root) {
  std::string note;
  CameraIntrinsics intrinsics;
  try {
    intrinsics = readDatasetCamera(root, &note);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (!note.empty()) std::cerr << "note: " << note << "\n";
  return intrinsics;
}
#endif

}  // namespace graspbench::cli
