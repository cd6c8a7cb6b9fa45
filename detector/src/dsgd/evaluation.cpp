// Scoring DSGD models on datasets: each branch's top grasp and the selection per image (evaluateDsgd), and
// the selection thresholds chosen on such scores (calibrateDsgdModel; the statistics are threshold_calibration.cpp's).
#include "dsgd/evaluation.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <utility>

namespace graspbench {
namespace {

/// Top grasp of each branch and the selection, scored against the positives.
struct Tally {
  std::size_t images = 0, ggn = 0, pgn = 0, rgn = 0, dsgd = 0, ggn_checked = 0, pgn_checked = 0, rgn_checked = 0;
  std::map<std::string, int> selected;
  double seconds = 0;
  std::vector<DsgdImageOutcome> per_image;

  /// `checked`: the placement check ran on `r` (its *_checked_rank are set).
  void add(const std::string& id, const DsgdResult& r, const std::vector<GraspRect>& gt, const MetricOptions& m,
           bool checked) {
    auto top = [&](const std::vector<GraspRect>& list) { return !list.empty() && graspCorrect(list.front(), gt, m); };
    // The checked pick's verdict, read from the candidates' (each scored once below).
    auto pick = [](const std::vector<DsgdImageOutcome::Candidate>& list, int rank) {
      return !list.empty() && list[size_t(rank)].correct;
    };
    auto first = [](const std::vector<GraspRect>& list) {
      return list.empty() ? std::nullopt : std::optional(list.front());
    };
    DsgdImageOutcome o;
    o.id = id, o.positives = gt.size(), o.selected_branch = r.selected_branch, o.selected_rank = r.selected_rank;
    o.ggn = first(r.ggn), o.pgn = first(r.pgn), o.rgn = first(r.rgn);
    o.ggn_correct = top(r.ggn), o.pgn_correct = top(r.pgn), o.rgn_correct = top(r.rgn);
    o.dsgd_correct = !r.selected_branch.empty() && graspCorrect(r.selected, gt, m);
    for (const auto& [list, out] :
         {std::pair{&r.ggn, &o.ggn_candidates}, {&r.pgn, &o.pgn_candidates}, {&r.rgn, &o.rgn_candidates}})
      for (const GraspRect& g : *list) out->push_back({g, graspCorrect(g, gt, m)});
    if (checked) {
      o.ggn_checked_correct = pick(o.ggn_candidates, r.ggn_checked_rank),
      o.pgn_checked_correct = pick(o.pgn_candidates, r.pgn_checked_rank);
      o.rgn_checked_correct = pick(o.rgn_candidates, r.rgn_checked_rank);
    }
    ++images;
    ggn += o.ggn_correct, pgn += o.pgn_correct, rgn += o.rgn_correct, dsgd += o.dsgd_correct;
    ggn_checked += branchCorrectAsExecuted(o, "ggn"), pgn_checked += branchCorrectAsExecuted(o, "pgn");
    rgn_checked += branchCorrectAsExecuted(o, "rgn");
    ++selected[r.selected_branch];
    per_image.push_back(std::move(o));
  }

  DsgdAccuracy accuracy() const {
    DsgdAccuracy a;
    a.images = images;
    const double n = std::max<std::size_t>(1, images);
    a.ggn = ggn / n, a.pgn = pgn / n, a.rgn = rgn / n, a.dsgd = dsgd / n;
    a.ggn_checked = ggn_checked / n, a.pgn_checked = pgn_checked / n, a.rgn_checked = rgn_checked / n;
    a.selected = selected;
    a.per_image = per_image;
    a.ms_per_image = images ? 1000.0 * seconds / double(images) : 0.0;
    return a;
  }
};

}  // namespace

namespace dsgd {

std::vector<CachedView> cacheViews(const Dataset& d, const CameraIntrinsics& intr, const DsgdConfig& config,
                                   const DsgdOptions& o) {
  const int input_size = config.input_size;
  std::vector<CachedView> out;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const RgbdImage img = d.loadImage(i, intr);
    const cv::Mat rgd = makeRgdImage(img.rgb, img.depth);
    CachedView v;
    v.crop = squareCrop(rgd.cols, rgd.rows, input_size, dsgdCropSide(config, rgd.cols, rgd.rows));
    v.rgd = applyCrop(rgd, v.crop, input_size);
    v.positives = d.samples[i].positives;
    v.id = d.samples[i].id;
    if (placementCheckRuns(o, intr))
      v.regions.emplace(objectMask(heightAboveSupport(img, {}, "dsgd"), o.placement_min_height));
    out.push_back(std::move(v));
  }
  return out;
}

DsgdAccuracy scoreViews(DsgdModel& model, const std::vector<CachedView>& views, const DsgdOptions& o,
                        const MetricOptions& m) {
  Tally tally;
  for (const auto& v : views) {
    const auto t0 = Clock::now();
    DsgdResult r = model.inferRgd(v.rgd, o);
    for (auto* list : {&r.ggn, &r.pgn, &r.rgn})
      for (auto& g : *list) g = v.crop.toOriginal(g);
    if (!r.selected_branch.empty()) r.selected = v.crop.toOriginal(r.selected);
    if (v.regions) applyPlacementCheck(r, *v.regions, o);
    tally.seconds += secondsSince(t0);
    tally.add(v.id, r, v.positives, m, v.regions.has_value());
  }
  return tally.accuracy();
}

DsgdCalibration calibrateOnViews(DsgdModel& model, const std::vector<CachedView>& views, const DsgdOptions& o,
                                 const MetricOptions& m, double significance) {
  DsgdCalibration c;
  c.branches = scoreViews(model, views, o, m);
  c.choice = calibrateDsgdThresholds(c.branches.per_image, 0.01, significance);
  model.setSelectionThresholds(c.choice.rgn_threshold, c.choice.pgn_threshold);
  return c;
}

}  // namespace dsgd

DsgdCalibration calibrateDsgdModel(DsgdModel& model, const Dataset& images, const CameraIntrinsics& intrinsics,
                                   const DsgdOptions& options, const MetricOptions& metric, double significance) {
  if (images.size() == 0) throw std::invalid_argument("calibrateDsgdModel: expected at least one image, got none");
  return dsgd::calibrateOnViews(model, dsgd::cacheViews(images, intrinsics, model.config(), options), options, metric,
                                significance);
}

DsgdAccuracy evaluateDsgd(DsgdModel model, const Dataset& dataset, const CameraIntrinsics& intrinsics,
                          const DsgdOptions& options, const MetricOptions& metric) {
  DsgdDetector detector(std::move(model), options);
  Tally tally;
  for (std::size_t i = 0; i < dataset.size(); ++i) {
    const RgbdImage image = dataset.loadImage(i, intrinsics);
    const auto t0 = dsgd::Clock::now();
    const DsgdResult r = detector.detectAll(image);
    tally.seconds += dsgd::secondsSince(t0);
    tally.add(dataset.samples[i].id, r, dataset.samples[i].positives, metric,
              placementCheckRuns(options, image.intrinsics));
  }
  return tally.accuracy();
}

}  // namespace graspbench
