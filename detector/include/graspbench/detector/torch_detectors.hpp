#pragma once
// Detectors backed by libtorch: `dsgd` (see dsgd.hpp) and `torchscript` (GG-CNN / GR-ConvNet-style
// map-predicting models exported from PyTorch). Torch-free header.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "graspbench/detector/detector.hpp"

namespace graspbench {

/// Registers `dsgd` (DetectorConfig::model_path = a DSGD model file; params: rgn_threshold,
/// pgn_threshold, crop_size, pgn_candidates, rgn_candidates) and `torchscript`
/// (model_path = a TorchScript file; params in TorchScriptOptions) with DetectorRegistry.
void registerTorchDetectors();

/// How the `torchscript` detector feeds a model and reads its maps (docs/dsgd.md).
struct TorchScriptOptions {
  /// "depth": 1×1×S×S depth in metres minus its mean, clipped to [−1, 1] (GG-CNN);
  /// "rgbd": 1×4×S×S, that depth channel then RGB in [0, 1] minus its mean (GR-ConvNet);
  /// "rgb": 1×3×S×S, RGB in [0, 1] minus its mean.
  std::string input = "depth";
  int input_size = 300;          ///< Side of the centred square crop fed to the model, pixels (resized).
  std::optional<int> crop_size;  ///< Side of the centred crop from the camera image; unset = largest square.
  double width_scale = 150.0;    ///< Width map value × width_scale = opening width in network pixels.
  double jaw_ratio = 0.5;        ///< Rectangle height = jaw_ratio × width.
  double angle_sign = 1.0;       ///< −1 for models whose angle is measured with y up.
  double blur_sigma = 2.0;       ///< Gaussian blur of the quality map before peak finding, pixels; 0 = none.
  int peak_radius = 10;          ///< Non-maximum suppression radius, network pixels.
  double min_quality = 0.05;     ///< Peaks below this quality are dropped.
  int max_grasps = 20;           ///< Most rectangles returned.
  int threads = 0;               ///< Intra-op threads; 0 = all cores.
};

/// Builds TorchScriptOptions from DetectorConfig::params (keys = field names: input one of depth, rgbd, rgb;
/// input_size in [8, 4096]; crop_size in [1, 65536]; width_scale in [1e-6, 1e6]; jaw_ratio in [1e-3, 100];
/// angle_sign 1 or -1; blur_sigma in [0, 100]; peak_radius in [0, 4096]; min_quality in [0, 1]; max_grasps
/// in [1, 100000]); an unknown key or a bad value throws std::invalid_argument naming the key and value.
TorchScriptOptions torchScriptOptionsFromParams(const DetectorConfig& config);

/// Runs a TorchScript model whose forward(x) returns (quality, cos 2θ, sin 2θ, width) as a tuple or
/// list of 1×1×S×S tensors, or one 1×4×S×S tensor, and turns the maps into ranked rectangles.
class TorchScriptDetector : public Detector {
 public:
  /// Throws std::runtime_error naming the file if it cannot be loaded.
  TorchScriptDetector(const std::string& path, TorchScriptOptions options = {});
  ~TorchScriptDetector() override;
  std::vector<GraspRect> detect(const RgbdImage& image) override;
  std::string name() const override { return "torchscript"; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspbench
