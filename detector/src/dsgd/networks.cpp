// DSGD's networks, ROI Align, proposals and loss primitives.
#include "dsgd/networks.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace graspbench::dsgd {
namespace F = torch::nn::functional;
using torch::indexing::Slice;

namespace {
torch::nn::Conv2d conv(int in, int out, int k, int stride = 1, int pad = 0, bool bias = false) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, k).stride(stride).padding(pad).bias(bias));
}
int compressed(int channels, double compression) { return std::max(1, int(std::floor(channels * compression))); }
}  // namespace

// ---------------------------------------------------------------- DenseNet pieces
DenseLayerImpl::DenseLayerImpl(int in, int growth, int bottleneck) {
  norm1 = register_module("norm1", torch::nn::BatchNorm2d(in));
  conv1 = register_module("conv1", conv(in, bottleneck * growth, 1));
  norm2 = register_module("norm2", torch::nn::BatchNorm2d(bottleneck * growth));
  conv2 = register_module("conv2", conv(bottleneck * growth, growth, 3, 1, 1));
}

torch::Tensor DenseLayerImpl::forward(const torch::Tensor& x) {
  auto y = conv1(torch::relu(norm1(x)));
  y = conv2(torch::relu(norm2(y)));
  return torch::cat({x, y}, 1);
}

DenseBlockImpl::DenseBlockImpl(int in, int n, int growth, int bottleneck) {
  layers = register_module("layers", torch::nn::ModuleList());
  for (int i = 0; i < n; ++i) layers->push_back(DenseLayer(in + i * growth, growth, bottleneck));
  out_channels = in + n * growth;
}

torch::Tensor DenseBlockImpl::forward(torch::Tensor x) {
  for (const auto& layer : *layers) x = layer->as<DenseLayerImpl>()->forward(x);
  return x;
}

TransitionImpl::TransitionImpl(int in, int out, bool pool_) : pool(pool_) {
  norm = register_module("norm", torch::nn::BatchNorm2d(in));
  conv = register_module("conv", dsgd::conv(in, out, 1));
}

torch::Tensor TransitionImpl::forward(const torch::Tensor& x) {
  auto y = conv(torch::relu(norm(x)));
  return pool ? torch::avg_pool2d(y, {2, 2}) : y;
}

BaseNetImpl::BaseNetImpl(const DenseNetSpec& s, int bn, double comp) : spec(s), bottleneck(bn), compression(comp) {
  const int g = s.growth;
  stem = register_module("stem", conv(3, 2 * g, 7, 2, 3));
  stem_norm = register_module("stem_norm", torch::nn::BatchNorm2d(2 * g));
  block1 = register_module("block1", DenseBlock(2 * g, s.base_blocks[0], g, bn));
  trans1 = register_module("trans1", Transition(block1->out_channels, compressed(block1->out_channels, comp), true));
  const int c1 = compressed(block1->out_channels, comp);
  block2 = register_module("block2", DenseBlock(c1, s.base_blocks[1], g, bn));
  const int c2 = compressed(block2->out_channels, comp);
  trans2 = register_module("trans2", Transition(block2->out_channels, c2, true));
  block3 = register_module("block3", DenseBlock(c2, s.base_blocks[2], g, bn));
  out_channels = block3->out_channels;
  for (auto& m : modules(false))
    if (auto* c = m->as<torch::nn::Conv2dImpl>())
      torch::nn::init::kaiming_normal_(c->weight, 0.0, torch::kFanOut, torch::kReLU);
}

torch::Tensor BaseNetImpl::forward(const torch::Tensor& x) {
  auto y = torch::relu(stem_norm(stem(x)));
  y = torch::max_pool2d(y, {3, 3}, {2, 2}, {1, 1});
  y = trans1(block1(y));
  y = trans2(block2(y));
  return block3(y);
}

double BaseNetImpl::macs(int s) const {
  const double g = spec.growth, b = bottleneck;
  auto block = [&](double r, int c0, int n) {
    double m = 0;
    for (int l = 0; l < n; ++l) m += r * r * ((c0 + l * g) * b * g + b * g * g * 9.0);
    return m;
  };
  double total = 0;
  double r = s / 2;  // stem output side
  total += r * r * 2 * g * 3 * 49;
  r = s / 4;
  int c = 2 * spec.growth;
  total += block(r, c, spec.base_blocks[0]);
  c += spec.base_blocks[0] * spec.growth;
  total += r * r * c * compressed(c, compression);
  c = compressed(c, compression);
  r = s / 8;
  total += block(r, c, spec.base_blocks[1]);
  c += spec.base_blocks[1] * spec.growth;
  total += r * r * c * compressed(c, compression);
  c = compressed(c, compression);
  r = s / 16;
  total += block(r, c, spec.base_blocks[2]);
  return total;
}

