// graspbench model create|info|calibrate: DSGD model files without writing code.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "command_helpers.hpp"

#ifdef GRASPBENCH_HAVE_TORCH
#include "graspbench/common/atomic_file.hpp"
#include "graspbench/detector/dsgd.hpp"
#include "graspbench/detector/dsgd_training.hpp"
#endif

namespace graspbench::cli {

#ifdef GRASPBENCH_HAVE_TORCH
namespace {

/// The flags of `model create`, `model info` and `model calibrate`.
struct ModelArgs {
  std::string config = "cpu-small", out, file, data, split = "val", metric = "exact";
  unsigned long long seed = 0;
  int threads = 0;
  double significance = 0.05;
};

void addCreateCommand(CLI::App& model, const std::shared_ptr<ModelArgs>& args) {
  std::string names;
  for (const auto& n : DsgdConfig::names()) names += (names.empty() ? "" : ", ") + n;
  auto* create = model.add_subcommand("create", "Write a freshly initialised (untrained) model file");
  create->add_option("--config", args->config, "Configuration: " + names)->capture_default_str();
  create->add_option("--seed", args->seed, "Initialisation seed")->capture_default_str();
  create->add_option("--out", args->out, "Model file to write")->required();
  create->callback([args] {
    DsgdConfig config;
    try {
      config = DsgdConfig::named(args->config);
    } catch (const std::exception& e) {
      throw UsageError(e.what());
    }
    const DsgdModel m = DsgdModel::create(config, args->seed);
    try {
      m.save(args->out);
    } catch (const std::exception& e) {
      throw UsageError(e.what());
    }
    std::cout << "wrote " << args->out << ": configuration " << args->config << ", " << m.parameterCount()
              << " parameters\n";
  });
}

void addInfoCommand(CLI::App& model, const std::shared_ptr<ModelArgs>& args) {
  auto* info = model.add_subcommand("info", "Print a model file's configuration and parameter counts");
  info->add_option("file", args->file, "Model file")->required();
  info->callback([args] {
    try {
      const DsgdModel m = DsgdModel::load(args->file);
      std::cout << args->file << ": configuration " << m.config().name << ", input " << m.config().input_size << " px, "
                << m.parameterCount() << " parameters\n"
                << "crop fraction " << m.config().crop_fraction << ", selection thresholds rgn "
                << m.config().rgn_threshold << " pgn " << m.config().pgn_threshold << "\n";
    } catch (const std::exception& e) {
      throw UsageError(e.what());
    }
  });
}

void runCalibrate(const ModelArgs& args) {
  const MetricOptions metric = parseMetric(args.metric);
  if (args.threads < 0) throw UsageError("--threads: expected >= 0, got " + std::to_string(args.threads));
  if (!(args.significance >= 0 && args.significance <= 1))
    throw UsageError("--significance: expected in [0, 1], got " + std::to_string(args.significance));
  if (!std::filesystem::is_regular_file(args.file)) throw UsageError(args.file + ": --model: no such file");
  const Dataset images = loadSplit(args.data, args.split);
  if (images.samples.empty()) throw UsageError(args.data + ": split '" + args.split + "': no samples");
  const CameraIntrinsics intrinsics = loadDatasetCamera(args.data);
  DsgdCalibration c;
  try {
    DsgdModel m = DsgdModel::load(args.file);
    DsgdOptions options;
    options.threads = args.threads;
    c = calibrateDsgdModel(m, images, intrinsics, options, metric, args.significance);
    // Written beside the target and renamed, so --out may be --model and a failed write leaves it intact.
    replaceFileAtomically(args.out, [&](const std::filesystem::path& tmp) { m.save(tmp.string()); });
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  const DsgdAccuracy& b = c.branches;
  std::printf(
      "%s/%s: %zu images, %s metric; alone: ggn %.1f%%, pgn %.1f%%, rgn %.1f%%; with the placement check: "
      "ggn %.1f%%, pgn %.1f%%, rgn %.1f%%\n",
      args.data.c_str(), args.split.c_str(), b.images, args.metric.c_str(), 100 * b.ggn, 100 * b.pgn, 100 * b.rgn,
      100 * b.ggn_checked, 100 * b.pgn_checked, 100 * b.rgn_checked);
  std::printf("%s\n", describeDsgdThresholdChoice(c.choice).c_str());
  std::printf("wrote %s\n", args.out.c_str());
}

void addCalibrateCommand(CLI::App& model, const std::shared_ptr<ModelArgs>& args) {
  auto* calibrate = model.add_subcommand(
      "calibrate", "Set a model's selection thresholds to those that maximise DSGD's accuracy on a dataset's split");
  calibrate->add_option("--model", args->file, "Model file to calibrate")->required();
  calibrate->add_option("--data", args->data, "Dataset root (Cornell or Jacquard layout)")->required();
  calibrate->add_option("--split", args->split, "Split in splits.json ('all' = every image)")->capture_default_str();
  calibrate->add_option("--out", args->out, "Model file to write (may be --model itself)")->required();
  calibrate->add_option("--threads", args->threads, "Intra-op threads (0 = all cores)")->capture_default_str();
  calibrate->add_option("--metric", args->metric, "IoU: exact or rasterised")->capture_default_str();
  calibrate
      ->add_option("--significance", args->significance,
                   "Keep switching only if a sign test against the best branch alone gives p below this")
      ->capture_default_str();
  calibrate->callback([args] { runCalibrate(*args); });
}

}  // namespace
#endif

void addModelCommand(CLI::App& app) {
#ifdef GRASPBENCH_HAVE_TORCH
  auto* model = app.add_subcommand("model", "DSGD model files");
  model->require_subcommand(1);
  auto args = std::make_shared<ModelArgs>();
  addCreateCommand(*model, args);
  addInfoCommand(*model, args);
  addCalibrateCommand(*model, args);
#else
  (void)app;
#endif
}

}  // namespace graspbench::cli
