#include "cli_common.hpp"

#include <fstream>
#include <iostream>

#include "graspbench/detector/dataset.hpp"

#ifdef GRASPBENCH_HAVE_TORCH
#include "graspbench/detector/dsgd_training.hpp"
#endif

namespace graspbench::cli {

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
  if (split == "all") return all;
  const auto file = std::filesystem::path(root) / "splits.json";
  if (!std::filesystem::exists(file)) throw UsageError(file.string() + ": not found (needed for --split " + split + "; --split all uses every image)");
  Splits s;
  try {
    s = readSplits(file);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  auto it = s.ids.find(split);
  if (it == s.ids.end()) {
    std::string known;
    for (const auto& [name, ids] : s.ids) known += (known.empty() ? "" : ", ") + name;
    throw UsageError(file.string() + ": --split: '" + split + "' not found (known: " + known + ", or all)");
  }
  try {
    return all.subset(it->second);
  } catch (const std::invalid_argument& e) {
    throw UsageError(file.string() + ": split '" + split + "': " + e.what());
  }
}

MetricOptions parseMetric(const std::string& name) {
  MetricOptions metric;
  if (name == "exact") metric.mode = IouMode::kExact;
  else if (name == "rasterised") metric.mode = IouMode::kRasterised;
  else throw UsageError("--metric: expected exact or rasterised, got '" + name + "'");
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