HeadNetImpl::HeadNetImpl(int in, const DenseNetSpec& s, int bn, double comp, bool pool) {
  const int c = compressed(in, comp);
  trans = register_module("trans", Transition(in, c, pool));
  block = register_module("block", DenseBlock(c, s.head_block, s.growth, bn));
  norm = register_module("norm", torch::nn::BatchNorm2d(block->out_channels));
  out_channels = block->out_channels;
}

torch::Tensor HeadNetImpl::forward(const torch::Tensor& x) { return torch::relu(norm(block(trans(x)))); }

void initHead(torch::nn::Module& m) {
  torch::NoGradGuard guard;
  for (auto& sub : m.modules(true)) {
    torch::Tensor w, b;
    if (auto* c = sub->as<torch::nn::Conv2dImpl>())
      w = c->weight, b = c->bias;
    else if (auto* t = sub->as<torch::nn::ConvTranspose2dImpl>())
      w = t->weight, b = t->bias;
    else if (auto* l = sub->as<torch::nn::LinearImpl>())
      w = l->weight, b = l->bias;
    else
      continue;
    w.normal_(0.0, 0.01);
    if (b.defined()) b.zero_();
  }
}

// ---------------------------------------------------------------- GGPN / GEN
GlobalNetImpl::GlobalNetImpl(const DsgdConfig& c, const std::vector<int>& outputs) {
  base = register_module("base", BaseNet(c.ggn, c.bottleneck, c.compression));
  head = register_module("head", HeadNet(base->out_channels, c.ggn, c.bottleneck, c.compression, true));
  fcs = register_module("fcs", torch::nn::ModuleList());
  for (int n : outputs) fcs->push_back(torch::nn::Linear(head->out_channels, n));
  initHead(*head);
  initHead(*fcs);
}

std::vector<torch::Tensor> GlobalNetImpl::forward(const torch::Tensor& x) {
  auto f = head(base(x)).mean({2, 3});  // global average pooling
  std::vector<torch::Tensor> out;
  for (const auto& fc : *fcs) out.push_back(fc->as<torch::nn::LinearImpl>()->forward(f));
  return out;
}

// ---------------------------------------------------------------- PGN
namespace {
/// Stride-2 transposed convolutions from `in` channels at stride 16 back to stride 1.
torch::nn::Sequential upsamplingPath(int in, const std::vector<int>& channels) {
  torch::nn::Sequential path;
  for (int ch : channels) {
    path->push_back(
        torch::nn::ConvTranspose2d(torch::nn::ConvTranspose2dOptions(in, ch, 4).stride(2).padding(1).bias(false)));
    path->push_back(torch::nn::BatchNorm2d(ch));
    path->push_back(torch::nn::ReLU());
    in = ch;
  }
  return path;
}
}  // namespace

PgnImpl::PgnImpl(const DsgdConfig& c) : bins(c.angle_bins) {
  base = register_module("base", BaseNet(c.pgn, c.bottleneck, c.compression));
  head = register_module("head", HeadNet(base->out_channels, c.pgn, c.bottleneck, c.compression, false));
  up = register_module("up", upsamplingPath(head->out_channels, c.pgn_up_channels));
  const bool vector = c.pgn_orientation == "vector";
  out = register_module("out", conv(c.pgn_up_channels.back(), vector ? 3 : 3 + c.angle_bins, 1, 1, 0, true));
  initHead(*head);
  initHead(*up);
  initHead(*out);
  if (vector) {
    // M_θ on its own path: sharing the last layer with M_xy, M_w and M_h, its gradient loses to theirs.
    theta_up = register_module("theta_up", upsamplingPath(head->out_channels, c.pgn_up_channels));
    theta_out = register_module("theta_out", conv(c.pgn_up_channels.back(), 2, 1, 1, 0, true));
    initHead(*theta_up);
    initHead(*theta_out);
  }
}

PgnOutputs PgnImpl::forward(const torch::Tensor& x) {
  auto f = head(base(x));
  auto y = out(up->forward(f));
  PgnOutputs o{y.narrow(1, 0, 1), y.narrow(1, 1, 1), y.narrow(1, 2, 1), {}, {}};
  if (theta_out)
    o.theta_vector = theta_out(theta_up->forward(f));
  else
    o.theta = y.narrow(1, 3, bins);
  return o;
}

