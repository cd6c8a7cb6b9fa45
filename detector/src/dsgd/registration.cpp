// The `dsgd` and `torchscript` entries of the detector registry and the readers of their params.
#include <memory>
#include <stdexcept>
#include <string>

#include "graspbench/detector/dsgd.hpp"
#include "graspbench/detector/params.hpp"
#include "graspbench/detector/torch_detectors.hpp"

namespace graspbench {

TorchScriptOptions torchScriptOptionsFromParams(const DetectorConfig& c) {
  TorchScriptOptions o;
  ParamReader r("torchscript", c.params);
  r.choice("input", o.input, {"depth", "rgbd", "rgb"});
  r.integer("input_size", o.input_size, 8, 4096);
  r.integer("crop_size", o.crop_size, 1, 1 << 16);
  r.number("width_scale", o.width_scale, 1e-6, 1e6);
  r.number("jaw_ratio", o.jaw_ratio, 1e-3, 100.0);
  r.number("angle_sign", o.angle_sign, -1.0, 1.0);
  r.number("blur_sigma", o.blur_sigma, 0.0, 100.0);
  r.integer("peak_radius", o.peak_radius, 0, 4096);
  r.number("min_quality", o.min_quality, 0.0, 1.0);
  r.integer("max_grasps", o.max_grasps, 1, 100000);
  r.finish();
  if (o.angle_sign != 1.0 && o.angle_sign != -1.0)
    throw std::invalid_argument("detector 'torchscript': params.angle_sign: expected 1 or -1, got " +
                                c.params.at("angle_sign"));
  o.threads = c.threads;
  return o;
}

DsgdOptions dsgdOptionsFromParams(const DetectorConfig& c) {
  DsgdOptions o;
  ParamReader r("dsgd", c.params);
  r.number("rgn_threshold", o.rgn_threshold, 0.0, 1.0);
  r.number("pgn_threshold", o.pgn_threshold, 0.0, 1.0);
  r.integer("crop_size", o.crop_size, 1, 1 << 16);
  r.integer("pgn_candidates", o.pgn_candidates, 1, 100000);
  r.integer("rgn_candidates", o.rgn_candidates, 1, 100000);
  r.boolean("cascade", o.cascade);
  r.integer("placement_candidates", o.placement_candidates, 0, 100000);
  r.number("placement_min_elongation", o.placement_min_elongation, 1.0, 1000.0);
  r.number("placement_max_end_offset", o.placement_max_end_offset, 0.0, 10.0);
  r.number("placement_min_height", o.placement_min_height, 0.0, 1.0);
  r.finish();
  o.threads = c.threads;
  return o;
}

void registerTorchDetectors() {
  auto& reg = DetectorRegistry::instance();
  reg.add(
      "dsgd",
      "DSGD: DenseNet global/pixel/region grasp networks with confidence-switched selection (model_path = .dsgd file)",
      [](const DetectorConfig& c) -> std::unique_ptr<Detector> {
        if (c.model_path.empty()) throw std::invalid_argument("dsgd: model_path: required (a DSGD model file)");
        const DsgdOptions o = dsgdOptionsFromParams(c);
        return std::make_unique<DsgdDetector>(DsgdModel::load(c.model_path), o);
      });
  reg.add("torchscript", "TorchScript model predicting quality/cos2θ/sin2θ/width maps (GG-CNN, GR-ConvNet exports)",
          [](const DetectorConfig& c) -> std::unique_ptr<Detector> {
            if (c.model_path.empty())
              throw std::invalid_argument("torchscript: model_path: required (a TorchScript file)");
            return std::make_unique<TorchScriptDetector>(c.model_path, torchScriptOptionsFromParams(c));
          });
}

}  // namespace graspbench
