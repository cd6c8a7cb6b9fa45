#pragma once
// DSGD (Densely Supervised Grasp Detector): a DenseNet base network feeding a global (GGN), a pixel (PGN)
// and a region (RGN) grasp network, with confidence-switched selection between them.
// This header is torch-free; the networks live behind a pimpl in detector/src/dsgd/.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "graspbench/detector/detector.hpp"
#include "graspbench/detector/grasp_rect.hpp"
#include "graspbench/detector/table_objects.hpp"

namespace graspbench {

/// One branch's DenseNet: a stem (7×7 stride-2 conv with 2·growth channels, 3×3 stride-2 max pool),
/// base dense blocks 1–3 separated by transition layers (output stride 16), then the branch's own
/// head dense block (block 4 for the RGN, 5 for the GGN, 6 for the GEN, 7 for the PGN).
struct DenseNetSpec {
  int growth = 32;                            ///< Growth rate 𝒲: channels each dense layer adds.
  std::array<int, 3> base_blocks{6, 12, 24};  ///< Dense layers in blocks 1, 2, 3 (N_l1, N_l2, N_l3).
  int head_block = 16;                        ///< Dense layers in the branch's head block.
  bool operator==(const DenseNetSpec&) const = default;
};

/// The architecture of a DSGD model. Everything that determines tensor shapes is here, so a model
/// file's configuration alone rebuilds the network its weights belong to.
struct DsgdConfig {
  std::string name = "dsgd-lite";  ///< Configuration name (informational once built).
  int input_size = 224;            ///< Side of the square network input, pixels (multiple of 32).
  /// Side of the centred square cut from the camera image before it is resized to input_size, as a
  /// fraction of the image's shorter side (1 = the largest centred square). A tabletop scene whose objects
  /// lie near the image centre keeps more detail per object with a smaller crop; training and inference
  /// use the same value, which the model file stores. DsgdOptions::crop_size overrides it at inference.
  double crop_fraction = 1.0;
  DenseNetSpec ggn;          ///< GGPN's network; the GEN uses the same spec with its own weights.
  DenseNetSpec pgn;          ///< PGN's network (head = dense block 7).
  DenseNetSpec rgn;          ///< RGN's network (head = dense block 4, run on ROI features).
  int bottleneck = 4;        ///< Dense layer 1×1 conv width = bottleneck × growth.
  double compression = 0.5;  ///< Transition layers keep this fraction of channels.
  int angle_bins = 50;       ///< N_θ: orientation classes over [−π/2, π/2).
  int regions = 128;         ///< k: proposals kept by the SRN for the RGPN at inference.
  int roi_size = 7;          ///< ROI Align output side (the RGPN's dense block 4 input), cells.
  int roi_sampling = 2;      ///< ROI Align samples per cell side (averaged).
  int srn_channels = 256;    ///< Width of the SRN's 3×3 conv.
  int seg_channels = 256;    ///< Width of the segmentation head's first upsampling layer (S_R1).
  /// Anchor sides as fractions of input_size (the SRN predicts one box per anchor and feature cell).
  std::vector<double> anchor_scales{0.1, 0.2, 0.4};
  /// Anchor aspect ratios (width / height).
  std::vector<double> anchor_ratios{0.5, 1.0, 2.0};
  /// Channels of the PGN's upsampling layers (each doubles resolution; 4 layers reach stride 1).
  std::vector<int> pgn_up_channels{256, 128, 64, 32};
  /// How the PGN predicts orientation. "bins": M_θ as N_θ class logits read from the layer that also gives
  /// M_xy, M_w and M_h (the paper's). "vector": (cos 2θ, sin 2θ) regressed at every pixel by an upsampling
  /// path of its own (same channels), because under rotation augmentation the shared bins settle on one
  /// class everywhere (docs/training.md). Model files without the key are "bins"; every named
  /// configuration uses "bins" (`graspbench train --pgn-orientation vector` chooses the vector).
  std::string pgn_orientation = "bins";
  std::array<float, 3> mean{0.485f, 0.456f, 0.406f};   ///< Input normalisation, per RGD channel in [0, 1].
  std::array<float, 3> stdev{0.229f, 0.224f, 0.225f};  ///< Input normalisation, per RGD channel.
  /// δ_rgn and δ_pgn of the confidence-switched selection this model was made for: the paper's 0.95 and
  /// 0.90 unless training or `model calibrate` calibrated them (docs/training.md). DsgdOptions overrides them.
  double rgn_threshold = 0.95;
  double pgn_threshold = 0.90;