// ---------------------------------------------------------------- RGN
RgnImpl::RgnImpl(const DsgdConfig& c)
    : anchors(int(c.anchor_scales.size() * c.anchor_ratios.size())),
      bins(c.angle_bins),
      roi_size(c.roi_size),
      roi_sampling(c.roi_sampling) {
  base = register_module("base", BaseNet(c.rgn, c.bottleneck, c.compression));
  const int cb = base->out_channels;
  srn_conv = register_module("srn_conv", conv(cb, c.srn_channels, 3, 1, 1, true));
  srn_cls = register_module("srn_cls", conv(c.srn_channels, anchors * 2, 1, 1, 0, true));
  srn_reg = register_module("srn_reg", conv(c.srn_channels, anchors * 4, 1, 1, 0, true));
  head = register_module("head", HeadNet(cb, c.rgn, c.bottleneck, c.compression, false));
  const int ch = head->out_channels;
  fc_r = register_module("fc_r", torch::nn::Linear(ch, 4 * 2));
  fc_theta = register_module("fc_theta", torch::nn::Linear(ch, c.angle_bins * 2));
  fc_rho = register_module("fc_rho", torch::nn::Linear(ch, 2));
  seg_up = register_module(
      "seg_up", torch::nn::ConvTranspose2d(torch::nn::ConvTranspose2dOptions(ch, c.seg_channels, 2).stride(2)));
  seg_out = register_module("seg_out", conv(c.seg_channels, 2, 1, 1, 0, true));
  for (torch::nn::Module* m :
       std::initializer_list<torch::nn::Module*>{srn_conv.get(), srn_cls.get(), srn_reg.get(), head.get(), fc_r.get(),
                                                 fc_theta.get(), fc_rho.get(), seg_up.get(), seg_out.get()})
    initHead(*m);
}

SrnOutputs RgnImpl::srn(const torch::Tensor& features) {
  const auto b = features.size(0);
  auto y = torch::relu(srn_conv(features));
  // [B, A·k, h, w] -> [B, h, w, A·k] -> [B, h·w·A, k]: matches makeAnchors' (row, column, anchor) order.
  auto scores = srn_cls(y).permute({0, 2, 3, 1}).reshape({b, -1, 2});
  auto deltas = srn_reg(y).permute({0, 2, 3, 1}).reshape({b, -1, 4});
  return {scores, deltas};
}

RgpnOutputs RgnImpl::rgpn(const torch::Tensor& features, const torch::Tensor& rois, bool with_segmentation) {
  auto crops = roiAlign(features, rois, 1.0 / 16.0, roi_size, roi_sampling);
  auto x = head(crops);
  auto f = x.mean({2, 3});
  const auto k = rois.size(0);
  RgpnOutputs o;
  o.box = fc_r(f).view({k, 2, 4});
  o.theta = fc_theta(f).view({k, 2, bins});
  o.rho = fc_rho(f);
  if (with_segmentation) o.seg = seg_out(torch::relu(seg_up(x)));
  return o;
}

DsgdNetImpl::DsgdNetImpl(const DsgdConfig& c) : config(c) {
  ggpn = register_module("ggpn", GlobalNet(c, std::vector<int>{4, c.angle_bins}));
  gen = register_module("gen", GlobalNet(c, std::vector<int>{2}));
  pgn = register_module("pgn", Pgn(c));
  rgn = register_module("rgn", Rgn(c));
}

// ---------------------------------------------------------------- boxes
torch::Tensor makeAnchors(const DsgdConfig& c, int64_t h, int64_t w, double stride) {
  std::vector<float> cell;  // per-anchor (half width, half height)
  for (double s : c.anchor_scales)
    for (double r : c.anchor_ratios) {
      const double side = s * c.input_size;
      cell.push_back(float(0.5 * side * std::sqrt(r)));
      cell.push_back(float(0.5 * side / std::sqrt(r)));
    }
  const int64_t a = int64_t(cell.size() / 2);
  auto out = torch::empty({h * w * a, 4});
  auto acc = out.accessor<float, 2>();
  int64_t i = 0;
  for (int64_t y = 0; y < h; ++y)
    for (int64_t x = 0; x < w; ++x)
      for (int64_t k = 0; k < a; ++k, ++i) {
        const float cx = float((x + 0.5) * stride), cy = float((y + 0.5) * stride);
        acc[i][0] = cx - cell[2 * k];
        acc[i][1] = cy - cell[2 * k + 1];
        acc[i][2] = cx + cell[2 * k];
        acc[i][3] = cy + cell[2 * k + 1];
      }
  return out;
}

