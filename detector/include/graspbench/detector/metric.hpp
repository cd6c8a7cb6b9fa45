#pragma once
// The rectangle metric used by Cornell/Jacquard grasp-detection papers: a predicted grasp is correct
// when its closing direction is within 30 degrees (modulo 180) of some ground-truth rectangle and
// their Jaccard index (intersection over union) exceeds 0.25. An image is correct when its top
// (most confident) prediction is.

#include <numbers>
#include <optional>
#include <vector>

#include "graspbench/detector/grasp_rect.hpp"

namespace graspbench {

/// How the Jaccard index of two rotated rectangles is computed.
enum class IouMode {
  /// Exact polygon areas: cv::rotatedRectangleIntersection + cv::contourArea.
  kExact,
  /// Pixel counting as in the public GG-CNN / GR-ConvNet evaluation (skimage.draw.polygon): a pixel
  /// (integer row r, column c) belongs to a rectangle when the point (c, r) is inside it or on its
  /// boundary; pixels with negative coordinates are dropped; ground-truth corners are rounded to whole
  /// pixels first, as those loaders do when reading Cornell files. See docs/datasets.md.
  kRasterised,
};

struct MetricOptions {
  /// A match needs an angle difference (modulo pi) strictly below this, radians. Default 30 degrees.
  double angle_threshold = std::numbers::pi / 6.0;
  /// A match needs a Jaccard index strictly above this (dimensionless). Default 0.25.
  double iou_threshold = 0.25;
  /// Exact polygon IoU by default; kRasterised reproduces published numbers.
  IouMode mode = IouMode::kExact;
  /// In kRasterised mode, round ground-truth corners to whole pixels (what GG-CNN's Cornell loader
  /// does). Default true.
  bool round_ground_truth_corners = true;
};

/// Jaccard index of two rotated rectangles from exact polygon areas, in [0, 1]. 0 when the union has
/// zero area (two degenerate rectangles).
double jaccardExact(const GraspRect& a, const GraspRect& b);

/// Jaccard index from rasterised pixel sets (skimage.draw.polygon rule, see IouMode::kRasterised);
/// corners are used as given (no rounding). 0 when neither rectangle covers a pixel.
double jaccardRasterised(const GraspRect& a, const GraspRect& b);

/// Pixel centres (column, row) covered by a rectangle under the skimage.draw.polygon rule.
std::vector<std::array<int, 2>> rasterisePixels(const GraspRect& rect);

/// Jaccard index of a prediction against one ground-truth rectangle under `options` (mode and the
/// ground-truth rounding; the angle threshold is not applied here).
double jaccard(const GraspRect& prediction, const GraspRect& ground_truth, const MetricOptions& options = {});

/// True when `prediction` matches at least one rectangle of `ground_truth` (angle and IoU tests).
bool graspCorrect(const GraspRect& prediction, const std::vector<GraspRect>& ground_truth,
                  const MetricOptions& options = {});

/// Largest IoU between `prediction` and the ground-truth rectangles whose angle is within the
/// threshold; std::nullopt when none passes the angle test.
std::optional<double> bestIou(const GraspRect& prediction, const std::vector<GraspRect>& ground_truth,
                              const MetricOptions& options = {});

/// True when the most confident prediction (the first after a stable sort by confidence) is correct;
/// false for an empty prediction list.
bool imageCorrect(const std::vector<GraspRect>& predictions, const std::vector<GraspRect>& ground_truth,
                  const MetricOptions& options = {});

}  // namespace graspbench