  /// The paper's Table III configurations ("dsgd-lite", "dsgd-a", "dsgd-b", "dsgd-c") and "cpu-small",
  /// the configuration of the shipped CPU model. Throws std::invalid_argument listing the known names.
  static DsgdConfig named(const std::string& name);
  static std::vector<std::string> names();
  /// Checks every field; throws std::invalid_argument naming the field and value (prefixed by `where`).
  void validate(const std::string& where = "dsgd config") const;
  std::string toJson() const;
  /// Parses toJson()'s format; unknown keys and bad values throw std::invalid_argument naming `where`
  /// and the key.
  static DsgdConfig fromJson(const std::string& json, const std::string& where = "dsgd config");
  bool operator==(const DsgdConfig&) const = default;
};

/// Inference options.
struct DsgdOptions {
  /// δ_rgn: the best RGN grasp is selected if its confidence exceeds this; unset = the model's
  /// (DsgdConfig::rgn_threshold).
  std::optional<double> rgn_threshold;
  /// δ_pgn: otherwise the best PGN grasp if its confidence exceeds this; unset = the model's.
  std::optional<double> pgn_threshold;
  int threads = 0;          ///< Intra-op threads; 0 = all hardware cores.
  int pgn_candidates = 20;  ///< Most PGN peaks returned (local maxima of M_xy).
  int pgn_peak_radius = 0;  ///< Peak suppression radius in network pixels; 0 = input_size / 32.
  int rgn_candidates = 20;  ///< Most RGN grasps returned (highest ρ_r among the k regions).
  /// Side of the centred square cropped from the camera image before resizing to input_size, pixels;
  /// unset = the model's DsgdConfig::crop_fraction of the image's shorter side.
  std::optional<int> crop_size;
  bool allow_cuda = true;  ///< Run on CUDA when torch::cuda::is_available().
  /// DsgdDetector::detect (the ranked list a trial executes) runs the branches in the hierarchy's order and stops
  /// at the first that decides: the PGN runs only when the best RGN grasp is at or below δ_rgn, the GGN only when
  /// the PGN's is at or below δ_pgn too. The selected grasp is the same either way; the candidates after it
  /// come from the branches that ran. detectAll always runs all three (evaluation, `graspbench detect`).
  bool cascade = true;
  /// The placement check, after the selection (docs/dsgd.md): a grasp whose centre lies near the tip of an
  /// elongated object, far from its middle where the mass is, turns the object in the jaws and slips while
  /// it is held. Of the selected branch's best `placement_candidates` grasps, in order of confidence, DSGD
  /// takes the first that is not such a grasp (the branch's best when none passes). The object regions
  /// come from the depth image (table_objects.hpp), so the image needs its intrinsics (an image without them is
  /// not checked). 0 (or 1) turns the check off.
  int placement_candidates = 5;
  /// A grasp fails the check when its object's elongation (GraspPlacement::elongation) is at least this...
  double placement_min_elongation = 3.0;
  /// ...and its centre lies farther from the object's centroid than this fraction of the object's reach
  /// along its long axis (GraspPlacement::end_offset). The defaults were chosen on 1,000 images of the val
  /// objects (docs/dsgd.md, *The placement check*).
  double placement_max_end_offset = 0.6;
  /// Pixels this far above the support plane count as object, metres (objectMask()).
  double placement_min_height = 0.005;
};

/// DsgdOptions from DetectorConfig::params (keys rgn_threshold, pgn_threshold in [0, 1]; crop_size in
/// [1, 65536]; pgn_candidates, rgn_candidates in [1, 100000]; cascade true or false; placement_candidates in
/// [0, 100000], placement_min_elongation in [1, 1000], placement_max_end_offset in [0, 10],
/// placement_min_height in [0, 1]) and DetectorConfig::threads. An unknown key, or
/// a value that does not parse or lies outside its range, throws std::invalid_argument naming key and value.
DsgdOptions dsgdOptionsFromParams(const DetectorConfig& config);

/// What each branch proposes for one image, in original image pixels, each list ranked by confidence.
struct DsgdResult {
  std::vector<GraspRect> ggn;   ///< One global grasp; confidence = ρ_g from the GEN.
  std::vector<GraspRect> pgn;   ///< Pixel grasps; confidence = M_xy at the peak.
  std::vector<GraspRect> rgn;   ///< Region grasps; confidence = ρ_r of the region.
  std::string selected_branch;  ///< "rgn", "pgn" or "ggn" (empty if every list is empty).
  GraspRect selected;           ///< The selected grasp (valid when selected_branch is not empty).
  /// Index of `selected` in its branch's list: 0 unless the placement check passed over better-scored grasps.
  int selected_rank = 0;
  /// The placement check's pick in each branch's list (applyPlacementCheck): what that branch alone would
  /// execute with the check. 0 where the list is empty or was not checked.
  int ggn_checked_rank = 0, pgn_checked_rank = 0, rgn_checked_rank = 0;
};

/// The paper's confidence-switched selection: the best RGN grasp if its confidence > δ_rgn, else the
/// best PGN grasp if > δ_pgn, else the GGN grasp. Lists must be ranked (front = most confident).
/// Returns the branch name ("rgn", "pgn", "ggn") or "" if the chosen fallback is empty; when the GGN
/// list is empty the best remaining grasp of the other branches is returned.
std::string selectDsgdBranch(const std::vector<GraspRect>& ggn, const std::vector<GraspRect>& pgn,
                             const std::vector<GraspRect>& rgn, double rgn_threshold, double pgn_threshold);

/// DsgdOptions' placement check on one branch's grasps (ranked, image pixels): the index of the first of the
/// best `options.placement_candidates` whose centre is off every object region of `regions`, on an object less
/// elongated than placement_min_elongation, or within placement_max_end_offset of its centroid; 0 when none
/// is, or the list is empty.
int placementCheckedRank(const std::vector<GraspRect>& ranked, const ObjectRegions& regions,
                         const DsgdOptions& options);

/// Whether DSGD's placement check runs on an image with `intrinsics` under `options`: at least two candidates
/// to choose from (placement_candidates >= 2) and a camera model to read heights with.
bool placementCheckRuns(const DsgdOptions& options, const CameraIntrinsics& intrinsics);

/// The placement check on every branch of `result`: sets each *_checked_rank, and re-points `selected` and
/// `selected_rank` to the selected branch's pick. Each branch is checked, not only the selected one, so a
/// branch alone and the switched selection are compared with the same check (eval, model calibrate).
void applyPlacementCheck(DsgdResult& result, const ObjectRegions& regions, const DsgdOptions& options);

/// The ranked list DsgdDetector::detect() returns: the selected grasp, then every other grasp of the three
/// lists by confidence.
std::vector<GraspRect> rankedDsgdGrasps(const DsgdResult& result);

/// The δ_rgn, δ_pgn in effect: those of `options` where set, else the model's (`config`).
std::pair<double, double> dsgdSelectionThresholds(const DsgdConfig& config, const DsgdOptions& options);

/// The side of the centred square a model with `config` crops from a width × height image, pixels.
int dsgdCropSide(const DsgdConfig& config, int width, int height);

/// Converts an RGB-D image to the network's RGD input: RGB with the blue channel replaced by depth
/// min–max normalised to 0–255. Missing depth is filled first (inpaintMissingDepth); only an image with no
/// valid depth at all gets 255 (far) everywhere. H×W CV_8UC3.
cv::Mat makeRgdImage(const cv::Mat& rgb, const cv::Mat& depth_m);

/// Per-image training data: positive grasp rectangles in image pixels and an optional object mask.
struct DsgdSample {
  RgbdImage image;
  std::vector<GraspRect> grasps;  ///< Positive rectangles (at least one).
  /// Rectangles known to fail (Cornell's cneg; physics failures from datagen): the GEN's invalid
  /// examples. Where an image has none, a positive turned by 90° ± 15° stands in.
  std::vector<GraspRect> negatives;
  cv::Mat object_mask;  ///< H×W CV_8UC1, nonzero on objects; empty = no segmentation loss.
};

/// Loss values (means over the batch), as in the paper's equations.
struct DsgdLosses {
  double ggpn = 0;  ///< (1−λ1)·L_reg(R_g) + λ1·L_cls(θ_g).
  double gen = 0;   ///< L_cls(ρ_g) on positive and negative grasp images.
  double srn = 0;   ///< (1−λ2)·L_reg(T) + λ2·L_cls(ρ_sr).
  double rgpn = 0;  ///< L_reg(R_r) + λ3·L_cls(θ_r) + λ3·L_cls(ρ_r) + L_seg.
  double rgn = 0;   ///< srn + rgpn.
  double pgn = 0;   ///< L_reg(M_xy) + L_reg(M_w) + L_reg(M_h) + L_cls(M_θ).
};

/// Training options (defaults from the paper's Section IV-E).
struct DsgdTrainOptions {
  double learning_rate = 0.01;                         ///< ADAM step size.
  double weight_decay = 5e-4;                          ///< L2 decay on weights and biases.
  double lambda1 = 0.4, lambda2 = 0.4, lambda3 = 0.4;  ///< Classification weights λ1–λ3.
  int srn_anchors_per_image = 64;  ///< Anchors sampled per image for the SRN loss (≤ half positive).
  int rgpn_rois_per_image = 32;    ///< Regions sampled per image for the RGPN loss (≤ half positive).
  double srn_positive_iou = 0.5;   ///< Anchor ↔ ground-truth box IoU making an anchor positive.
  double srn_negative_iou = 0.3;   ///< Below this IoU an anchor is negative.
  double rgpn_positive_iou = 0.5;  ///< ROI ↔ grasp box IoU making a region graspable.
  /// Orientation targets of GGPN, PGN and RGPN: a circular Gaussian of this σ (in bins) centred on the
  /// rectangle's bin, so that a neighbouring bin costs less than the opposite one; where several
  /// rectangles cover one PGN pixel their distributions are summed. 0 = one-hot (the paper's labels).
  /// One-hot labels over 50 bins left the PGN's M_θ near chance (its peaks fell on 3 bins).
  double angle_label_sigma_bins = 2.0;
  /// What ρ_r, the RGN's confidence, is trained to say of a sampled region. "region" (the paper's): that it
  /// overlaps a grasp's box (IoU >= rgpn_positive_iou). "grasp": that the grasp the RGPN predicts in it now
  /// matches a positive rectangle by the rectangle metric (MetricOptions' defaults), so that ρ_r ranks and
  /// thresholds the RGN's grasps rather than its regions. Either way only regions over a grasp's box learn
  /// the grasp (box, θ, mask); the paper's ρ_r was at chance at telling the RGN's right grasps from its
  /// wrong ones (ROC AUC 0.51 on 1,000 calibration images, docs/training.md).
  std::string rgn_confidence_target = "region";
  unsigned long long seed = 0;  ///< Seeds anchor/ROI sampling and GEN negatives.
};

class DsgdTrainer;

/// A DSGD network (weights + configuration). Cheap to move; not copyable.
class DsgdModel {
 public:
  /// Builds a network with freshly initialised weights (heads N(0, 0.01), biases 0), seeded.
  static DsgdModel create(const DsgdConfig& config, unsigned long long seed = 0);
  /// Loads a model file written by save(). Throws std::runtime_error naming the file and the problem
  /// (not a model file, unsupported version, truncated, checksum mismatch, bad configuration,
  /// missing/extra/mis-shaped weights).
  static DsgdModel load(const std::string& path);
  /// Writes weights, configuration and normalisation into one file (format in docs/dsgd.md).
  void save(const std::string& path) const;