torch::Tensor toCentreSize(const torch::Tensor& b) {
  auto x1 = b.select(-1, 0), y1 = b.select(-1, 1), x2 = b.select(-1, 2), y2 = b.select(-1, 3);
  return torch::stack({(x1 + x2) * 0.5, (y1 + y2) * 0.5, x2 - x1, y2 - y1}, -1);
}

torch::Tensor decodeBoxes(const torch::Tensor& boxes, const torch::Tensor& deltas) {
  static const double kMaxLog = std::log(1000.0 / 16.0);  // keeps exp() finite for wild deltas
  auto a = toCentreSize(boxes);
  auto cx = a.select(-1, 0) + deltas.select(-1, 0) * a.select(-1, 2);
  auto cy = a.select(-1, 1) + deltas.select(-1, 1) * a.select(-1, 3);
  auto w = a.select(-1, 2) * torch::exp(deltas.select(-1, 2).clamp_max(kMaxLog));
  auto h = a.select(-1, 3) * torch::exp(deltas.select(-1, 3).clamp_max(kMaxLog));
  return torch::stack({cx - 0.5 * w, cy - 0.5 * h, cx + 0.5 * w, cy + 0.5 * h}, -1);
}

torch::Tensor regionGrasp(const torch::Tensor& regions, const torch::Tensor& deltas) {
  static const double kMaxLog = std::log(1000.0 / 16.0);
  auto a = toCentreSize(regions);
  return torch::stack(
      {a.select(1, 0) + deltas.select(1, 0) * a.select(1, 2), a.select(1, 1) + deltas.select(1, 1) * a.select(1, 3),
       a.select(1, 2) * torch::exp(deltas.select(1, 2).clamp_max(kMaxLog)),
       a.select(1, 3) * torch::exp(deltas.select(1, 3).clamp_max(kMaxLog))},
      1);
}

torch::Tensor boxIou(const torch::Tensor& a, const torch::Tensor& b) {
  auto area = [](const torch::Tensor& t) {
    return (t.select(1, 2) - t.select(1, 0)).clamp_min(0) * (t.select(1, 3) - t.select(1, 1)).clamp_min(0);
  };
  auto lt = torch::max(a.index({Slice(), torch::indexing::None, Slice(0, 2)}),
                       b.index({torch::indexing::None, Slice(), Slice(0, 2)}));
  auto rb = torch::min(a.index({Slice(), torch::indexing::None, Slice(2, 4)}),
                       b.index({torch::indexing::None, Slice(), Slice(2, 4)}));
  auto wh = (rb - lt).clamp_min(0);
  auto inter = wh.select(2, 0) * wh.select(2, 1);
  auto uni = area(a).unsqueeze(1) + area(b).unsqueeze(0) - inter;
  return inter / uni.clamp_min(1e-9);
}

torch::Tensor nms(const torch::Tensor& boxes, const torch::Tensor& scores, double iou_threshold, int64_t max_keep) {
  // Greedy, on CPU accessors: each candidate is compared only with the boxes kept so far, and the loop
  // stops after max_keep (a full IoU matrix of 1000 proposals costs far more than the selection).
  const auto order = std::get<1>(scores.sort(0, true)).cpu();
  const auto sorted = boxes.index_select(0, order.to(boxes.device())).to(torch::kCPU, torch::kFloat32).contiguous();
  const int64_t n = sorted.size(0);
  const float* b = sorted.data_ptr<float>();
  const auto* ord = order.data_ptr<int64_t>();
  std::vector<int64_t> keep;
  for (int64_t i = 0; i < n && (max_keep <= 0 || int64_t(keep.size()) < max_keep); ++i) {
    const float* bi = b + 4 * i;
    const float area_i = std::max(0.0f, bi[2] - bi[0]) * std::max(0.0f, bi[3] - bi[1]);
    bool suppressed = false;
    for (int64_t kept : keep) {
      const float* bk = b + 4 * kept;
      const float iw = std::min(bi[2], bk[2]) - std::max(bi[0], bk[0]);
      const float ih = std::min(bi[3], bk[3]) - std::max(bi[1], bk[1]);
      if (iw <= 0 || ih <= 0) continue;
      const float inter = iw * ih;
      const float area_k = (bk[2] - bk[0]) * (bk[3] - bk[1]);
      if (inter / std::max(area_i + area_k - inter, 1e-9f) > iou_threshold) {
        suppressed = true;
        break;
      }
    }
    if (!suppressed) keep.push_back(i);
  }
  std::vector<int64_t> idx;
  idx.reserve(keep.size());
  for (int64_t i : keep) idx.push_back(ord[i]);
  return torch::tensor(idx, torch::kLong).to(boxes.device());
}

