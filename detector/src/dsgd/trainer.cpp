// DsgdTrainer: the DSGD losses of a batch, one Adam step on them, and the optimiser's state on disk.
// The training runs built on it (recipe, checkpoints) are in dsgd/training.cpp, their scoring in dsgd/evaluation.cpp.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "dsgd/denormals.hpp"
#include "dsgd/model_impl.hpp"
#include "dsgd/networks.hpp"
#include "dsgd/preprocess.hpp"
#include "graspbench/common/random.hpp"
#include "graspbench/detector/dsgd.hpp"

namespace graspbench {
using namespace dsgd;

namespace {

/// Axis-aligned bounding boxes [G, 4] (x1y1x2y2) of rotated rectangles.
torch::Tensor boundingBoxes(const std::vector<GraspRect>& rects) {
  auto out = torch::empty({int64_t(rects.size()), 4});
  auto acc = out.accessor<float, 2>();
  for (size_t i = 0; i < rects.size(); ++i) {
    double x1 = 1e30, y1 = 1e30, x2 = -1e30, y2 = -1e30;
    for (const auto& p : rects[i].corners()) {
      x1 = std::min(x1, p[0]), y1 = std::min(y1, p[1]);
      x2 = std::max(x2, p[0]), y2 = std::max(y2, p[1]);
    }
    acc[int64_t(i)][0] = float(x1), acc[int64_t(i)][1] = float(y1), acc[int64_t(i)][2] = float(x2),
    acc[int64_t(i)][3] = float(y2);
  }
  return out;
}

/// Rectangles as [G, 4] (x, y, w, h) / S.
torch::Tensor rectTargets(const std::vector<GraspRect>& rects, int s) {
  std::vector<float> v;
  for (const auto& r : rects)
    v.insert(v.end(), {float(r.x / s), float(r.y / s), float(r.width / s), float(r.height / s)});
  return torch::tensor(v).view({int64_t(rects.size()), 4});
}

/// [G, bins] orientation targets of rectangles.
torch::Tensor angleTargets(const std::vector<GraspRect>& rects, int bins, double sigma) {
  std::vector<float> v;
  for (const auto& r : rects) {
    const auto p = dsgd_loss::angleDistribution(r.angle, bins, sigma);
    v.insert(v.end(), p.begin(), p.end());
  }
  return torch::tensor(v).view({int64_t(rects.size()), bins});
}

}  // namespace

struct DsgdTrainer::Impl {
  DsgdModel& model;
  DsgdTrainOptions opt;
  std::mt19937_64 rng;
  torch::optim::Adam adam;

  Impl(DsgdModel& m, const DsgdTrainOptions& o)
      : model(m),
        opt(o),
        rng(o.seed),
        adam(m.impl_->net->parameters(), torch::optim::AdamOptions(o.learning_rate).weight_decay(o.weight_decay)) {}

  struct Batch {
    torch::Tensor x;                           // [B, 3, S, S]
    std::vector<std::vector<GraspRect>> gts;   // network pixels
    std::vector<std::vector<GraspRect>> negs;  // known failures, network pixels (may be empty)
    torch::Tensor masks;                       // [B, 1, S, S] float 0/1
    std::vector<bool> has_mask;
  };

