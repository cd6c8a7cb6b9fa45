// DSGD inference: the GGN, PGN and RGN grasps of one network input and the confidence-switched
// selection among them; DsgdDetector runs it on camera images (crop, infer, back to image pixels).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "dsgd/denormals.hpp"
#include "dsgd/model_impl.hpp"
#include "dsgd/networks.hpp"
#include "dsgd/preprocess.hpp"
#include "graspbench/common/cores.hpp"
#include "graspbench/detector/dsgd.hpp"
#include "graspbench/detector/table_objects.hpp"

namespace graspbench {
using namespace dsgd;

namespace {
/// GGN: GGPN's rectangle, scored by the GEN on the grasp image.
std::vector<GraspRect> ggnGrasps(DsgdNet& net, const DsgdConfig& config, const torch::Tensor& x) {
  const int s = config.input_size, bins = config.angle_bins;
  auto g = net->ggpn->forward(x);
  auto box = g[0][0].to(torch::kCPU).contiguous();
  GraspRect global =
      boxToRect(box.data_ptr<float>(), dsgd_loss::binAngle(int(g[1][0].argmax().item<int64_t>()), bins), s);
  auto rho_g = torch::softmax(net->gen->forward(graspImage(x, {global}, config))[0], 1);
  global.confidence = rho_g[0][1].item<double>();
  global.branch = "ggn";
  return {global};
}

/// PGN: local maxima of M_xy, each with the w, h, θ at its pixel.
std::vector<GraspRect> pgnGrasps(DsgdNet& net, const DsgdConfig& config, const torch::Tensor& x, const DsgdOptions& o) {
  const int s = config.input_size, bins = config.angle_bins;
  std::vector<GraspRect> out;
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
  if (p.theta.defined())
    mt = p.theta[0].argmax(0).cpu();
  else
    mv = p.theta_vector[0].cpu();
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
    out.push_back(g2);
  }
  return out;
}

/// DsgdOptions' placement check, on the object regions of the image's depth (applyPlacementCheck).
void checkPlacement(DsgdResult& r, const RgbdImage& image, const DsgdOptions& o) {
  if (!placementCheckRuns(o, image.intrinsics)) return;
  applyPlacementCheck(r, ObjectRegions(objectMask(heightAboveSupport(image, {}, "dsgd"), o.placement_min_height)), o);
}
}  // namespace

/// RGN: SRN proposals -> RGPN's graspable-class grasp per region, ranked by ρ_r.
std::vector<GraspRect> DsgdModel::Impl::rgnGrasps(const torch::Tensor& x, const DsgdOptions& o) {
  const int bins = config.angle_bins;
  std::vector<GraspRect> out;
  auto f = net->rgn->base(x);
  auto srn = net->rgn->srn(f);
  auto [boxes, probs] = proposals(config, srn, anchorsFor(f.size(2), f.size(3)), 0, config.regions);
  if (boxes.size(0) == 0) return out;
  auto rois = torch::cat({torch::zeros({boxes.size(0), 1}, boxes.options()), boxes}, 1);
  auto r = net->rgn->rgpn(f, rois, /*with_segmentation=*/false);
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
    out.push_back(g3);
  }
  sortByConfidence(out);
  if (int(out.size()) > o.rgn_candidates) out.resize(size_t(std::max(0, o.rgn_candidates)));
  return out;
}

