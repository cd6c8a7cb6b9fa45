#pragma once
// Camera image -> square network input and back (torch-free, shared by `dsgd` and `torchscript`).
#include <optional>

#include <opencv2/core.hpp>

#include "graspbench/detector/grasp_rect.hpp"

namespace graspbench::dsgd {

/// Maps network pixels (square input of side `input_size`) to original image pixels:
/// original = offset + network · scale (uniform scale, so angles are unchanged).
struct CropTransform {
  double scale = 1.0;
  double offset_x = 0.0;
  double offset_y = 0.0;
  GraspRect toOriginal(GraspRect r) const;
  GraspRect toNetwork(GraspRect r) const;
};

/// The centred square of side `crop_size` (default: min(H, W)) of an H×W image, resized to
/// input_size × input_size. Throws std::invalid_argument if the crop does not fit in the image.
CropTransform squareCrop(int width, int height, int input_size, std::optional<int> crop_size);

/// Applies a CropTransform to an image (INTER_AREA when shrinking, INTER_LINEAR otherwise;
/// `nearest` for label images).
cv::Mat applyCrop(const cv::Mat& image, const CropTransform& t, int input_size, bool nearest = false);

/// Sets OpenBLAS's own thread pool to one thread when OpenBLAS provides libblas (looked up at run time,
/// so other BLAS builds are left alone). libtorch parallelises operators itself; OpenBLAS threads on top
/// oversubscribe the cores (docs/results/2026-12-14-dsgd-inference-cost.md has the measurement). Returns true if OpenBLAS was found.
bool limitBlasThreads();

}  // namespace graspbench::dsgd
