// DsgdModel: creation, selection thresholds, the networks' sizes and output shapes, and the timing of the
// base networks. The model file is read and written in dsgd/model_file.cpp, inference is in dsgd/inference.cpp.
#include <algorithm>
#include <chrono>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "dsgd/model_impl.hpp"
#include "dsgd/networks.hpp"
#include "graspbench/detector/dsgd.hpp"

namespace graspbench {
using namespace dsgd;

DsgdModel::DsgdModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DsgdModel::DsgdModel(DsgdModel&&) noexcept = default;
DsgdModel& DsgdModel::operator=(DsgdModel&&) noexcept = default;
DsgdModel::~DsgdModel() = default;

DsgdModel DsgdModel::create(const DsgdConfig& config, unsigned long long seed) {
  config.validate();
  torch::manual_seed(seed);
  return DsgdModel(std::make_unique<Impl>(config));
}

const DsgdConfig& DsgdModel::config() const { return impl_->config; }

void DsgdModel::setSelectionThresholds(double rgn_threshold, double pgn_threshold) {
  DsgdConfig c = impl_->config;
  c.rgn_threshold = rgn_threshold, c.pgn_threshold = pgn_threshold;
  c.validate("dsgd model");
  impl_->config = c;
}

std::int64_t DsgdModel::parameterCount(const std::string& part) const {
  torch::nn::Module* m = impl_->net.get();
  if (part == "ggpn")
    m = impl_->net->ggpn.get();
  else if (part == "gen")
    m = impl_->net->gen.get();
  else if (part == "pgn")
    m = impl_->net->pgn.get();
  else if (part == "rgn")
    m = impl_->net->rgn.get();
  else if (!part.empty())
    throw std::invalid_argument("parameterCount: part: expected '', ggpn, gen, pgn or rgn, got '" + part + "'");
  std::int64_t n = 0;
  for (const auto& p : m->parameters()) n += p.numel();
  return n;
}

double DsgdModel::baseNetworkMacs() const {
  const int s = impl_->config.input_size;
  auto& n = impl_->net;
  return n->ggpn->base->macs(s) + n->gen->base->macs(s) + n->pgn->base->macs(s) + n->rgn->base->macs(s);
}

std::map<std::string, std::vector<std::int64_t>> DsgdModel::outputShapes(int batch, int input_size) {
  DsgdConfig c = impl_->config;
  if (input_size > 0) c.input_size = input_size;
  c.validate("outputShapes");
  torch::NoGradGuard guard;
  auto& net = impl_->net;
  // Batch statistics (train-mode batch norm) keep an untrained deep network's activations finite on
  // random input; the running statistics are restored afterwards.
  std::vector<torch::Tensor> saved;
  for (const auto& b : net->buffers(true)) saved.push_back(b.clone());
  net->train();
  auto x = torch::randn({batch, 3, c.input_size, c.input_size}, torch::TensorOptions().device(impl_->device));
  std::map<std::string, std::vector<std::int64_t>> out;
  auto put = [&](const std::string& k, const torch::Tensor& t) { out[k] = t.sizes().vec(); };
  auto g = net->ggpn->forward(x);
  put("ggpn.box", g[0]);
  put("ggpn.theta", g[1]);
  put("gen.rho", net->gen->forward(x)[0]);
  auto p = net->pgn->forward(x);
  put("pgn.xy", p.xy), put("pgn.w", p.w), put("pgn.h", p.h);
  if (p.theta.defined()) put("pgn.theta", p.theta);
  if (p.theta_vector.defined()) put("pgn.theta_vector", p.theta_vector);
  auto f = net->rgn->base(x);
  auto srn = net->rgn->srn(f);
  put("srn.scores", srn.scores), put("srn.deltas", srn.deltas);
  auto anchors = makeAnchors(c, f.size(2), f.size(3), 16.0).to(impl_->device);
  std::vector<torch::Tensor> rois;
  for (int64_t b = 0; b < batch; ++b) {
    auto boxes = proposals(c, srn, anchors, b, c.regions).first;
    rois.push_back(torch::cat({torch::full({boxes.size(0), 1}, double(b), boxes.options()), boxes}, 1));
  }
  auto r = net->rgn->rgpn(f, torch::cat(rois));
  put("rgpn.box", r.box), put("rgpn.theta", r.theta), put("rgpn.rho", r.rho), put("rgpn.seg", r.seg);
  auto buffers = net->buffers(true);
  for (size_t i = 0; i < buffers.size(); ++i) buffers[i].copy_(saved[i]);
  net->eval();
  return out;
}

double DsgdModel::timeBaseForwardMs(int repeats) {
  torch::NoGradGuard guard;
  auto& n = impl_->net;
  n->eval();
  const int s = impl_->config.input_size;
  auto x = torch::randn({1, 3, s, s}, torch::TensorOptions().device(impl_->device));
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < repeats; ++i) {
    n->ggpn->base(x), n->gen->base(x), n->pgn->base(x), n->rgn->base(x);
  }
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
         std::max(1, repeats);
}

}  // namespace graspbench