DsgdResult DsgdModel::Impl::infer(const torch::Tensor& x, const DsgdOptions& o, bool cascade) {
  torch::NoGradGuard guard;
  FlushDenormalsScope flush_denormals;
  net->eval();
  DsgdResult res;
  const auto [rgn_threshold, pgn_threshold] = dsgdSelectionThresholds(config, o);
  // The hierarchy's order: a branch below runs only where the one above is not confident enough.
  res.rgn = rgnGrasps(x, o);
  const bool rgn_decides = !res.rgn.empty() && res.rgn.front().confidence > rgn_threshold;
  if (!cascade || !rgn_decides) res.pgn = pgnGrasps(net, config, x, o);
  const bool pgn_decides = !res.pgn.empty() && res.pgn.front().confidence > pgn_threshold;
  if (!cascade || !(rgn_decides || pgn_decides)) res.ggn = ggnGrasps(net, config, x);

  res.selected_branch = selectDsgdBranch(res.ggn, res.pgn, res.rgn, rgn_threshold, pgn_threshold);
  if (res.selected_branch == "rgn")
    res.selected = res.rgn.front();
  else if (res.selected_branch == "pgn")
    res.selected = res.pgn.front();
  else if (res.selected_branch == "ggn")
    res.selected = res.ggn.front();
  return res;
}

DsgdResult DsgdModel::inferRgd(const cv::Mat& rgd, const DsgdOptions& options) {
  return impl_->infer(toInput({rgd}, impl_->config).to(impl_->device), options, /*cascade=*/false);
}

DsgdDetector::DsgdDetector(DsgdModel model, DsgdOptions options) : model_(std::move(model)), options_(options) {
  for (const auto& [name, value] :
       {std::pair{"rgn_threshold", options_.rgn_threshold}, {"pgn_threshold", options_.pgn_threshold}})
    if (value && !(*value >= 0 && *value <= 1))
      throw std::invalid_argument(std::string("dsgd: ") + name + ": expected in [0, 1], got " + std::to_string(*value));
  if (options_.pgn_candidates < 1)
    throw std::invalid_argument("dsgd: pgn_candidates: expected >= 1, got " + std::to_string(options_.pgn_candidates));
  if (options_.rgn_candidates < 1)
    throw std::invalid_argument("dsgd: rgn_candidates: expected >= 1, got " + std::to_string(options_.rgn_candidates));
  if (options_.placement_candidates < 0)
    throw std::invalid_argument("dsgd: placement_candidates: expected >= 0, got " +
                                std::to_string(options_.placement_candidates));
  for (const auto& [name, value, low] : {std::tuple{"placement_min_elongation", options_.placement_min_elongation, 1.0},
                                         {"placement_max_end_offset", options_.placement_max_end_offset, 0.0},
                                         {"placement_min_height", options_.placement_min_height, 0.0}})
    if (!(value >= low && std::isfinite(value)))
      throw std::invalid_argument(std::string("dsgd: ") + name + ": expected a finite value >= " + std::to_string(low) +
                                  ", got " + std::to_string(value));
  const int threads = threadsOrAllCores(options_.threads);
  torch::set_num_threads(threads);
  limitBlasThreads();
  if (options_.allow_cuda && torch::cuda::is_available()) model_.impl_->toDevice(torch::kCUDA);
}

DsgdResult DsgdDetector::detectAll(const RgbdImage& image) { return run(image, /*cascade=*/false); }

DsgdResult DsgdDetector::run(const RgbdImage& image, bool cascade) {
  const int s = model_.config().input_size;
  const cv::Mat rgd = makeRgdImage(image.rgb, image.depth);
  const CropTransform t =
      squareCrop(rgd.cols, rgd.rows, s, options_.crop_size.value_or(dsgdCropSide(model_.config(), rgd.cols, rgd.rows)));
  const cv::Mat input = applyCrop(rgd, t, s);
  DsgdResult r = model_.impl_->infer(toInput({input}, model_.config()).to(model_.impl_->device), options_, cascade);
  for (auto* list : {&r.ggn, &r.pgn, &r.rgn})
    for (auto& g : *list) g = t.toOriginal(g);
  if (!r.selected_branch.empty()) r.selected = t.toOriginal(r.selected);
  if (!r.selected_branch.empty()) checkPlacement(r, image, options_);
  return r;
}

std::vector<GraspRect> DsgdDetector::detect(const RgbdImage& image) {
  return rankedDsgdGrasps(run(image, options_.cascade));
}

}  // namespace graspbench
