#include "graspbench/detector/depth_fill.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>
#include <stdexcept>
#include <string>

namespace graspbench {

namespace {
// cv::inpaint's float path rounds to whole units, so depth goes through 16-bit fixed point instead.
constexpr double kStepsPerMetre = 10000.0;  // 0.1 mm
}  // namespace

cv::Mat inpaintMissingDepth(const cv::Mat& depth_m, const DepthInpaintOptions& options) {
  if (depth_m.empty() || depth_m.type() != CV_32FC1)
    throw std::invalid_argument("inpaintMissingDepth: depth: expected a non-empty CV_32FC1 image, got OpenCV type " +
                                std::to_string(depth_m.type()) + " of " + std::to_string(depth_m.cols) + "x" +
                                std::to_string(depth_m.rows));
  if (!(std::isfinite(options.radius_px) && options.radius_px > 0))
    throw std::invalid_argument("inpaintMissingDepth: radius_px: expected > 0, got " +
                                std::to_string(options.radius_px));
  cv::Mat finite;
  cv::compare(depth_m, depth_m, finite, cv::CMP_EQ);  // false for NaN
  const cv::Mat valid = (depth_m > 0.0f) & finite;
  const int valid_count = cv::countNonZero(valid);
  cv::Mat out = depth_m.clone();
  if (valid_count == 0 || valid_count == static_cast<int>(depth_m.total())) return out;
  const cv::Mat holes = ~valid;
  out.setTo(0.0f, holes);  // NaN and negatives become plain holes

  cv::Mat fixed, padded_fixed, padded_holes, filled;
  out.convertTo(fixed, CV_16UC1, kStepsPerMetre);  // saturates at 65535 steps
  cv::copyMakeBorder(fixed, padded_fixed, 1, 1, 1, 1, cv::BORDER_REPLICATE);
  cv::copyMakeBorder(holes, padded_holes, 1, 1, 1, 1, cv::BORDER_REPLICATE);
  cv::inpaint(padded_fixed, padded_holes, filled, options.radius_px, cv::INPAINT_TELEA);
  cv::Mat metres;
  filled(cv::Rect(1, 1, depth_m.cols, depth_m.rows)).convertTo(metres, CV_32FC1, 1.0 / kStepsPerMetre);
  metres.copyTo(out, holes);  // valid pixels keep their exact values
  return out;
}

}  // namespace graspbench