namespace {
/// Bilinear ROI Align weights along one axis: [K, out, size] = the mean over `sampling` samples per
/// cell of each sample's two interpolation weights (pixels outside the map contribute zero).
torch::Tensor axisWeights(const torch::Tensor& start, const torch::Tensor& length, int64_t size, int out,
                          int sampling) {
  const int n = out * sampling;
  const auto t = (torch::arange(n, start.options()) + 0.5) / double(n);
  // Sample positions in continuous coordinates (pixel centres at i + 0.5), shifted to centre-at-i.
  const auto pos = start.unsqueeze(1) + t.unsqueeze(0) * length.unsqueeze(1) - 0.5;  // [K, n]
  const auto lo = pos.floor();
  const auto w_hi = (pos - lo).unsqueeze(2), w_lo = 1.0 - w_hi;
  const auto grid = torch::arange(size, start.options()).view({1, 1, size});
  const auto l = lo.unsqueeze(2);
  auto w = w_lo * (grid == l).to(start.scalar_type()) + w_hi * (grid == l + 1).to(start.scalar_type());  // [K, n, size]
  return w.view({start.size(0), out, sampling, size}).mean(2);
}
}  // namespace

torch::Tensor roiAlign(const torch::Tensor& features, const torch::Tensor& rois, double scale, int out, int sampling) {
  // Bilinear sampling is separable, so each region's out×out cells are A_y · F · A_xᵀ with per-axis
  // weight matrices: two batched matrix products instead of gathering every sample.
  const int64_t k = rois.size(0), c = features.size(1), hgt = features.size(2), wid = features.size(3);
  if (k == 0) return torch::zeros({0, c, out, out}, features.options());
  const auto x1 = rois.select(1, 1) * scale, y1 = rois.select(1, 2) * scale;
  const auto ax = axisWeights(x1, rois.select(1, 3) * scale - x1, wid, out, sampling);  // [K, out, W]
  const auto ay = axisWeights(y1, rois.select(1, 4) * scale - y1, hgt, out, sampling);  // [K, out, H]
  const auto batch_idx = rois.select(1, 0).to(torch::kLong);
  std::vector<torch::Tensor> parts, order;
  for (int64_t b = 0; b < features.size(0); ++b) {
    const auto idx = torch::nonzero(batch_idx == b).flatten();
    if (idx.size(0) == 0) continue;
    const int64_t kb = idx.size(0);
    // Rows: one GEMM [kb·out, H] × [H, C·W] -> [kb, out, C, W].
    const auto f = features[b].permute({1, 0, 2}).reshape({hgt, c * wid});
    const auto rows = torch::mm(ay.index_select(0, idx).reshape({kb * out, hgt}), f).view({kb, out * c, wid});
    // Columns: per region [out·C, W] × [W, out] -> [kb, C, out, out].
    const auto cells = torch::bmm(rows, ax.index_select(0, idx).transpose(1, 2));
    parts.push_back(cells.view({kb, out, c, out}).permute({0, 2, 1, 3}).contiguous());
    order.push_back(idx);
  }
  auto pooled = parts.size() == 1 ? parts[0] : torch::cat(parts);
  auto where = order.size() == 1 ? order[0] : torch::cat(order);
  // Back to the order of `rois` (identity when all regions come from one image in order).
  auto inverse = torch::empty_like(where);
  inverse.index_put_({where}, torch::arange(where.size(0), where.options()));
  return pooled.index_select(0, inverse);
}