  Batch prepare(const std::vector<DsgdSample>& samples) {
    const int s = model.config().input_size;
    if (samples.empty()) throw std::invalid_argument("dsgd training: empty batch");
    Batch b;
    std::vector<cv::Mat> rgd;
    std::vector<torch::Tensor> masks;
    for (size_t i = 0; i < samples.size(); ++i) {
      const auto& smp = samples[i];
      const std::string where = "dsgd training: sample " + std::to_string(i);
      cv::Mat img;
      try {
        img = makeRgdImage(smp.image.rgb, smp.image.depth);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(where + ": " + e.what());
      }
      const CropTransform t = squareCrop(img.cols, img.rows, s, dsgdCropSide(model.config(), img.cols, img.rows));
      rgd.push_back(applyCrop(img, t, s));
      // Rectangles in network pixels, those whose centre falls inside the input.
      auto inNetwork = [&](const std::vector<GraspRect>& rects) {
        std::vector<GraspRect> out;
        for (const auto& g : rects) {
          GraspRect n = t.toNetwork(g);
          if (n.x >= 0 && n.y >= 0 && n.x < s && n.y < s && n.width > 0 && n.height > 0) out.push_back(n);
        }
        return out;
      };
      std::vector<GraspRect> gts = inNetwork(smp.grasps);
      if (gts.empty()) throw std::invalid_argument(where + ": grasps: none with its centre inside the network input");
      b.gts.push_back(std::move(gts));
      b.negs.push_back(inNetwork(smp.negatives));
      cv::Mat m(s, s, CV_32FC1, cv::Scalar(0));
      const bool has = !smp.object_mask.empty();
      if (has) {
        if (smp.object_mask.size() != img.size() || smp.object_mask.type() != CV_8UC1)
          throw std::invalid_argument(where + ": object_mask: expected CV_8UC1 of the image's size");
        cv::Mat crop = applyCrop(smp.object_mask, t, s, true);
        cv::Mat bin = crop > 0;
        bin.convertTo(m, CV_32FC1, 1.0 / 255.0);
      }
      b.has_mask.push_back(has);
      masks.push_back(torch::from_blob(m.data, {1, s, s}, torch::kFloat32).clone());
    }
    const auto dev = model.impl_->device;
    b.x = toInput(rgd, model.config()).to(dev);
    b.masks = torch::stack(masks).to(dev);
    return b;
  }

  template <typename T>
  std::vector<T> sample(std::vector<T> v, size_t n) {
    random::shuffle(v.begin(), v.end(), rng);
    if (v.size() > n) v.resize(n);
    return v;
  }

  struct Terms {
    torch::Tensor ggpn, gen, srn, rgpn, pgn;
  };

  /// The five loss terms of a batch, in the order their sampling draws from `rng`.
  Terms losses(const Batch& b) {
    Terms t;
    t.ggpn = ggpnLoss(b);
    t.gen = genLoss(b);
    t.pgn = pgnLoss(b);
    rgnLosses(b, t);
    return t;
  }

  /// GGPN: regress to the nearest ground-truth rectangle.
  torch::Tensor ggpnLoss(const Batch& b) {
    auto& net = model.impl_->net;
    const DsgdConfig& c = model.config();
    const int s = c.input_size, bins = c.angle_bins;
    const auto dev = model.impl_->device;
    const int64_t nb = b.x.size(0);
    auto g = net->ggpn->forward(b.x);
    std::vector<GraspRect> chosen;
    auto pred = g[0].detach().cpu();
    for (int64_t i = 0; i < nb; ++i) {
      auto targets = rectTargets(b.gts[size_t(i)], s);
      auto d = (targets - pred[i].unsqueeze(0)).norm(2, 1) / targets.norm(2, 1).clamp_min(1e-6);
      chosen.push_back(b.gts[size_t(i)][size_t(d.argmin().item<int64_t>())]);
    }
    return (1 - opt.lambda1) * regLoss(g[0], rectTargets(chosen, s).to(dev)) +
           opt.lambda1 * softClsLoss(g[1], angleTargets(chosen, bins, opt.angle_label_sigma_bins).to(dev));
  }

  /// GEN: a ground-truth rectangle (valid) and a known failure of the same image (invalid); without one, the
  /// positive turned by 90° ± 15°, which is only mostly invalid (a ball takes either).
  torch::Tensor genLoss(const Batch& b) {
    auto& net = model.impl_->net;
    const DsgdConfig& c = model.config();
    const auto dev = model.impl_->device;
    const int64_t nb = b.x.size(0);
    std::vector<GraspRect> rects;
    std::vector<int64_t> rows, labels;
    for (int64_t i = 0; i < nb; ++i) {
      const auto& gts = b.gts[size_t(i)];
      const auto& negs = b.negs[size_t(i)];
      GraspRect pos = gts[random::uniformIndex(rng, gts.size())];
      GraspRect neg = pos;
      if (!negs.empty())
        neg = negs[random::uniformIndex(rng, negs.size())];
      else
        neg.angle += std::numbers::pi / 2 + random::uniform(rng, -std::numbers::pi / 12, std::numbers::pi / 12);
      rects.push_back(pos), rects.push_back(neg);
      rows.push_back(i), rows.push_back(i);
      labels.push_back(1), labels.push_back(0);
    }
    auto gi = graspImage(b.x.index_select(0, torch::tensor(rows, torch::kLong).to(dev)), rects, c);
    return clsLoss(net->gen->forward(gi)[0], torch::tensor(labels, torch::kLong).to(dev));
  }

