// `graspbench train`: trains a DSGD model on a grasp dataset (the paper's recipe); docs/training.md.
#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "commands.hpp"

#ifdef GRASPBENCH_HAVE_TORCH
#include "graspbench/detector/dsgd_training.hpp"
#endif

namespace graspbench::cli {

#ifdef GRASPBENCH_HAVE_TORCH
namespace {

struct TrainArgs {
  std::string data, config = "cpu-small", out, split = "train", val_split = "val", pgn_orientation, init;
  std::string rgn_confidence = DsgdTrainRunOptions{}.rgn_confidence_target;
  int epochs = 0, batch = 8, threads = 0, limit = 0, stop_after = 0, input_size = 0;
  double crop_fraction = 1.0;
  unsigned long long seed = 0;
  double rotation = 180;
  double angle_sigma = DsgdTrainRunOptions{}.angle_label_sigma_bins;
  double learning_rate = DsgdTrainRunOptions{}.learning_rate;
  double weight_decay = DsgdTrainRunOptions{}.weight_decay;
  bool resume = false, paper_thresholds = false;
};

/// The dataset and the network's shape: --data, --config, --input-size, --crop-fraction, --pgn-orientation.
void addArchitectureFlags(CLI::App& t, TrainArgs& a) {
  std::string names;
  for (const auto& n : DsgdConfig::names()) names += (names.empty() ? "" : ", ") + n;
  t.add_option("--data", a.data, "Dataset root (Cornell or Jacquard layout with splits.json)")->required();
  t.add_option("--config", a.config, "Configuration: " + names)->capture_default_str();
  t.add_option("--input-size", a.input_size, "Override the configuration's input side, px (multiple of 32; 0 = keep)")
      ->capture_default_str();
  t.add_option("--crop-fraction", a.crop_fraction,
               "Side of the centred square cut from each image, as a fraction of its shorter side (1 = largest)")
      ->capture_default_str();
  t.add_option(
      "--pgn-orientation", a.pgn_orientation,
      "PGN orientation output: bins (the paper's M_theta) or vector ((cos 2theta, sin 2theta) on its own path); "
      "default: the configuration's");
}

/// How long and on what the run trains, and where it writes: --epochs through --stop-after.
void addRunFlags(CLI::App& t, TrainArgs& a) {
  t.add_option("--epochs", a.epochs, "Total epochs (>= 1)")->required();
  t.add_option("--out", a.out, "Model file to write when training ends")->required();
  t.add_flag("--resume", a.resume, "Continue from MODEL.ckpt/ with the same settings");
  t.add_option("--batch", a.batch, "Images per optimisation step")->capture_default_str();
  t.add_option("--seed", a.seed, "Seed of initialisation, batch order, augmentation and sampling")
      ->capture_default_str();
  t.add_option("--threads", a.threads, "Intra-op threads (0 = all cores)")->capture_default_str();
  t.add_option("--split", a.split, "Training split in splits.json ('all' = every image)")->capture_default_str();
  t.add_option("--val-split", a.val_split, "Validation split ('none' = no validation)")->capture_default_str();
  t.add_option("--limit", a.limit, "Use at most N images of each split (the first by id)");
  t.add_option("--stop-after", a.stop_after, "Stop after N epochs in total, leaving a resumable checkpoint");
}

/// The recipe: augmentation, labels, optimiser, initial weights, the RGN's confidence target and the thresholds.
void addRecipeFlags(CLI::App& t, TrainArgs& a) {
  t.add_option("--rotation", a.rotation, "Augmentation: uniform random rotation in [-X, X) degrees (0 = none)")
      ->capture_default_str();
  t.add_option("--angle-sigma", a.angle_sigma,
               "Orientation labels: circular Gaussian of this sigma in angle bins (0 = one-hot, the paper's)")
      ->capture_default_str();
  t.add_option("--lr", a.learning_rate, "Base ADAM step size (divided by 10 at 50% and 75% of the epochs)")
      ->capture_default_str();
  t.add_option("--weight-decay", a.weight_decay, "L2 decay on weights and biases")->capture_default_str();
  t.add_option("--init", a.init,
               "Start from this model's weights and configuration (fine-tuning) instead of fresh ones");
  t.add_option("--rgn-confidence", a.rgn_confidence,
               "What the RGN's confidence rho_r learns: 'region' (overlaps a grasp box; the paper's) or 'grasp' (its "
               "predicted grasp is right by the rectangle metric)")
      ->capture_default_str();
  t.add_flag("--paper-thresholds", a.paper_thresholds,
             "Keep the paper's selection thresholds (0.95 / 0.90) instead of calibrating them on the validation split");
}

bool given(const CLI::App& t, const std::string& flag) { return t.get_option(flag)->count() > 0; }

/// Checks `config` as `flag` changed it; its complaint becomes a UsageError.
void validateConfig(const DsgdConfig& config, const std::string& flag) {
  try {
    config.validate(flag);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

/// The configuration --config names, with --input-size, --crop-fraction and --pgn-orientation applied.
DsgdConfig configFromFlags(const TrainArgs& a) {
  DsgdConfig config;
  try {
    config = DsgdConfig::named(a.config);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--config: ") + e.what());
  }
  if (a.input_size != 0) {
    config.input_size = a.input_size;
    validateConfig(config, "--input-size");
  }
  config.crop_fraction = a.crop_fraction;
  validateConfig(config, "--crop-fraction");
  if (!a.pgn_orientation.empty()) {
    config.pgn_orientation = a.pgn_orientation;
    validateConfig(config, "--pgn-orientation");
  }
  return config;
}

/// --epochs through --stop-after, checked, into `o`.
void setRunOptions(const TrainArgs& a, const CLI::App& t, DsgdTrainRunOptions& o) {
  if (a.epochs < 1) throw UsageError("--epochs: expected >= 1, got " + std::to_string(a.epochs));
  if (a.batch < 1) throw UsageError("--batch: expected >= 1, got " + std::to_string(a.batch));
  if (a.threads < 0) throw UsageError("--threads: expected >= 0, got " + std::to_string(a.threads));
  if (given(t, "--limit")) {
    if (a.limit < 1) throw UsageError("--limit: expected >= 1, got " + std::to_string(a.limit));
    o.limit = a.limit;
  }
  if (given(t, "--stop-after")) {
    if (a.stop_after < 1) throw UsageError("--stop-after: expected >= 1, got " + std::to_string(a.stop_after));
    o.stop_after = a.stop_after;
  }
  o.data = a.data;
  o.epochs = a.epochs;
  o.out = a.out;
  o.resume = a.resume;
  o.batch = a.batch;
  o.seed = a.seed;
  o.threads = a.threads;
  o.split = a.split;
  o.val_split = a.val_split == "none" ? "" : a.val_split;
}

/// --rotation, --angle-sigma, --lr, --weight-decay and --paper-thresholds, checked, into `o`.
void setRecipeOptions(const TrainArgs& a, DsgdTrainRunOptions& o) {
  o.rotation_max_deg = a.rotation;
  if (!(a.angle_sigma >= 0 && a.angle_sigma <= 50))
    throw UsageError("--angle-sigma: expected in [0, 50] bins, got " + std::to_string(a.angle_sigma));
  o.angle_label_sigma_bins = a.angle_sigma;
  if (!(a.learning_rate > 0 && a.learning_rate <= 1))
    throw UsageError("--lr: expected in (0, 1], got " + std::to_string(a.learning_rate));
  if (!(a.weight_decay >= 0 && a.weight_decay <= 1))
    throw UsageError("--weight-decay: expected in [0, 1], got " + std::to_string(a.weight_decay));
  o.learning_rate = a.learning_rate;
  o.weight_decay = a.weight_decay;
  o.calibrate_thresholds = !a.paper_thresholds;
}

/// Every flag of `train`, checked in the order the command has always reported them.
DsgdTrainRunOptions trainOptionsFromFlags(const TrainArgs& a, const CLI::App& t) {
  DsgdTrainRunOptions o;
  if (given(t, "--init"))
    for (const char* architecture : {"--config", "--input-size", "--crop-fraction", "--pgn-orientation"})
      if (given(t, architecture))
        throw UsageError(std::string(architecture) + ": not with --init (the model's configuration is kept)");
  if (a.rgn_confidence != "region" && a.rgn_confidence != "grasp")
    throw UsageError("--rgn-confidence: expected region or grasp, got '" + a.rgn_confidence + "'");
  o.init = a.init;
  o.rgn_confidence_target = a.rgn_confidence;
  o.config = configFromFlags(a);
  setRunOptions(a, t, o);
  setRecipeOptions(a, o);
  return o;
}

/// Training allocates and frees the same large activation buffers every step; glibc serves blocks above its
/// mmap threshold with fresh mappings that the kernel must zero each time (measured: about half the wall time
/// of a cpu-small epoch in system time). Keeping them on the heap avoids that.
void keepLargeBuffersOnHeap() {
  if (mallopt(M_MMAP_THRESHOLD, 1 << 30) == 0) mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

void runTrain(const TrainArgs& a, const CLI::App& t) {
  DsgdTrainRunOptions o = trainOptionsFromFlags(a, t);
  keepLargeBuffersOnHeap();
  o.log = &std::cerr;
  o.log_tty = isatty(fileno(stderr));
  DsgdTrainRunResult r;
  try {
    r = trainDsgd(o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (r.finished)
    std::printf("wrote %s (%d epochs), %s, checkpoint %s\n", r.model.c_str(),
                r.epochs.empty() ? 0 : r.epochs.back().epoch, r.csv.c_str(), r.checkpoint.c_str());
  else
    std::printf("stopped after %d of %d epochs; resume with --resume (checkpoint %s, log %s)\n",
                r.epochs.empty() ? 0 : r.epochs.back().epoch, o.epochs, r.checkpoint.c_str(), r.csv.c_str());
}

}  // namespace
#endif

void addTrainCommand(CLI::App& app) {
#ifdef GRASPBENCH_HAVE_TORCH
  auto a = std::make_shared<TrainArgs>();
  auto* t = app.add_subcommand("train", "Train a DSGD model on a grasp dataset (writes MODEL, MODEL.csv, MODEL.ckpt/)");
  addArchitectureFlags(*t, *a);
  addRunFlags(*t, *a);
  addRecipeFlags(*t, *a);
  t->callback([a, t] { runTrain(*a, *t); });
#else
  (void)app;
#endif
}

}  // namespace graspbench::cli
