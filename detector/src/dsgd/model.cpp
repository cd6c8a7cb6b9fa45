// DsgdModel (creation, the model file, inference) and DsgdDetector.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <torch/script.h>

#include "dsgd/model_impl.hpp"
#include "dsgd/networks.hpp"
#include "dsgd/preprocess.hpp"
#include "graspbench/detector/dsgd.hpp"
#include "graspbench/detector/dsgd_model_file.hpp"
#include "graspbench/common/fnv1a.hpp"
#include "graspbench/common/random.hpp"
#include "graspbench/detector/params.hpp"
#include "graspbench/detector/torch_detectors.hpp"

namespace graspbench {
using namespace dsgd;
using torch::indexing::Slice;

namespace {

std::string shapeString(const torch::Tensor& t) {
  std::ostringstream s;
  s << t.sizes();
  return s.str();
}

}  // namespace

// ================================================================ model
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
  if (part == "ggpn") m = impl_->net->ggpn.get();
  else if (part == "gen") m = impl_->net->gen.get();
  else if (part == "pgn") m = impl_->net->pgn.get();
  else if (part == "rgn") m = impl_->net->rgn.get();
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

void DsgdModel::save(const std::string& path) const {
  c10::Dict<std::string, at::Tensor> weights;
  for (const auto& p : impl_->net->named_parameters(true)) weights.insert(p.key(), p.value().detach().cpu());
  for (const auto& b : impl_->net->named_buffers(true)) weights.insert(b.key(), b.value().detach().cpu());
  const std::vector<char> bytes = torch::pickle_save(c10::IValue(weights));
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << kDsgdModelMagic << '\n' << dsgdModelFileHeader(impl_->config, bytes) << '\n';
  out.write(bytes.data(), std::streamsize(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

DsgdModel DsgdModel::load(const std::string& path) {
  DsgdModelFile file = readDsgdModelFile(path);
  const DsgdConfig& config = file.config;
  const std::vector<char>& bytes = file.weights;
  c10::IValue value;
  try {
    value = torch::pickle_load(bytes);
  } catch (const c10::Error& e) {
    const std::string what = e.what();
    throw std::runtime_error(path + ": weights: cannot decode (" + what.substr(0, what.find('\n')) + ")");
  }
  if (!value.isGenericDict()) throw std::runtime_error(path + ": weights: expected a name -> tensor dictionary");
  std::map<std::string, at::Tensor> stored;
  for (const auto& e : value.toGenericDict()) {
    if (!e.key().isString() || !e.value().isTensor())
      throw std::runtime_error(path + ": weights: expected a name -> tensor dictionary");
    stored[e.key().toStringRef()] = e.value().toTensor();
  }
  DsgdModel model(std::make_unique<Impl>(config));
  torch::NoGradGuard guard;
  size_t used = 0;
  auto assign = [&](const std::string& name, torch::Tensor& dst) {
    auto it = stored.find(name);
    if (it == stored.end())
      throw std::runtime_error(path + ": weights: '" + name + "' missing (configuration '" + config.name + "' needs it)");
    if (it->second.sizes() != dst.sizes())
      throw std::runtime_error(path + ": weights: '" + name + "': expected shape " + shapeString(dst) +
                               " for configuration '" + config.name + "', got " + shapeString(it->second));
    if (it->second.scalar_type() != dst.scalar_type())
      throw std::runtime_error(path + ": weights: '" + name + "': expected dtype " + std::string(c10::toString(dst.scalar_type())) +
                               ", got " + c10::toString(it->second.scalar_type()));
    dst.copy_(it->second);
    ++used;
  };
  for (auto& p : model.impl_->net->named_parameters(true)) assign(p.key(), p.value());
  for (auto& b : model.impl_->net->named_buffers(true)) assign(b.key(), b.value());
  if (used != stored.size()) {
    std::string extra;
    auto params = model.impl_->net->named_parameters(true);
    auto buffers = model.impl_->net->named_buffers(true);
    for (const auto& [name, t] : stored)
      if (!params.contains(name) && !buffers.contains(name)) { extra = name; break; }
    throw std::runtime_error(path + ": weights: '" + extra + "' is not part of configuration '" + config.name + "'");
  }
  return model;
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

DsgdResult DsgdModel::Impl::infer(const torch::Tensor& x, const DsgdOptions& o) {
  torch::NoGradGuard guard;
  net->eval();
  const int s = config.input_size, bins = config.angle_bins;
  DsgdResult res;

  // GGN: GGPN's rectangle, scored by the GEN on the grasp image.
  auto g = net->ggpn->forward(x);
  auto box = g[0][0].to(torch::kCPU).contiguous();
  GraspRect global = boxToRect(box.data_ptr<float>(), dsgd_loss::binAngle(int(g[1][0].argmax().item<int64_t>()), bins), s);
  auto rho_g = torch::softmax(net->gen->forward(graspImage(x, {global}, config))[0], 1);
  global.confidence = rho_g[0][1].item<double>();
  global.branch = "ggn";
  res.ggn.push_back(global);

  // PGN: local maxima of M_xy, each with the w, h, θ at its pixel.
  auto p = net->pgn->forward(x);
  auto q = torch::sigmoid(p.xy[0][0]);
  const int rad = o.pgn_peak_radius > 0 ? o.pgn_peak_radius : std::max(1, s / 32);
  auto pooled = torch::max_pool2d(q.unsqueeze(0).unsqueeze(0), {2 * rad + 1, 2 * rad + 1}, {1, 1}, {rad, rad})[0][0];
  auto peaks = torch::where(q >= pooled, q, torch::zeros_like(q)).flatten();
  const int64_t n_peaks = std::min<int64_t>(o.pgn_candidates, peaks.size(0));
  auto [vals, idx] = peaks.topk(n_peaks);
  vals = vals.cpu(), idx = idx.cpu();
  auto mw = p.w[0][0].cpu(), mh = p.h[0][0].cpu();
  torch::Tensor mt, mv;  // M_θ's bin per pixel, or its (cos 2θ, sin 2θ)
  if (p.theta.defined()) mt = p.theta[0].argmax(0).cpu();
  else mv = p.theta_vector[0].cpu();
  for (int64_t i = 0; i < n_peaks; ++i) {
    const float v = vals[i].item<float>();
    if (!(v > 0.0f)) break;
    const int64_t k = idx[i].item<int64_t>(), r = k / s, c = k % s;
    GraspRect g2;
    g2.x = double(c), g2.y = double(r);
    g2.width = std::abs(mw[r][c].item<double>()) * s;
    g2.height = std::abs(mh[r][c].item<double>()) * s;
    g2.angle = mt.defined() ? dsgd_loss::binAngle(int(mt[r][c].item<int64_t>()), bins)
                            : normalizeAngle(0.5 * std::atan2(mv[1][r][c].item<double>(), mv[0][r][c].item<double>()));
    g2.confidence = v;
    g2.branch = "pgn";
    res.pgn.push_back(g2);
  }

  // RGN: SRN proposals -> RGPN's graspable-class grasp per region, ranked by ρ_r.
  auto f = net->rgn->base(x);
  auto srn = net->rgn->srn(f);
  auto [boxes, probs] = proposals(config, srn, anchorsFor(f.size(2), f.size(3)), 0, config.regions);
  if (boxes.size(0) > 0) {
    auto rois = torch::cat({torch::zeros({boxes.size(0), 1}, boxes.options()), boxes}, 1);
    auto r = net->rgn->rgpn(f, rois);
    auto rho = torch::softmax(r.rho, 1).select(1, 1).cpu();
    auto rect = regionGrasp(boxes, r.box.select(1, 1)).cpu().contiguous();
    auto theta = r.theta.select(1, 1).argmax(1).cpu();
    auto ra = rect.accessor<float, 2>();
    for (int64_t i = 0; i < boxes.size(0); ++i) {
      GraspRect g3;
      g3.x = ra[i][0], g3.y = ra[i][1], g3.width = std::abs(ra[i][2]), g3.height = std::abs(ra[i][3]);
      g3.angle = dsgd_loss::binAngle(int(theta[i].item<int64_t>()), bins);
      g3.confidence = rho[i].item<double>();
      g3.branch = "rgn";
      res.rgn.push_back(g3);
    }
    sortByConfidence(res.rgn);
    if (int(res.rgn.size()) > o.rgn_candidates) res.rgn.resize(size_t(std::max(0, o.rgn_candidates)));
  }

  const auto [rgn_threshold, pgn_threshold] = dsgdSelectionThresholds(config, o);
  res.selected_branch = selectDsgdBranch(res.ggn, res.pgn, res.rgn, rgn_threshold, pgn_threshold);
  if (res.selected_branch == "rgn") res.selected = res.rgn.front();
  else if (res.selected_branch == "pgn") res.selected = res.pgn.front();
  else if (res.selected_branch == "ggn") res.selected = res.ggn.front();
  return res;
}

DsgdResult DsgdModel::inferRgd(const cv::Mat& rgd, const DsgdOptions& options) {
  return impl_->infer(toInput({rgd}, impl_->config).to(impl_->device), options);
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
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / std::max(1, repeats);
}

// ================================================================ detector
DsgdDetector::DsgdDetector(DsgdModel model, DsgdOptions options) : model_(std::move(model)), options_(options) {
  for (const auto& [name, value] : {std::pair{"rgn_threshold", options_.rgn_threshold}, {"pgn_threshold", options_.pgn_threshold}})
    if (value && !(*value >= 0 && *value <= 1))
      throw std::invalid_argument(std::string("dsgd: ") + name + ": expected in [0, 1], got " + std::to_string(*value));
  if (options_.pgn_candidates < 1) throw std::invalid_argument("dsgd: pgn_candidates: expected >= 1, got " + std::to_string(options_.pgn_candidates));
  if (options_.rgn_candidates < 1) throw std::invalid_argument("dsgd: rgn_candidates: expected >= 1, got " + std::to_string(options_.rgn_candidates));
  const int threads = options_.threads > 0 ? options_.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  torch::set_num_threads(threads);
  limitBlasThreads();
  if (options_.allow_cuda && torch::cuda::is_available()) model_.impl_->toDevice(torch::kCUDA);
}

DsgdResult DsgdDetector::detectAll(const RgbdImage& image) {
  const int s = model_.config().input_size;
  const cv::Mat rgd = makeRgdImage(image.rgb, image.depth);
  const CropTransform t =
      squareCrop(rgd.cols, rgd.rows, s, options_.crop_size.value_or(dsgdCropSide(model_.config(), rgd.cols, rgd.rows)));
  DsgdResult r = model_.inferRgd(applyCrop(rgd, t, s), options_);
  for (auto* list : {&r.ggn, &r.pgn, &r.rgn})
    for (auto& g : *list) g = t.toOriginal(g);
  if (!r.selected_branch.empty()) r.selected = t.toOriginal(r.selected);
  return r;
}

std::vector<GraspRect> DsgdDetector::detect(const RgbdImage& image) {
  DsgdResult r = detectAll(image);
  std::vector<GraspRect> rest;
  for (const auto* list : {&r.rgn, &r.pgn, &r.ggn})
    for (size_t i = 0; i < list->size(); ++i)
      if (!(i == 0 && !list->empty() && list->front().branch == r.selected_branch)) rest.push_back((*list)[i]);
  sortByConfidence(rest);
  std::vector<GraspRect> out;
  if (!r.selected_branch.empty()) out.push_back(r.selected);
  out.insert(out.end(), rest.begin(), rest.end());
  return out;
}

}  // namespace graspbench