  /// PGN's target maps of one image: [1, S, S] M_xy (1 on the central third, along the opening, of each
  /// rectangle), M_w and M_h there, and M_θ, the covering rectangles' orientations summed and normalised
  /// (distributions for "bins", the mean (cos 2θ, sin 2θ) for "vector").
  struct PgnTargets {
    torch::Tensor xy, w, h, theta;
  };

  PgnTargets pgnTargets(const std::vector<GraspRect>& gts) const {
    const DsgdConfig& c = model.config();
    const int s = c.input_size, bins = c.angle_bins;
    const bool vector = c.pgn_orientation == "vector";
    cv::Mat mxy(s, s, CV_32FC1, cv::Scalar(0)), mw = mxy.clone(), mh = mxy.clone();
    // Summed over the covering rectangles: orientation distributions ("bins") or (cos 2θ, sin 2θ, 1) ("vector").
    auto theta = vector ? torch::zeros({3, s, s}) : torch::zeros({bins, s, s});
    for (const auto& g : gts) {
      GraspRect core = g;
      core.width = std::max(1.0, g.width / 3.0);
      std::vector<cv::Point> pts;
      for (const auto& p : core.corners()) pts.emplace_back(int(std::lround(p[0] * 16)), int(std::lround(p[1] * 16)));
      cv::Mat cover(s, s, CV_8UC1, cv::Scalar(0));
      cv::fillConvexPoly(cover, pts, cv::Scalar(1), cv::LINE_8, 4);
      cv::fillConvexPoly(mxy, pts, cv::Scalar(1.0), cv::LINE_8, 4);
      cv::fillConvexPoly(mw, pts, cv::Scalar(g.width / s), cv::LINE_8, 4);
      cv::fillConvexPoly(mh, pts, cv::Scalar(g.height / s), cv::LINE_8, 4);
      auto covered = torch::from_blob(cover.data, {1, s, s}, torch::kUInt8).to(torch::kFloat32);
      auto d = vector
                   ? torch::tensor({float(std::cos(2 * g.angle)), float(std::sin(2 * g.angle)), 1.0f}).view({3, 1, 1})
                   : torch::tensor(dsgd_loss::angleDistribution(g.angle, bins, opt.angle_label_sigma_bins))
                         .view({bins, 1, 1});
      theta += d * covered;
    }
    auto tensor = [&](const cv::Mat& m) { return torch::from_blob(m.data, {1, s, s}, torch::kFloat32).clone(); };
    PgnTargets t{tensor(mxy), tensor(mw), tensor(mh), {}};
    if (vector)
      t.theta = theta.narrow(0, 0, 2) / theta.narrow(0, 2, 1).clamp_min(1.0);  // mean direction
    else
      t.theta = theta / theta.sum(0, true).clamp_min(1e-12);
    return t;
  }