std::pair<torch::Tensor, torch::Tensor> proposals(const DsgdConfig& c, const SrnOutputs& srn,
                                                  const torch::Tensor& anchors, int64_t b, int k) {
  auto prob = torch::softmax(srn.scores[b], 1).select(1, 1);
  auto boxes = decodeBoxes(anchors, srn.deltas[b]).clamp(0.0, double(c.input_size));
  auto wh = boxes.narrow(1, 2, 2) - boxes.narrow(1, 0, 2);
  // Boxes under a pixel, and non-finite ones (an untrained network can overflow), are dropped.
  auto ok = torch::nonzero((wh.select(1, 0) >= 1.0) & (wh.select(1, 1) >= 1.0) & torch::isfinite(prob)).flatten();
  boxes = boxes.index_select(0, ok);
  prob = prob.index_select(0, ok);
  const int64_t pre = std::min<int64_t>(prob.size(0), 1000);  // top scores before NMS
  auto top = std::get<1>(prob.topk(pre));
  boxes = boxes.index_select(0, top);
  prob = prob.index_select(0, top);
  auto keep = nms(boxes, prob, 0.7, k);
  return {boxes.index_select(0, keep), prob.index_select(0, keep)};
}

// ---------------------------------------------------------------- losses
torch::Tensor regLoss(const torch::Tensor& pred, const torch::Tensor& target) {
  auto p = pred.flatten(1), t = target.flatten(1);
  return ((p - t).norm(2, 1) / t.norm(2, 1).clamp_min(1e-6)).mean();
}

torch::Tensor clsLoss(const torch::Tensor& logits, const torch::Tensor& labels) {
  return F::cross_entropy(logits, labels, F::CrossEntropyFuncOptions().ignore_index(-1));
}

torch::Tensor segLoss(const torch::Tensor& logits, const torch::Tensor& target) {
  return F::binary_cross_entropy_with_logits(logits, target);
}

torch::Tensor softClsLoss(const torch::Tensor& logits, const torch::Tensor& target, const torch::Tensor& weight) {
  auto per = -(target * torch::log_softmax(logits, 1)).sum(1);
  if (!weight.defined()) return per.mean();
  return (per * weight).sum() / weight.sum().clamp_min(1.0);
}

// ---------------------------------------------------------------- inputs
torch::Tensor toInput(const std::vector<cv::Mat>& rgd, const DsgdConfig& c) {
  std::vector<torch::Tensor> items;
  for (const auto& m : rgd) {
    if (m.type() != CV_8UC3 || m.rows != c.input_size || m.cols != c.input_size)
      throw std::invalid_argument("dsgd input: expected CV_8UC3 " + std::to_string(c.input_size) + "x" +
                                  std::to_string(c.input_size) + ", got type " + std::to_string(m.type()) + " " +
                                  std::to_string(m.cols) + "x" + std::to_string(m.rows));
    cv::Mat cont = m.isContinuous() ? m : m.clone();
    items.push_back(
        torch::from_blob(cont.data, {m.rows, m.cols, 3}, torch::kUInt8).permute({2, 0, 1}).to(torch::kFloat32));
  }
  auto x = torch::stack(items) / 255.0;
  auto mean = torch::tensor(std::vector<float>(c.mean.begin(), c.mean.end())).view({1, 3, 1, 1});
  auto sd = torch::tensor(std::vector<float>(c.stdev.begin(), c.stdev.end())).view({1, 3, 1, 1});
  return (x - mean) / sd;
}

torch::Tensor graspImage(const torch::Tensor& input, const std::vector<GraspRect>& rects, const DsgdConfig& c) {
  const int s = c.input_size;
  std::vector<torch::Tensor> masks;
  constexpr int kShift = 4;  // sub-pixel polygon vertices
  for (const auto& r : rects) {
    cv::Mat m(s, s, CV_8UC1, cv::Scalar(0));
    std::vector<cv::Point> pts;
    for (const auto& p : r.corners())
      pts.emplace_back(int(std::lround(p[0] * (1 << kShift))), int(std::lround(p[1] * (1 << kShift))));
    cv::fillConvexPoly(m, pts, cv::Scalar(255), cv::LINE_8, kShift);
    masks.push_back(torch::from_blob(m.data, {s, s}, torch::kUInt8).to(torch::kFloat32));
  }
  auto blue = (torch::stack(masks).to(input.device()) / 255.0 - c.mean[2]) / c.stdev[2];
  auto out = input.clone();
  out.select(1, 2).copy_(blue);
  return out;
}

GraspRect boxToRect(const float* box, double angle, int s) {
  GraspRect r;
  r.x = box[0] * s;
  r.y = box[1] * s;
  r.width = std::abs(box[2]) * s;
  r.height = std::abs(box[3]) * s;
  r.angle = angle;
  return r;
}

}  // namespace graspbench::dsgd
