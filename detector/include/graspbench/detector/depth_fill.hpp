#pragma once
/// \file depth_fill.hpp
/// Filling missing depth (0 or NaN) for detectors that need a dense depth map.

#include <opencv2/core.hpp>

namespace graspbench {

/// How inpaintMissingDepth fills holes: OpenCV's inpainting, as the public GG-CNN pipeline fills Kinect depth,
/// with Telea's fast-marching method. (OpenCV 4.6's Navier–Stokes variant returns zeros in the holes of 16-bit
/// and float images, so it is not offered.)
struct DepthInpaintOptions {
  double radius_px = 1.0;  ///< neighbourhood each filled pixel is estimated from, px (> 0)
};

/// A copy of `depth_m` (CV_32FC1, metres) with every missing pixel (≤ 0 or not finite) filled from its
/// surroundings by cv::inpaint; valid pixels keep their exact values. The fill works on depth in 0.1 mm steps
/// (so filled values are multiples of 0.1 mm, and depth beyond 6.5535 m is read as 6.5535 m), on the image padded
/// by one replicated pixel, so holes touching the border have neighbours. Its cost grows with the number of
/// separate holes: a few ms for the edge and shadow holes of a table-top frame. A map with no valid pixel comes
/// back unchanged (all 0). Throws std::invalid_argument for an empty image or another type, naming it.
cv::Mat inpaintMissingDepth(const cv::Mat& depth_m, const DepthInpaintOptions& options = {});

}  // namespace graspbench