  /// PGN: maps with the central third (along the opening) of each rectangle positive.
  torch::Tensor pgnLoss(const Batch& b) {
    auto& net = model.impl_->net;
    const bool vector = model.config().pgn_orientation == "vector";
    const auto dev = model.impl_->device;
    const int64_t nb = b.x.size(0);
    std::vector<torch::Tensor> xy, w, h, th;
    for (int64_t i = 0; i < nb; ++i) {
      PgnTargets t = pgnTargets(b.gts[size_t(i)]);
      xy.push_back(t.xy), w.push_back(t.w), h.push_back(t.h);
      th.push_back(t.theta);
    }
    auto p = net->pgn->forward(b.x);
    // M_xy: class-balanced binary cross-entropy. The relative L2 of the sigmoid map (the paper's L_reg)
    // settles on a flat map at the positive-pixel fraction (measured: 0.038 everywhere after 3 epochs on
    // 449 images) because a few percent of the pixels are positive; weighting positives by the
    // negative/positive ratio makes the peaks learnable in a CPU budget.
    // M_w, M_h: L_reg over the positive pixels only (the maps mean nothing elsewhere, as M_θ's ignored
    // labels already say); regressing them to 0 off the grasps shrank every decoded rectangle.
    auto target_xy = torch::stack(xy).to(dev);
    auto positive = target_xy.gt(0.5).to(torch::kFloat32);
    const double n_pos = std::max(1.0, positive.sum().item<double>());
    const double pos_weight = std::clamp((double(positive.numel()) - n_pos) / n_pos, 1.0, 1e4);
    auto bce = torch::nn::functional::binary_cross_entropy_with_logits(
        p.xy, target_xy,
        torch::nn::functional::BinaryCrossEntropyWithLogitsFuncOptions().pos_weight(
            torch::full({1}, pos_weight, p.xy.options())));
    // M_θ: only pixels some rectangle covers carry an orientation. The vector's target is the mean of the
    // covering rectangles' (cos 2θ, sin 2θ): shorter where they disagree (a round rim), zero for a cross.
    auto theta_term =
        vector ? ((p.theta_vector - torch::stack(th).to(dev)).pow(2).sum(1) * positive.squeeze(1)).sum() / n_pos
               : softClsLoss(p.theta, torch::stack(th).to(dev), positive.squeeze(1));
    return bce + regLoss(p.w * positive, torch::stack(w).to(dev)) + regLoss(p.h * positive, torch::stack(h).to(dev)) +
           theta_term;
  }

  /// The SRN's sampled anchors over a batch: decoded and target boxes of the positives, logits and labels of all.
  struct AnchorSamples {
    std::vector<torch::Tensor> reg_pred, reg_tgt, cls_logit, cls_lbl;
  };

  /// The RGPN's sampled regions over a batch, as roiAlign takes them ([K, 5] with the image first), with
  /// their labels and, for the positives, the matched rectangles' targets.
  struct RegionSamples {
    std::vector<torch::Tensor> rois, roi_lbl, roi_gt_rect, roi_gt_theta, roi_has_mask;
    std::vector<int64_t> roi_is_pos;
  };

  /// Image i's anchors, labelled by IoU with its grasps' boxes (the best anchor of each grasp positive), sampled
  /// to srn_anchors_per_image with at most half positive.
  void sampleAnchors(int64_t i, const torch::Tensor& anchors, const torch::Tensor& gt_boxes, const SrnOutputs& srn,
                     AnchorSamples& out) {
    const int s = model.config().input_size;
    const auto dev = model.impl_->device;
    auto iou = boxIou(anchors, gt_boxes);  // [N, G]
    auto [best, match] = iou.max(1);
    auto best_c = best.cpu();
    auto lbl = torch::full({anchors.size(0)}, -1, torch::kLong);
    lbl.masked_fill_(best_c < opt.srn_negative_iou, 0);
    lbl.masked_fill_(best_c >= opt.srn_positive_iou, 1);
    auto match_c = match.cpu();
    auto forced = iou.argmax(0).cpu();  // the best anchor of each ground truth is positive
    for (int64_t gi = 0; gi < forced.size(0); ++gi) {
      lbl[forced[gi].item<int64_t>()] = 1;
      match_c[forced[gi].item<int64_t>()] = gi;
    }
    std::vector<int64_t> pos, neg;
    auto la = lbl.accessor<int64_t, 1>();
    for (int64_t a = 0; a < lbl.size(0); ++a) {
      if (la[a] == 1)
        pos.push_back(a);
      else if (la[a] == 0)
        neg.push_back(a);
    }
    const size_t n = size_t(opt.srn_anchors_per_image);
    pos = sample(pos, n / 2);
    neg = sample(neg, n - pos.size());
    auto pidx = torch::tensor(pos, torch::kLong).to(dev);
    auto nidx = torch::tensor(neg, torch::kLong).to(dev);
    auto decoded = decodeBoxes(anchors.index_select(0, pidx), srn.deltas[i].index_select(0, pidx));
    out.reg_pred.push_back(toCentreSize(decoded) / double(s));
    out.reg_tgt.push_back(toCentreSize(gt_boxes.index_select(0, match_c.index_select(0, pidx.cpu()).to(dev))) /
                          double(s));
    auto all = torch::cat({pidx, nidx});
    out.cls_logit.push_back(srn.scores[i].index_select(0, all));
    out.cls_lbl.push_back(torch::cat({torch::ones({int64_t(pos.size())}, torch::kLong),
                                      torch::zeros({int64_t(neg.size())}, torch::kLong)})
                              .to(dev));
  }