  DsgdModel(DsgdModel&&) noexcept;
  DsgdModel& operator=(DsgdModel&&) noexcept;
  ~DsgdModel();

  const DsgdConfig& config() const;
  /// Sets the δ_rgn, δ_pgn stored with the model (DsgdConfig::rgn_threshold, pgn_threshold). Throws
  /// std::invalid_argument for a value outside [0, 1].
  void setSelectionThresholds(double rgn_threshold, double pgn_threshold);
  /// Trainable parameters; `part` = "" (all), "ggpn", "gen", "pgn" or "rgn".
  std::int64_t parameterCount(const std::string& part = "") const;
  /// Multiply–accumulate count of one forward pass of each base network (stem + blocks 1–3, incl.
  /// transitions) at the configured input size, summed over the four branches' bases.
  double baseNetworkMacs() const;
  /// Runs every branch on a batch of random inputs of side `input_size` (0 = configured) and returns
  /// each raw output's shape, keyed "ggpn.box", "ggpn.theta", "gen.rho", "pgn.xy", "pgn.w", "pgn.h",
  /// "pgn.theta", "srn.scores", "srn.deltas", "rgpn.box", "rgpn.theta", "rgpn.rho", "rgpn.seg".
  std::map<std::string, std::vector<std::int64_t>> outputShapes(int batch = 1, int input_size = 0);
  /// Runs the whole detector (eval mode, no gradients) on an RGD image already resized to
  /// input_size×input_size; grasps are in network pixels. For tests and tools.
  DsgdResult inferRgd(const cv::Mat& rgd, const DsgdOptions& options = {});
  /// Times only the base networks' forward pass on one input (milliseconds), for benchmarks.
  double timeBaseForwardMs(int repeats = 1);

