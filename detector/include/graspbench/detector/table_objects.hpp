#pragma once
/// \file table_objects.hpp
/// What a depth image shows on the table: the height of every pixel above the support plane, the pixels that
/// belong to objects, and where a grasp lies along the object under it. The analytic baseline finds its object
/// regions with these functions; DSGD's placement check (docs/dsgd.md) reads a grasp's place along its object.

#include <vector>

#include <opencv2/core.hpp>

#include "graspbench/detector/detector.hpp"

namespace graspbench {

/// How the support plane is found when RgbdImage::table_depth is not given.
struct SupportPlaneOptions {
  int ransac_iterations = 200;      ///< RANSAC draws of three points (a fixed seed: the result is deterministic)
  double ransac_threshold = 0.004;  ///< inlier distance from the plane, metres
};

/// Height above the support plane in metres (CV_32F, H×W; NaN where depth is missing), from
/// RgbdImage::table_depth when given (height = table_depth − depth, a camera looking straight down) or from a
/// RANSAC plane fitted to the deprojected depth, refitted by least squares on its inliers. Throws
/// std::invalid_argument for an empty or non-CV_32FC1 depth or non-positive focal lengths, naming `who`.
cv::Mat heightAboveSupport(const RgbdImage& image, const SupportPlaneOptions& options = {},
                           const std::string& who = "table_objects");

/// Object pixels (CV_8U, 255 on objects): height above `min_height` metres, opened by a 3×3 square so single
/// noisy pixels drop out, plus the missing pixels that a 3×3 closing covers (sensor dropouts inside an object
/// would otherwise cut it apart; closing everything would bridge narrow gaps between objects).
cv::Mat objectMask(const cv::Mat& height, double min_height);

/// Where a grasp's centre lies on the object region under it.
struct GraspPlacement {
  bool on_object = false;  ///< an object region lies within the search radius of the centre
  /// √(λ₁/λ₂) of the region's pixel spread along its principal axes: 1 for a disc or square, about 6 for a
  /// hammer lying flat.
  double elongation = 0;
  /// Offset of the centre from the region's centroid along its long axis, as a fraction of the region's
  /// longer reach from the centroid along that axis: 0 at the centroid, 1 at the far tip. (One scale for both
  /// sides: a hammer's centroid sits towards its head, so its handle's end reads near 1, its head well below.)
  double end_offset = 0;
};

/// The 8-connected object regions of an object mask, with each region's centroid and principal axis computed
/// when first asked for.
class ObjectRegions {
 public:
  /// `mask`: CV_8U, nonzero on objects (objectMask()). Throws std::invalid_argument for another type.
  explicit ObjectRegions(const cv::Mat& mask);
  int count() const { return count_; }  ///< regions, the background excluded
  /// The region under (x, y) in image pixels, else the nearest one within `search_radius_px`; placement of that
  /// region, or on_object = false when there is none.
  GraspPlacement placement(double x, double y, int search_radius_px) const;

 private:
  struct Shape {
    bool known = false;
    double cx = 0, cy = 0, ax = 1, ay = 0;  // centroid and unit long axis
    double elongation = 1;
    double reach = 1;  // farthest region pixel from the centroid along the axis, pixels
  };
  const Shape& shape(int label) const;
  int labelNear(int u, int v, int radius) const;

  cv::Mat labels_, stats_;  // stats_: cv::connectedComponentsWithStats's, for each region's bounding box
  int count_ = 0;
  mutable std::vector<Shape> shapes_;
};

}  // namespace graspbench