  /// Image i's regions: current proposals plus the ground-truth boxes, labelled by IoU with the grasps' boxes and
  /// sampled to rgpn_rois_per_image with at most half positive.
  void sampleRegions(int64_t i, const torch::Tensor& anchors, const torch::Tensor& gt_boxes, const SrnOutputs& srn,
                     const Batch& b, RegionSamples& out) {
    const DsgdConfig& c = model.config();
    const int s = c.input_size, bins = c.angle_bins;
    const auto dev = model.impl_->device;
    const auto& gts = b.gts[size_t(i)];
    torch::Tensor props;
    {
      torch::NoGradGuard guard;
      SrnOutputs detached{srn.scores.detach(), srn.deltas.detach()};
      props = proposals(c, detached, anchors, i, c.regions).first;
    }
    auto regions = torch::cat({props, gt_boxes});
    auto riou = boxIou(regions, gt_boxes);
    auto [rbest, rmatch] = riou.max(1);
    auto rbest_c = rbest.cpu();
    std::vector<int64_t> rpos, rneg;
    for (int64_t r = 0; r < regions.size(0); ++r)
      (rbest_c[r].item<float>() >= opt.rgpn_positive_iou ? rpos : rneg).push_back(r);
    const size_t nr = size_t(opt.rgpn_rois_per_image);
    rpos = sample(rpos, nr / 2);
    rneg = sample(rneg, nr - rpos.size());
    std::vector<int64_t> chosen = rpos;
    chosen.insert(chosen.end(), rneg.begin(), rneg.end());
    auto cidx = torch::tensor(chosen, torch::kLong).to(dev);
    auto sel = regions.index_select(0, cidx);
    out.rois.push_back(torch::cat({torch::full({sel.size(0), 1}, double(i), sel.options()), sel}, 1));
    out.roi_lbl.push_back(torch::cat(
        {torch::ones({int64_t(rpos.size())}, torch::kLong), torch::zeros({int64_t(rneg.size())}, torch::kLong)}));
    std::vector<GraspRect> matched;
    auto rmatch_c = rmatch.cpu();
    for (int64_t r : rpos) matched.push_back(gts[size_t(rmatch_c[r].item<int64_t>())]);
    if (!matched.empty()) {
      out.roi_gt_rect.push_back(rectTargets(matched, s));
      out.roi_gt_theta.push_back(angleTargets(matched, bins, opt.angle_label_sigma_bins));
    }
    for (size_t k = 0; k < chosen.size(); ++k) out.roi_is_pos.push_back(k < rpos.size() ? 1 : 0);
    out.roi_has_mask.push_back(torch::full({int64_t(rpos.size())}, b.has_mask[size_t(i)] ? 1 : 0, torch::kLong));
  }

