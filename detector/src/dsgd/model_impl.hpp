#pragma once
// DsgdModel's state (private: only detector/src/dsgd/ includes torch), shared by the sources of the
// model and by DsgdTrainer, a friend of DsgdModel that trains these networks in place.
#include <torch/torch.h>

#include "dsgd/networks.hpp"
#include "graspbench/detector/dsgd.hpp"

namespace graspbench {

struct DsgdModel::Impl {
  DsgdConfig config;
  dsgd::DsgdNet net{nullptr};
  torch::Device device = torch::kCPU;
  torch::Tensor anchors;  // for input_size, on `device`

  explicit Impl(const DsgdConfig& c) : config(c), net(c) {}

  torch::Tensor anchorsFor(int64_t h, int64_t w) {
    if (!anchors.defined() || anchors.size(0) != h * w * net->rgn->anchors)
      anchors = dsgd::makeAnchors(config, h, w, 16.0).to(device);
    return anchors;
  }

  void toDevice(torch::Device d) {
    device = d;
    net->to(d);
    anchors = torch::Tensor();
  }

  /// The three branches' grasps and the selection for one input. With `cascade`, a branch runs only where the
  /// ones above it in the hierarchy (RGN, then PGN) did not decide, and the lists it would have filled stay empty.
  DsgdResult infer(const torch::Tensor& x, const DsgdOptions& o, bool cascade);
  std::vector<GraspRect> rgnGrasps(const torch::Tensor& x, const DsgdOptions& o);
};

}  // namespace graspbench
