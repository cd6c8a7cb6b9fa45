#pragma once
// Scoring a model on prepared validation images, shared by training (each epoch's validation, the final
// calibration) and by evaluateDsgd / calibrateDsgdModel (dsgd/evaluation.cpp).
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "dsgd/preprocess.hpp"
#include "graspbench/detector/dataset.hpp"
#include "graspbench/detector/dsgd.hpp"
#include "graspbench/detector/dsgd_training.hpp"
#include "graspbench/detector/metric.hpp"
#include "graspbench/detector/table_objects.hpp"

namespace graspbench::dsgd {

using Clock = std::chrono::steady_clock;

/// Wall time since `t0`, seconds.
inline double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// A validation image ready for the network: the cropped RGD and the mapping back to image pixels.
struct CachedView {
  cv::Mat rgd;
  CropTransform crop;
  std::vector<GraspRect> positives;  // image pixels
  std::string id;
  std::optional<ObjectRegions> regions;  // for the placement check; unset without intrinsics or with the check off
};

/// Every image of `d` decoded once and cropped as `config`'s network takes it, with the object regions the
/// placement check of `o` needs.
std::vector<CachedView> cacheViews(const Dataset& d, const CameraIntrinsics& intr, const DsgdConfig& config,
                                   const DsgdOptions& o);

/// Each branch's top grasp and the selection on every view, scored by `m`, and the inference time per image.
DsgdAccuracy scoreViews(DsgdModel& model, const std::vector<CachedView>& views, const DsgdOptions& o,
                        const MetricOptions& m);

/// Scores the views and stores in the model the thresholds calibrateDsgdThresholds chooses on them.
DsgdCalibration calibrateOnViews(DsgdModel& model, const std::vector<CachedView>& views, const DsgdOptions& o,
                                 const MetricOptions& m, double significance);

}  // namespace graspbench::dsgd