  /// RGPN over the sampled regions: the positives' grasp boxes, orientations and segmentation (where the image
  /// has an object mask), and ρ_r over all.
  torch::Tensor rgpnLoss(const torch::Tensor& features, const RegionSamples& regions, const Batch& b) {
    auto& net = model.impl_->net;
    const DsgdConfig& c = model.config();
    const int s = c.input_size;
    const auto dev = model.impl_->device;
    auto all_rois = torch::cat(regions.rois);
    auto out = net->rgn->rgpn(features, all_rois);
    auto is_pos = torch::tensor(regions.roi_is_pos, torch::kLong);
    auto pidx = torch::nonzero(is_pos).flatten().to(dev);
    auto pos_rois = all_rois.index_select(0, pidx);
    auto pred_rect = regionGrasp(pos_rois.narrow(1, 1, 4), out.box.index_select(0, pidx).select(1, 1)) / double(s);
    auto rho_lbl = torch::cat(regions.roi_lbl);
    if (opt.rgn_confidence_target == "grasp")
      rho_lbl = graspCorrectLabels(pred_rect, out.theta.index_select(0, pidx), pos_rois, b, s, is_pos);
    auto loss = regLoss(pred_rect, torch::cat(regions.roi_gt_rect).to(dev)) +
                opt.lambda3 * softClsLoss(out.theta.index_select(0, pidx).select(1, 1),
                                          torch::cat(regions.roi_gt_theta).to(dev)) +
                opt.lambda3 * clsLoss(out.rho, rho_lbl.to(dev));
    auto with_mask = torch::nonzero(torch::cat(regions.roi_has_mask)).flatten().to(dev);
    if (with_mask.size(0) > 0) {
      auto mrois = pos_rois.index_select(0, with_mask);
      auto target = (roiAlign(b.masks, mrois, 1.0, 2 * c.roi_size, 1) > 0.5).to(torch::kFloat32).squeeze(1);
      auto pred = out.seg.index_select(0, pidx).index_select(0, with_mask).select(1, 1);
      loss = loss + segLoss(pred, target);
    }
    return loss;
  }

  /// RGN: SRN over sampled anchors, RGPN over sampled regions (t.srn and t.rgpn). Each image samples its
  /// anchors, then its regions.
  void rgnLosses(const Batch& b, Terms& t) {
    auto& net = model.impl_->net;
    const auto dev = model.impl_->device;
    const int64_t nb = b.x.size(0);
    auto f = net->rgn->base(b.x);
    auto srn = net->rgn->srn(f);
    auto anchors = model.impl_->anchorsFor(f.size(2), f.size(3));
    AnchorSamples anchor_samples;
    RegionSamples regions;
    for (int64_t i = 0; i < nb; ++i) {
      auto gt_boxes = boundingBoxes(b.gts[size_t(i)]).to(dev);
      sampleAnchors(i, anchors, gt_boxes, srn, anchor_samples);
      sampleRegions(i, anchors, gt_boxes, srn, b, regions);
    }
    t.srn = (1 - opt.lambda2) * regLoss(torch::cat(anchor_samples.reg_pred), torch::cat(anchor_samples.reg_tgt)) +
            opt.lambda2 * clsLoss(torch::cat(anchor_samples.cls_logit), torch::cat(anchor_samples.cls_lbl));
    t.rgpn = rgpnLoss(f, regions, b);
  }

  /// ρ_r labels for rgn_confidence_target "grasp" (dsgd_loss::graspConfidenceLabels), one per sampled region of
  /// every image, in `is_pos`'s order; each region's grasp decoded as inference decodes it (class-1 box, most
  /// likely θ bin).
  static torch::Tensor graspCorrectLabels(const torch::Tensor& pred_rect, const torch::Tensor& pos_theta,
                                          const torch::Tensor& pos_rois, const Batch& b, int s,
                                          const torch::Tensor& is_pos) {
    torch::NoGradGuard guard;
    const int bins = int(pos_theta.size(2));
    auto rect = (pred_rect * double(s)).cpu().contiguous();
    auto theta = pos_theta.select(1, 1).argmax(1).cpu();
    auto image = pos_rois.select(1, 0).cpu();
    auto labels = is_pos.clone();
    auto positives = torch::nonzero(is_pos).flatten();
    for (int64_t k = 0; k < positives.size(0); ++k) {
      GraspRect g;
      g.x = rect[k][0].item<double>(), g.y = rect[k][1].item<double>();
      g.width = std::abs(rect[k][2].item<double>()), g.height = std::abs(rect[k][3].item<double>());
      g.angle = dsgd_loss::binAngle(int(theta[k].item<int64_t>()), bins);
      const auto& gts = b.gts[size_t(image[k].item<double>())];
      labels[positives[k].item<int64_t>()] = dsgd_loss::graspConfidenceLabels({g}, {true}, gts)[0];
    }
    return labels;
  }

