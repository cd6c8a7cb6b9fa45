#pragma once
// Non-learned reference detectors: `analytic` (depth edges, a perception baseline), `oracle` (ground-truth
// masks, an upper bound for perception) and `random` (a lower bound). All three are registered by
// registerBuiltinDetectors(); their options come from DetectorConfig::params (keys as the field names).

#include <cstdint>
#include <map>
#include <random>
#include <string>

#include "graspbench/detector/detector.hpp"

namespace graspbench {

/// Options of the `analytic` detector (docs/detectors.md describes the algorithm). The gripper sizes
/// (max_opening, finger_pad, finger_clearance) come from a JawGeometry (kArm7Jaws here; fromParams() takes the
/// scene's, which the trial runner passes in DetectorConfig::jaws), unless params name them.
struct AnalyticOptions {
  /// Pixels higher than this above the support plane belong to objects, metres.
  double min_height = 0.008;
  /// Largest jaw opening of the gripper, metres.
  double max_opening = kArm7Jaws.max_opening;
  /// Added to the measured object extent across the closing line, metres; the rectangle's width is
  /// extent + margin and must not exceed max_opening.
  double margin = 0.01;
  /// Finger pad size along the jaw, metres; the rectangle's height.
  double finger_pad = kArm7Jaws.pad_length;
  /// Free space each finger needs beyond the object's edge to descend, metres (fingerClearance()).
  double finger_clearance = fingerClearance(kArm7Jaws);
  /// Antipodal test: the mean |cos| between the depth-edge normals at the two contacts and the closing
  /// line must reach this (0.94 ~ 20 degrees, a friction coefficient of about 0.36).
  double min_normal_alignment = 0.94;
  /// Number of closing directions tried over [0, pi).
  int angles = 24;
  /// Spacing of candidate centres inside each object region, pixels.
  int stride = 3;
  /// Object regions smaller than this are ignored, pixels.
  int min_region = 30;
  /// Most rectangles returned.
  int max_grasps = 20;
  /// Candidates whose centres are closer than this (pixels) and whose angles differ by less than 15
  /// degrees are suppressed in favour of the better one.
  double nms_radius = 8.0;
  /// Score weights (normalised to sum 1): clearance beside the jaws, alignment of the edge normals with
  /// the closing line, closeness to the region's centroid, flatness of the top along the closing line.
  double w_clearance = 0.35;
  double w_alignment = 0.35;
  double w_centrality = 0.15;
  double w_flatness = 0.15;
  /// RANSAC for the support plane when RgbdImage::table_depth is not given: iterations and inlier
  /// distance (metres). The draws use a fixed seed, so the detector is deterministic.
  int ransac_iterations = 200;
  double ransac_threshold = 0.004;

  /// A pad's thickness and 4 mm to spare, rounded to the micrometre (so arm7's is exactly 0.012), metres.
  static double fingerClearance(const JawGeometry& jaws);
  /// The gripper sizes from `jaws`, then `params` (e.g. {"max_opening", "0.085"}); throws std::invalid_argument
  /// naming the key and value.
  static AnalyticOptions fromParams(const std::map<std::string, std::string>& params,
                                    const JawGeometry& jaws = kArm7Jaws);
};

/// Options of the `oracle` detector (max_opening and finger_pad: as AnalyticOptions).
struct OracleOptions {
  double max_opening = kArm7Jaws.max_opening;  ///< Largest jaw opening, metres.
  double margin = 0.01;                        ///< Added to the object's narrow extent, metres.
  double finger_pad = kArm7Jaws.pad_length;    ///< Rectangle height, metres.
  int min_region = 10;                         ///< Mask blobs smaller than this (pixels) are ignored.
  static OracleOptions fromParams(const std::map<std::string, std::string>& params,
                                  const JawGeometry& jaws = kArm7Jaws);
};

/// Options of the `random` detector (max_opening and finger_pad: as AnalyticOptions).
struct RandomOptions {
  int count = 10;             ///< Rectangles per image.
  double min_opening = 0.01;  ///< Opening range, metres (converted with the depth at the centre).
  double max_opening = kArm7Jaws.max_opening;
  double finger_pad = kArm7Jaws.pad_length;  ///< Rectangle height, metres.
  /// Draw centres only among pixels above the table when RgbdImage::table_depth is given.
  bool above_table = true;
  static RandomOptions fromParams(const std::map<std::string, std::string>& params,
                                  const JawGeometry& jaws = kArm7Jaws);
};

/// Antipodal depth-edge detector: finds what stands above the support plane, casts closing lines
/// across it and keeps those whose ends are object boundaries within the stroke.
class AnalyticDetector : public Detector {
 public:
  explicit AnalyticDetector(AnalyticOptions options = {});
  std::vector<GraspRect> detect(const RgbdImage& image) override;
  std::string name() const override { return "analytic"; }
  const AnalyticOptions& options() const { return options_; }

  /// Height above the support plane in metres (CV_32F, H×W; NaN where depth is missing), from
  /// table_depth when given (height = table_depth − depth, a camera looking straight down) or from a
  /// RANSAC plane fitted to the deprojected depth.
  cv::Mat heightMap(const RgbdImage& image) const;

 private:
  AnalyticOptions options_;
};

/// Ground-truth detector: one rectangle per object blob in RgbdImage::mask, at its centroid, closing
/// across the blob's narrow side (cv::minAreaRect). Ranked by how well the object fits the stroke.
class OracleDetector : public Detector {
 public:
  explicit OracleDetector(OracleOptions options = {});
  std::vector<GraspRect> detect(const RgbdImage& image) override;
  std::string name() const override { return "oracle"; }
  bool usesGroundTruth() const override { return true; }

 private:
  OracleOptions options_;
};

/// Uniformly random rectangles with random confidences; deterministic for a seed.
class RandomDetector : public Detector {
 public:
  RandomDetector(RandomOptions options, unsigned long long seed);
  std::vector<GraspRect> detect(const RgbdImage& image) override;
  void reseed(unsigned long long seed) override { rng_.seed(seed); }
  std::string name() const override { return "random"; }

 private:
  double uniform();  // [0, 1), from the raw engine output so that results do not depend on the library
  RandomOptions options_;
  std::mt19937_64 rng_;
};

}  // namespace graspbench
