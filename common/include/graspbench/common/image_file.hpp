#pragma once
/// \file image_file.hpp
/// The one writer of a frame's image files, shared by `graspbench render` (sim's frame sets) and the exec
/// detector's requests (detector/), so that both write rgb.png and depth.tiff alike. Header-only: only targets
/// that use OpenCV include it, and graspbench_common itself does not link OpenCV.

#include <filesystem>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace graspbench {

/// Writes `image` in the format its extension names (PNG, TIFF, ...), as cv::imwrite does; a CV_32FC1 image in
/// a .tiff keeps its float values. Throws std::runtime_error naming the file when it cannot be written.
inline void writeImageFile(const std::filesystem::path& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path.string() + ": cannot write: " + e.what());
  }
  if (!ok) throw std::runtime_error(path.string() + ": cannot write");
}

/// Writes an 8-bit image in RGB channel order (CV_8UC3) stored BGR, as OpenCV writes and reads colour files.
inline void writeRgbImageFile(const std::filesystem::path& path, const cv::Mat& rgb) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  writeImageFile(path, bgr);
}

}  // namespace graspbench