  static DsgdLosses values(const Terms& t) {
    DsgdLosses l;
    l.ggpn = t.ggpn.item<double>();
    l.gen = t.gen.item<double>();
    l.srn = t.srn.item<double>();
    l.rgpn = t.rgpn.item<double>();
    l.rgn = l.srn + l.rgpn;
    l.pgn = t.pgn.item<double>();
    return l;
  }
};

DsgdTrainer::DsgdTrainer(DsgdModel& model, DsgdTrainOptions options) {
  if (!(options.learning_rate > 0))
    throw std::invalid_argument("dsgd training: learning_rate: expected > 0, got " +
                                std::to_string(options.learning_rate));
  if (!(options.angle_label_sigma_bins >= 0 && std::isfinite(options.angle_label_sigma_bins)))
    throw std::invalid_argument("dsgd training: angle_label_sigma_bins: expected a finite value >= 0, got " +
                                std::to_string(options.angle_label_sigma_bins));
  if (options.srn_anchors_per_image < 2)
    throw std::invalid_argument("dsgd training: srn_anchors_per_image: expected >= 2");
  if (options.rgpn_rois_per_image < 2) throw std::invalid_argument("dsgd training: rgpn_rois_per_image: expected >= 2");
  if (options.rgn_confidence_target != "region" && options.rgn_confidence_target != "grasp")
    throw std::invalid_argument("dsgd training: rgn_confidence_target: expected \"region\" or \"grasp\", got \"" +
                                options.rgn_confidence_target + "\"");
  impl_ = std::make_unique<Impl>(model, options);
}
DsgdTrainer::~DsgdTrainer() = default;

DsgdLosses DsgdTrainer::step(const std::vector<DsgdSample>& batch) {
  FlushDenormalsScope flush_denormals;  // the backward pass runs on this thread too
  auto b = impl_->prepare(batch);
  impl_->model.impl_->net->train();
  auto t = impl_->losses(b);
  // The four networks share no parameters and the GEN's input is built without gradients, so one
  // backward pass over the sum trains GGPN and GEN independently and PGN / RGN end to end.
  impl_->adam.zero_grad();
  (t.ggpn + t.gen + t.srn + t.rgpn + t.pgn).backward();
  impl_->adam.step();
  return Impl::values(t);
}

DsgdLosses DsgdTrainer::evaluate(const std::vector<DsgdSample>& batch) {
  FlushDenormalsScope flush_denormals;
  auto b = impl_->prepare(batch);
  torch::NoGradGuard guard;
  impl_->model.impl_->net->eval();
  return Impl::values(impl_->losses(b));
}

void DsgdTrainer::setLearningRate(double lr) {
  for (auto& group : impl_->adam.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
}

void DsgdTrainer::saveState(const std::string& path) const {
  try {
    torch::serialize::OutputArchive archive;
    impl_->adam.save(archive);
    std::ostringstream rng;
    rng << impl_->rng;
    std::string text = rng.str();
    archive.write("graspbench_trainer_rng",
                  torch::from_blob(text.data(), {int64_t(text.size())}, torch::kUInt8).clone());
    archive.save_to(path);
  } catch (const c10::Error& e) {
    const std::string what = e.what();
    throw std::runtime_error(path + ": cannot write trainer state (" + what.substr(0, what.find('\n')) + ")");
  }
}

void DsgdTrainer::loadState(const std::string& path) {
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path);
    impl_->adam.load(archive);
    torch::Tensor t;
    archive.read("graspbench_trainer_rng", t);
    t = t.contiguous();
    std::istringstream rng(std::string(reinterpret_cast<const char*>(t.data_ptr<std::uint8_t>()), size_t(t.numel())));
    rng >> impl_->rng;
    if (rng.fail()) throw std::runtime_error(path + ": graspbench_trainer_rng: not a generator state");
  } catch (const c10::Error& e) {
    const std::string what = e.what();
    throw std::runtime_error(path + ": not a trainer state for this model (" + what.substr(0, what.find('\n')) + ")");
  }
}

}  // namespace graspbench
