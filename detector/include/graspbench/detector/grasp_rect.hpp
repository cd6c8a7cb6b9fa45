#pragma once
// The planar grasp rectangle shared by detectors, datasets, the metric and the trial runner.

#include <array>
#include <string>
#include <vector>

namespace graspbench {

/// A grasp in image space, as in the Cornell/Jacquard convention.
/// The two jaws close along the rectangle's `width` direction; `height` is the jaw (finger pad) size.
struct GraspRect {
  double x = 0.0;       ///< Centre column, pixels (0 = left edge of the first pixel's centre).
  double y = 0.0;       ///< Centre row, pixels (down is +y).
  double width = 0.0;   ///< Opening width along the closing direction, pixels.
  double height = 0.0;  ///< Jaw size, perpendicular to the closing direction, pixels.
  double angle =
      0.0;  ///< Closing direction in radians, from +x towards +y (image axes), any range; equivalent modulo pi.
  double confidence = 0.0;  ///< Detector score in [0, 1]; higher is better.
  std::string branch;       ///< Which detector branch produced it ("ggn", "pgn", "rgn", "analytic", ...).

  /// The four corners in order: the first two span the first jaw, the last two the second jaw.
  std::array<std::array<double, 2>, 4> corners() const;
  /// Builds a rectangle from four corners in the order `corners()` returns them
  /// (corners 0-1 and 2-3 are the jaw edges, 1-2 is the opening). This is NOT the order of
  /// Cornell's files: use fromCornellCorners() for those.
  static GraspRect fromCorners(const std::array<std::array<double, 2>, 4>& corners);

  /// The four corners in the order of Cornell's `cpos`/`cneg` files (x, y in pixels): edge 0→1 is the
  /// jaw opening (it spans `width` along `angle`), edge 1→2 is a jaw (finger pad) edge. This is the
  /// reading of the public GG-CNN / GR-ConvNet loaders (their `length` is |p1 − p0|).
  std::array<std::array<double, 2>, 4> cornellCorners() const;
  /// Inverse of cornellCorners(): width = |p1 − p0|, height = |p2 − p1|, angle = direction of p0→p1
  /// (image axes, y down), centre = mean of the four points. Confidence is left at 0.
  static GraspRect fromCornellCorners(const std::array<std::array<double, 2>, 4>& corners);
};

/// Angle difference in radians between two closing directions, modulo pi, in [0, pi/2].
double angleDifference(double a, double b);

/// Angle normalised into [0, pi) (closing directions are equivalent modulo pi).
double normalizeAngle(double angle);

/// Sorts by descending confidence; ties keep their order.
void sortByConfidence(std::vector<GraspRect>& grasps);

}  // namespace graspbench