  struct Impl;

 private:
  explicit DsgdModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  friend class DsgdTrainer;
  friend class DsgdDetector;
};

/// The `dsgd` detector: loads a model once, runs inference in eval mode without gradients.
class DsgdDetector : public Detector {
 public:
  DsgdDetector(DsgdModel model, DsgdOptions options = {});
  /// Per-branch ranked grasps in the original image's pixels and the selection.
  DsgdResult detectAll(const RgbdImage& image);
  /// The selected grasp first, then every other candidate of the branches that ran (all three without
  /// DsgdOptions::cascade) by descending confidence.
  std::vector<GraspRect> detect(const RgbdImage& image) override;
  std::string name() const override { return "dsgd"; }
  const DsgdModel& model() const { return model_; }
  const DsgdOptions& options() const { return options_; }

 private:
  DsgdResult run(const RgbdImage& image, bool cascade);
  DsgdModel model_;
  DsgdOptions options_;
};

/// One ADAM optimiser over the model (GGPN and GEN have disjoint parameters and the GEN's input is
/// built from the GGPN's detached output, so they train independently; PGN and RGN end to end).
class DsgdTrainer {
 public:
  DsgdTrainer(DsgdModel& model, DsgdTrainOptions options = {});
  ~DsgdTrainer();
  /// One optimisation step on a batch (images are cropped/resized like at inference). Returns the
  /// losses before the update.
  DsgdLosses step(const std::vector<DsgdSample>& batch);
  /// Losses without updating (eval-mode batch norm, no gradients).
  DsgdLosses evaluate(const std::vector<DsgdSample>& batch);
  void setLearningRate(double lr);
  /// Writes what a continuation needs besides the model's weights: ADAM's per-parameter moments and
  /// step counts, and the state of the generator that samples anchors, regions and GEN negatives.
  void saveState(const std::string& path) const;
  /// Restores a saveState() file into this trainer (built on a model with the same configuration).
  /// Throws std::runtime_error naming the file when it cannot be read or does not fit the model.
  void loadState(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Saves a TorchScript module whose forward() is `forward_source` (TorchScript code defining
/// `def forward(self, x):`), e.g. to build test models for the `torchscript` detector.
void saveTorchScriptModule(const std::string& path, const std::string& forward_source);

/// The loss primitives, exposed so they can be checked against hand-computed values.
namespace dsgd_loss {
/// L_reg = ‖R − R*‖₂ / ‖R*‖₂ over flattened vectors of equal length.
double regression(const std::vector<float>& pred, const std::vector<float>& target);
/// L_cls: cross-entropy of softmax(logits) for class `label`.
double classification(const std::vector<float>& logits, int label);
/// L_seg: mean pixel-wise binary cross-entropy of sigmoid(logits) against 0/1 targets.
double segmentation(const std::vector<float>& logits, const std::vector<float>& target);
/// (1−λ1)·L_reg(R, R*) + λ1·L_cls(θ_logits, θ*).
double ggpn(const std::vector<float>& box, const std::vector<float>& box_target, const std::vector<float>& theta_logits,
            int theta_bin, double lambda1 = 0.4);
/// Angle bin of a closing direction (radians, any range, modulo π) among `bins` over [−π/2, π/2).
int angleBin(double angle, int bins = 50);
/// Centre angle of a bin.
double binAngle(int bin, int bins = 50);
/// Orientation target of a closing direction: a circular Gaussian of σ bins around angleBin(angle)
/// (bins 0 and bins−1 are neighbours, as 0° and 180° are the same direction), summing to 1; one-hot
/// when σ = 0. Throws std::invalid_argument for bins < 2 or σ < 0.
std::vector<float> angleDistribution(double angle, int bins = 50, double sigma = 2.0);
/// Cross-entropy of softmax(logits) against a target distribution of the same size, −Σ t·log p.
double softClassification(const std::vector<float>& logits, const std::vector<float>& target);
/// ρ_r's labels under DsgdTrainOptions::rgn_confidence_target "grasp": 1 for a region over a grasp's box
/// (`over_grasp_box`) whose predicted grasp matches one of the image's `positives` by the rectangle metric
/// (default MetricOptions), else 0. `predicted` and `over_grasp_box` have one entry per region. Throws
/// std::invalid_argument for sizes that differ.
std::vector<int> graspConfidenceLabels(const std::vector<GraspRect>& predicted, const std::vector<bool>& over_grasp_box,
                                       const std::vector<GraspRect>& positives);
}  // namespace dsgd_loss

}  // namespace graspbench
