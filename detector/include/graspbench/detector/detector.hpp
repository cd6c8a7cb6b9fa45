#pragma once
// The detector interface: an RGB-D frame and intrinsics in, ranked grasp rectangles out.
// Nothing here knows about the simulator; the trial runner converts its frames into RgbdImage.

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "graspbench/detector/grasp_rect.hpp"

namespace graspbench {

/// Pinhole intrinsics of the image the detector sees (OpenCV convention: x right, y down, z forward).
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 570.3;
  double fy = 570.3;
  double cx = 319.5;
  double cy = 239.5;
};

/// One RGB-D observation.
struct RgbdImage {
  cv::Mat rgb;    ///< H×W CV_8UC3 in RGB channel order.
  cv::Mat depth;  ///< H×W CV_32FC1, metres along the optical axis, 0 where missing.
  CameraIntrinsics intrinsics;
  /// H×W CV_16UC1 instance ids; only ground-truth detectors (the oracle) may read it. Empty when unknown.
  cv::Mat mask;
  /// Instance ids in `mask` that are graspable objects (the oracle's targets).
  std::vector<int> object_ids;
  /// Grasps computed from the scene's geometry (the simulator's ground truth), in this image's pixels, ranked.
  /// Only ground-truth detectors (the oracle) may read them. std::nullopt when unknown (real images); an
  /// empty list means the geometry has no grasp the gripper can make.
  std::optional<std::vector<GraspRect>> ground_truth_grasps;
  /// Camera height above the support surface in metres, when known (lets depth detectors find the table).
  std::optional<double> table_depth;
};

/// The parallel jaws a detector sizes its rectangles for, in plain numbers: detector/ cannot see sim's
/// GripperModel, so the trial runner copies them from the scene's gripper, read from its URDF.
struct JawGeometry {
  double max_opening = 0;    ///< m, the stroke: the widest opening between the pads
  double pad_length = 0;     ///< m, a pad's extent along the jaw (a grasp rectangle's height)
  double pad_thickness = 0;  ///< m, a pad's extent along the closing line
};

/// arm7's hand (assets/robots/arm7/arm7.urdf), for callers that have no scene: what the baselines assume when
/// DetectorConfig::jaws is unset. The trial runner always sets it.
inline constexpr JawGeometry kArm7Jaws{0.08, 0.02, 0.008};

/// Options every detector may read; detector-specific keys go in `params`.
struct DetectorConfig {
  std::string model_path;                     ///< Model file for learned detectors; empty for baselines.
  int threads = 0;                            ///< Intra-op threads; 0 = all cores.
  unsigned long long seed = 0;                ///< For detectors that draw random numbers (the `random` baseline).
  std::map<std::string, std::string> params;  ///< Free-form options ("key" -> "value").
  /// The gripper the rectangles are for; unset: kArm7Jaws. `params` (max_opening, finger_pad, ...) override it.
  std::optional<JawGeometry> jaws;
};

/// Thrown by Detector::detect() when the detector itself failed on this frame (an external detector process
/// crashed, hung past its timeout or replied garbage), as opposed to bad input or a bug. The trial runner
/// records the trial as `detector_error` with the message and the run goes on; any other exception is `error`.
class DetectorFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Detector {
 public:
  virtual ~Detector() = default;
  /// Returns candidates ranked by descending confidence. Must not keep references to `image`. Throws
  /// DetectorFailure when the detector failed on this frame.
  virtual std::vector<GraspRect> detect(const RgbdImage& image) = 0;
  /// Re-seeds per-trial randomness; deterministic detectors ignore it.
  virtual void reseed(unsigned long long seed) {}
  virtual std::string name() const = 0;
  /// True for detectors that read ground truth (mask); reports label them as upper bounds.
  virtual bool usesGroundTruth() const { return false; }
};

using DetectorFactory = std::function<std::unique_ptr<Detector>(const DetectorConfig&)>;

/// Detectors by name. Factories are added explicitly with add(); registerBuiltinDetectors() adds the
/// baselines. Adding a name again replaces its entry.
class DetectorRegistry {
 public:
  static DetectorRegistry& instance();
  void add(const std::string& name, const std::string& description, DetectorFactory factory);
  /// Throws std::invalid_argument naming the unknown detector and the known ones.
  std::unique_ptr<Detector> create(const std::string& name, const DetectorConfig& config) const;
  bool contains(const std::string& name) const;
  std::vector<std::pair<std::string, std::string>> list() const;  ///< (name, description), sorted.

 private:
  std::map<std::string, std::pair<std::string, DetectorFactory>> entries_;
};

/// Registers `analytic`, `oracle` and `random` (baselines.hpp) and `exec` (exec_detector.hpp); later calls do
/// nothing. Registration is explicit because static-library linking drops unreferenced self-registering objects.
void registerBuiltinDetectors();

}  // namespace graspbench
