#pragma once
/// \file frame.hpp
/// One rendered (or recorded) RGB-D frame: three pixel-aligned images and the camera that took them.

#include <opencv2/core.hpp>

#include "graspbench/render/camera.hpp"

namespace graspbench::sim {

/// Three aligned images of camera.height × camera.width pixels, row 0 at the top (OpenCV order).
struct Frame {
  cv::Mat rgb;           ///< H×W CV_8UC3, channels in R, G, B order (convert to BGR before cv::imwrite)
  cv::Mat depth;         ///< H×W CV_32FC1, metres along the optical axis, 0 where nothing was hit or depth is missing
  cv::Mat mask;          ///< H×W CV_16UC1 instance ids (DrawItem::instance_id), 0 = background; may be empty when read
                         ///< from files that have no mask
  PinholeCamera camera;  ///< intrinsics and pose of the camera in the world
};

}  // namespace graspbench::sim
