#pragma once
// DSGD's networks in libtorch (private: only detector/src/dsgd/ includes torch).
// Shapes: B = batch, S = input side, h = w = S/16 (base features), A = anchors per cell,
// K = regions, N_θ = angle bins. Boxes are (x1, y1, x2, y2) in network input pixels unless noted.
#include <torch/torch.h>

#include <random>
#include <vector>

#include "graspbench/detector/dsgd.hpp"

namespace graspbench::dsgd {

/// BN-ReLU-1×1 conv (bottleneck·growth) - BN-ReLU-3×3 conv (growth); output concatenated to input.
struct DenseLayerImpl : torch::nn::Module {
  DenseLayerImpl(int in_channels, int growth, int bottleneck);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::BatchNorm2d norm1{nullptr}, norm2{nullptr};
  torch::nn::Conv2d conv1{nullptr}, conv2{nullptr};
};
TORCH_MODULE(DenseLayer);

struct DenseBlockImpl : torch::nn::Module {
  DenseBlockImpl(int in_channels, int layers, int growth, int bottleneck);
  torch::Tensor forward(torch::Tensor x);
  torch::nn::ModuleList layers;
  int out_channels = 0;
};
TORCH_MODULE(DenseBlock);

/// BN-ReLU-1×1 conv (channels × compression), then 2×2 average pooling when `pool`.
struct TransitionImpl : torch::nn::Module {
  TransitionImpl(int in_channels, int out_channels, bool pool);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::BatchNorm2d norm{nullptr};
  torch::nn::Conv2d conv{nullptr};
  bool pool = true;
};
TORCH_MODULE(Transition);

/// Stem + dense blocks 1–3 with transitions: [B, 3, S, S] -> [B, out_channels, S/16, S/16].
struct BaseNetImpl : torch::nn::Module {
  BaseNetImpl(const DenseNetSpec& spec, int bottleneck, double compression);
  torch::Tensor forward(const torch::Tensor& x);
  /// Multiply–accumulates of one forward pass at input side `s` (convolutions only).
  double macs(int s) const;
  torch::nn::Conv2d stem{nullptr};
  torch::nn::BatchNorm2d stem_norm{nullptr};
  DenseBlock block1{nullptr}, block2{nullptr}, block3{nullptr};
  Transition trans1{nullptr}, trans2{nullptr};
  DenseNetSpec spec;
  int bottleneck = 4;
  double compression = 0.5;
  int out_channels = 0;
};
TORCH_MODULE(BaseNet);

/// A branch's head: transition (optionally pooling) + dense block + BN-ReLU.
struct HeadNetImpl : torch::nn::Module {
  HeadNetImpl(int in_channels, const DenseNetSpec& spec, int bottleneck, double compression, bool pool);
  torch::Tensor forward(const torch::Tensor& x);
  Transition trans{nullptr};
  DenseBlock block{nullptr};
  torch::nn::BatchNorm2d norm{nullptr};
  int out_channels = 0;
};
TORCH_MODULE(HeadNet);

/// GGPN (with dense block 5) or GEN (dense block 6): base + head + global average pooling + fcs.
struct GlobalNetImpl : torch::nn::Module {
  /// `outputs` = fully connected layer widths, e.g. {4, N_θ} for the GGPN, {2} for the GEN.
  GlobalNetImpl(const DsgdConfig& c, const std::vector<int>& outputs);
  std::vector<torch::Tensor> forward(const torch::Tensor& x);
  BaseNet base{nullptr};
  HeadNet head{nullptr};
  torch::nn::ModuleList fcs;
};
TORCH_MODULE(GlobalNet);

struct PgnOutputs {
  torch::Tensor xy;     ///< [B, 1, S, S] logits of grasp-position confidence.
  torch::Tensor w, h;   ///< [B, 1, S, S] width / height as fractions of S.
  torch::Tensor theta;  ///< [B, N_θ, S, S] angle-bin logits ("bins" orientation; undefined otherwise).
  /// [B, 2, S, S] (cos 2θ, sin 2θ) ("vector" orientation; undefined otherwise).
  torch::Tensor theta_vector;
};

/// PGN: base + dense block 7 + four stride-2 transposed convolutions back to S×S + a 1×1 conv; with the
/// "vector" orientation a second such path and 1×1 conv give (cos 2θ, sin 2θ).
struct PgnImpl : torch::nn::Module {
  explicit PgnImpl(const DsgdConfig& c);
  PgnOutputs forward(const torch::Tensor& x);
  BaseNet base{nullptr};
  HeadNet head{nullptr};
  torch::nn::Sequential up;
  torch::nn::Conv2d out{nullptr};
  torch::nn::Sequential theta_up{nullptr};  ///< "vector" orientation only: M_θ's own upsampling path.
  torch::nn::Conv2d theta_out{nullptr};
  int bins = 50;
};
TORCH_MODULE(Pgn);

struct SrnOutputs {
  torch::Tensor scores;  ///< [B, h·w·A, 2] non-graspable / graspable logits.
  torch::Tensor deltas;  ///< [B, h·w·A, 4] (dx, dy, dw, dh) box deltas against the anchors.
};
struct RgpnOutputs {
  torch::Tensor box;    ///< [K, 2, 4] per-class (dx, dy, dw, dh) grasp deltas against the region.
  torch::Tensor theta;  ///< [K, 2, N_θ] per-class angle logits.
  torch::Tensor rho;    ///< [K, 2] non-graspable / graspable logits.
  torch::Tensor seg;    ///< [K, 2, 2·roi, 2·roi] per-class mask logits.
};

/// RGN: base + SRN (3×3 conv, per-anchor scores and deltas) + RGPN (ROI Align, dense block 4, fcs,
/// segmentation head with two upsampling layers).
struct RgnImpl : torch::nn::Module {
  explicit RgnImpl(const DsgdConfig& c);
  SrnOutputs srn(const torch::Tensor& features);
  /// `rois` [K, 5]: (batch index, x1, y1, x2, y2) in input pixels.
  /// Without `with_segmentation` the mask head is skipped (`seg` undefined): only training's loss reads it.
  RgpnOutputs rgpn(const torch::Tensor& features, const torch::Tensor& rois, bool with_segmentation = true);
  BaseNet base{nullptr};
  torch::nn::Conv2d srn_conv{nullptr}, srn_cls{nullptr}, srn_reg{nullptr};
  HeadNet head{nullptr};
  torch::nn::Linear fc_r{nullptr}, fc_theta{nullptr}, fc_rho{nullptr};
  torch::nn::ConvTranspose2d seg_up{nullptr};
  torch::nn::Conv2d seg_out{nullptr};
  int anchors = 9, bins = 50, roi_size = 7, roi_sampling = 2;
};
TORCH_MODULE(Rgn);

/// The four networks of one DSGD model.
struct DsgdNetImpl : torch::nn::Module {
  explicit DsgdNetImpl(const DsgdConfig& c);
  DsgdConfig config;
  GlobalNet ggpn{nullptr}, gen{nullptr};
  Pgn pgn{nullptr};
  Rgn rgn{nullptr};
};
TORCH_MODULE(DsgdNet);

/// N(0, 0.01) weights and zero biases for every conv/linear under `m` (the paper's head init).
void initHead(torch::nn::Module& m);

/// Anchors [h·w·A, 4] for an h×w feature map of the given stride, ordered (row, column, anchor)
/// like SRN outputs.
torch::Tensor makeAnchors(const DsgdConfig& c, int64_t h, int64_t w, double stride);
/// Applies (dx, dy, dw, dh) deltas to boxes ([N, 4] x1y1x2y2) -> [N, 4] x1y1x2y2.
torch::Tensor decodeBoxes(const torch::Tensor& boxes, const torch::Tensor& deltas);
/// Region grasp (cx, cy, w, h) in input pixels from regions [K, 4] (x1y1x2y2) and deltas [K, 4].
torch::Tensor regionGrasp(const torch::Tensor& regions, const torch::Tensor& deltas);
/// Box (x1y1x2y2) -> (cx, cy, w, h).
torch::Tensor toCentreSize(const torch::Tensor& boxes);
/// Pairwise IoU [N, M] of axis-aligned boxes.
torch::Tensor boxIou(const torch::Tensor& a, const torch::Tensor& b);
/// Greedy non-maximum suppression; returns at most `max_keep` (0 = all) kept indices ordered by
/// descending score.
torch::Tensor nms(const torch::Tensor& boxes, const torch::Tensor& scores, double iou_threshold, int64_t max_keep = 0);
/// ROI Align: features [B, C, H, W], rois [K, 5] (batch, x1, y1, x2, y2 in input pixels),
/// `scale` = feature pixels per input pixel -> [K, C, out, out]; each cell averages
/// sampling×sampling bilinear samples (torchvision's aligned=True convention; samples' neighbours
/// outside the map read zero).
torch::Tensor roiAlign(const torch::Tensor& features, const torch::Tensor& rois, double scale, int out, int sampling);
/// SRN proposals for image `b`: [k, 4] boxes and [k] graspable probabilities after NMS.
std::pair<torch::Tensor, torch::Tensor> proposals(const DsgdConfig& c, const SrnOutputs& srn,
                                                  const torch::Tensor& anchors, int64_t b, int k);

/// Loss primitives (means over the leading dimension).
torch::Tensor regLoss(const torch::Tensor& pred, const torch::Tensor& target);    ///< [N, D] each.
torch::Tensor clsLoss(const torch::Tensor& logits, const torch::Tensor& labels);  ///< [N, C], [N] int64.
torch::Tensor segLoss(const torch::Tensor& logits, const torch::Tensor& target);  ///< [N, ...] each.
/// Cross-entropy against target distributions over dim 1 ([N, C] or [N, C, H, W]), averaged over the rows
/// (or pixels) where `weight` ([N] or [N, H, W]; all ones when undefined) is nonzero.
torch::Tensor softClsLoss(const torch::Tensor& logits, const torch::Tensor& target, const torch::Tensor& weight = {});

/// Normalised network input [B, 3, S, S] from RGD images (CV_8UC3, S×S).
torch::Tensor toInput(const std::vector<cv::Mat>& rgd, const DsgdConfig& c);
/// The GEN's grasp image: `input` with its blue channel replaced by each rectangle's binary image
/// (255 inside, 0 outside, then normalised like the blue channel). rects in network pixels.
torch::Tensor graspImage(const torch::Tensor& input, const std::vector<GraspRect>& rects, const DsgdConfig& c);
/// GGPN box output [4] (fractions of S) + angle -> rectangle in network pixels.
GraspRect boxToRect(const float* box, double angle, int s);

}  // namespace graspbench::dsgd
