#pragma once
// Training and evaluation of DSGD models on grasp datasets (the `graspbench train` and `graspbench eval`
// commands): the paper's recipe (ADAM, step learning-rate schedule, random-rotation augmentation),
// per-epoch losses and validation accuracy, checkpoints with exact resume, and Table II style
// evaluation. docs/training.md describes the options, the CSV, the checkpoint and the JSON.
// This header is torch-free; the per-image verdicts and the statistics over them (threshold calibration,
// sign test, headroom) are declared in switching_stats.hpp, which it includes.

#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "graspbench/detector/dataset.hpp"
#include "graspbench/detector/dsgd.hpp"
#include "graspbench/detector/grasp_rect.hpp"
#include "graspbench/detector/metric.hpp"
#include "graspbench/detector/switching_stats.hpp"

namespace graspbench {

// ------------------------------------------------------------------------------------------ pieces

/// The paper's schedule: `base` until 50% of the epochs, base/10 from 50%, base/100 from 75%.
/// `epoch` counts from 0; epoch e is in the second phase when e ≥ 0.5·epochs, the third when e ≥ 0.75·epochs.
double dsgdLearningRate(int epoch, int epochs, double base = 0.01);

/// A rectangle mapped through a 2×3 affine transform of image coordinates (its corners are mapped and
/// the rectangle rebuilt from them; exact for rotations, translations and uniform scales).
GraspRect transformRect(const GraspRect& rect, const cv::Matx23d& transform);

/// The rotation about the image centre ((W−1)/2, (H−1)/2 in pixel-centre coordinates) by `angle`
/// radians, counter-clockwise as seen on screen (cv::getRotationMatrix2D's convention).
cv::Matx23d imageRotation(int width, int height, double angle);

/// One sample rotated about the image centre: RGB bilinear, depth nearest-neighbour (missing pixels
/// stay missing rather than blending with their neighbours), both with replicated borders; every
/// rectangle is mapped with the same transform (transformRect).
DsgdSample rotateSample(const DsgdSample& sample, double angle);

/// The augmentation angle of sample `index` in `epoch`, radians, uniform in [−max, max): drawn from a
/// std::mt19937_64 seeded with (seed, epoch, index), so it does not depend on batch order or threads.
double augmentationAngle(unsigned long long seed, int epoch, std::size_t index, double max_angle);

/// Camera intrinsics of a dataset: `root/camera.json` when present, else the Kinect defaults of CameraIntrinsics
/// (and `*note` says so when note is given). The file is read by readCameraFile() (graspbench/common/camera_file.hpp),
/// so a camera.json written by `graspbench render` is accepted too; intrinsics it omits keep the Kinect defaults.
/// Throws std::invalid_argument naming the file and key on a malformed file.
CameraIntrinsics readDatasetCamera(const std::filesystem::path& root, std::string* note = nullptr);

// ------------------------------------------------------------------------------------------ training

struct DsgdTrainRunOptions {
  std::filesystem::path data;  ///< Dataset root (Cornell or Jacquard layout, splits.json, camera.json).
  DsgdConfig config = DsgdConfig::named("cpu-small");  ///< Architecture of a new model.
  int epochs = 150;               ///< Total epochs (the learning-rate schedule is relative to this).
  std::filesystem::path out;      ///< Final model file; `<out>.csv` and the `<out>.ckpt/` folder go beside it.
  bool resume = false;            ///< Continue from `<out>.ckpt/` (the run's settings must match it).
  int batch = 8;                  ///< Images per optimisation step (the last batch of an epoch may be smaller).
  unsigned long long seed = 0;    ///< Seeds initialisation, batch order, augmentation and the trainer's sampling.
  int threads = 0;                ///< Intra-op threads; 0 = all hardware cores.
  std::string split = "train";    ///< Training split in splits.json ("all" = every sample).
  std::string val_split = "val";  ///< Validation split; empty = no validation.
  std::optional<int> limit;       ///< Use at most this many images of each split (the first by id).
  /// Stop after this many completed epochs in total (the checkpoint stays resumable); unset = run all.
  std::optional<int> stop_after;
  double learning_rate = 0.01;    ///< Base ADAM step size (divided by 10 at 50% and 75% of the epochs).
  double weight_decay = 5e-4;     ///< L2 decay on weights and biases.
  double rotation_max_deg = 180;  ///< Augmentation: uniform rotation in [−max, max) degrees; 0 = none.
  /// When the last epoch is done, set the model's δ_rgn and δ_pgn by calibrateDsgdThresholds on the
  /// validation split (significance 0.05); false, or no validation split, keeps the paper's.
  bool calibrate_thresholds = true;
  /// Orientation labels' σ in bins (DsgdTrainOptions::angle_label_sigma_bins); 0 = one-hot.
  double angle_label_sigma_bins = DsgdTrainOptions{}.angle_label_sigma_bins;
  /// What ρ_r is trained to say (DsgdTrainOptions::rgn_confidence_target): "region" or "grasp".
  std::string rgn_confidence_target = DsgdTrainOptions{}.rgn_confidence_target;
  /// Start from this model file's weights and configuration instead of fresh ones (fine-tuning; `config` is
  /// then not used). Empty = a new model of `config` seeded by `seed`. A resumed run must name the same file.
  std::filesystem::path init;
  MetricOptions metric;         ///< Validation metric.
  DsgdOptions inference;        ///< Validation inference (thresholds); threads are set from `threads`.
  std::ostream* log = nullptr;  ///< Per-epoch lines (and a progress bar on a terminal) go here.
  bool log_tty = false;         ///< `log` is a terminal: redraw a progress bar within each epoch.
};

/// Validation accuracy of one model on a list of images, per branch, by the rectangle metric.
struct DsgdAccuracy {
  std::size_t images = 0;
  double ggn = 0, pgn = 0, rgn = 0, dsgd = 0;  ///< Fractions in [0, 1] (top grasp of each branch; the selection).
  /// Each branch alone with the placement check, fractions in [0, 1]: the fair baseline for DSGD, whose
  /// selection is checked too. Equal to ggn, pgn, rgn where no image was checked.
  double ggn_checked = 0, pgn_checked = 0, rgn_checked = 0;
  std::map<std::string, int> selected;      ///< How often DSGD selected each branch ("ggn", "pgn", "rgn", "").
  double ms_per_image = 0;                  ///< Inference wall time incl. pre/post-processing.
  std::vector<DsgdImageOutcome> per_image;  ///< One entry per image, in dataset order.
};

/// A model's thresholds chosen on a set of images, and what each branch scored there.
struct DsgdCalibration {
  DsgdThresholdChoice choice;
  DsgdAccuracy branches;  ///< Each branch alone and DSGD with the thresholds in the options (or the model's before).
};

/// Runs `model` on every image of `images` (as training's validation does: RGD, centre crop, the four
/// networks), picks δ_rgn, δ_pgn by calibrateDsgdThresholds (0.01 grid, `significance`) and stores them in `model`. `graspbench train`
/// does this on its validation split; `graspbench model calibrate` on any dataset, such as images of objects
/// the model did not train on. Throws std::invalid_argument for an empty dataset.
DsgdCalibration calibrateDsgdModel(DsgdModel& model, const Dataset& images, const CameraIntrinsics& intrinsics,
                                   const DsgdOptions& options = {}, const MetricOptions& metric = {},
                                   double significance = 0.05);

/// One row of `<out>.csv`.
struct DsgdEpochRecord {
  int epoch = 0;  ///< 1-based.
  double learning_rate = 0;
  std::size_t train_images = 0;
  DsgdLosses loss;                  ///< Means over the epoch's training images.
  std::optional<DsgdAccuracy> val;  ///< Unset without a validation split.
  double seconds = 0;               ///< Wall time of the epoch (training + validation).
};

/// The CSV header line (no newline) and one record's line.
std::string dsgdEpochCsvHeader();
std::string dsgdEpochCsvRow(const DsgdEpochRecord& record);

struct DsgdTrainRunResult {
  std::vector<DsgdEpochRecord> epochs;  ///< Every epoch so far, including those before a resume.
  std::filesystem::path model, csv, checkpoint;
  bool finished = false;  ///< All epochs done and the model file written.
  /// Training images that had an object mask (`pcdNNNNmask.png`) for the segmentation loss (0 when no
  /// epoch ran in this call).
  std::size_t images_with_masks = 0;
  /// The thresholds stored in the model when it was written with calibration (unset otherwise).
  std::optional<DsgdThresholdChoice> thresholds;
};

/// Trains a model (or resumes one) as described in docs/training.md. Object masks written beside Cornell
/// samples as `pcdNNNNmask.png` (nonzero on objects, as `graspbench datagen` writes them) feed the RGPN's
/// segmentation loss. Writes `<out>.ckpt/` after every
/// epoch and `<out>.csv`; writes `out` when the last epoch is done. Throws std::invalid_argument for bad
/// options or inputs (missing data folder, no samples, unknown split, epochs < 1, a checkpoint that does
/// not match), naming the option or file.
DsgdTrainRunResult trainDsgd(const DsgdTrainRunOptions& options);

// ------------------------------------------------------------------------------------------ evaluation

/// Scores a model on a dataset: each branch's top grasp and the switched selection, per image, and the
/// mean inference time (colour/depth → RGD, crop, networks, mapping back; image loading excluded).
DsgdAccuracy evaluateDsgd(DsgdModel model, const Dataset& dataset, const CameraIntrinsics& intrinsics,
                          const DsgdOptions& options = {}, const MetricOptions& metric = {});

}  // namespace graspbench
