// DSGD training runs (recipe, augmentation, checkpoints, resume) and evaluation; docs/training.md.
#include "graspbench/detector/dsgd_training.hpp"

#include <ATen/Parallel.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iomanip>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dsgd/preprocess.hpp"
#include "graspbench/detector/table_objects.hpp"
#include "graspbench/common/cores.hpp"
#include "graspbench/common/atomic_file.hpp"
#include "graspbench/common/camera_file.hpp"
#include "graspbench/common/fnv1a.hpp"
#include "graspbench/common/random.hpp"

namespace graspbench {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kCheckpointFormat = "graspbench-dsgd-checkpoint";
constexpr int kCheckpointVersion = 1;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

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

void setThreads(int threads) {
  at::set_num_threads(threadsOrAllCores(threads));
  dsgd::limitBlasThreads();
}

/// A training image at the scale where the network's square crop needs no resizing: the crop (the
/// configuration's crop_fraction of the shorter side) becomes input_size; the rest of the image is kept so
/// that rotations bring real pixels into the crop. Grasps follow the same pixel-centre mapping x' = (x + 0.5)·s − 0.5.
DsgdSample scaledSample(const RgbdImage& image, const std::vector<GraspRect>& positives,
                        const std::vector<GraspRect>& negatives, const cv::Mat& mask, int input_size,
                        double crop_fraction) {
  const int w = image.rgb.cols, h = image.rgb.rows;
  const double scale = crop_fraction * std::min(w, h) / input_size;  // original pixels per scaled pixel
  const int w2 = std::max(input_size, int(std::lround(w / scale))),
            h2 = std::max(input_size, int(std::lround(h / scale)));
  DsgdSample s;
  s.image.intrinsics = image.intrinsics;
  cv::resize(image.rgb, s.image.rgb, {w2, h2}, 0, 0, scale > 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::resize(image.depth, s.image.depth, {w2, h2}, 0, 0, cv::INTER_NEAREST);
  if (!mask.empty()) cv::resize(mask, s.object_mask, {w2, h2}, 0, 0, cv::INTER_NEAREST);
  const double sx = double(w2) / w, sy = double(h2) / h;
  const cv::Matx23d m(sx, 0, 0.5 * sx - 0.5, 0, sy, 0.5 * sy - 0.5);
  for (const auto& g : positives) s.grasps.push_back(transformRect(g, m));
  for (const auto& g : negatives) s.negatives.push_back(transformRect(g, m));
  return s;
}

/// The objects' mask written beside a Cornell sample (`pcdNNNNmask.png`, nonzero on objects) when present
/// and of the image's size, for the RGN's segmentation loss; empty otherwise (the loss is then left out).
cv::Mat sampleMask(const GraspSample& sample, const cv::Size& size,
                   const std::function<void(const std::string&)>& say) {
  const fs::path file = sample.rgb_path.parent_path() / (sample.id + "mask.png");
  if (!fs::exists(file)) return {};
  cv::Mat m = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (m.empty() || m.size() != size) {
    say("note: " + file.string() + ": unreadable or not " + std::to_string(size.width) + "x" +
        std::to_string(size.height) + "; no segmentation target for this image");
    return {};
  }
  return m > 0;
}

/// Grasps whose centre lies inside the centred input_size square the trainer crops (scale 1).
std::vector<GraspRect> inView(const std::vector<GraspRect>& grasps, int w, int h, int input_size) {
  const double x0 = (w - input_size) / 2, y0 = (h - input_size) / 2;
  std::vector<GraspRect> out;
  for (const auto& g : grasps)
    if (g.x - x0 >= 0 && g.y - y0 >= 0 && g.x - x0 < input_size && g.y - y0 < input_size && g.width > 0 && g.height > 0)
      out.push_back(g);
  return out;
}

/// A validation image ready for the network: the cropped RGD and the mapping back to image pixels.
struct CachedView {
  cv::Mat rgd;
  dsgd::CropTransform crop;
  std::vector<GraspRect> positives;  // image pixels
  std::string id;
  std::optional<ObjectRegions> regions;  // for the placement check; unset without intrinsics or with the check off
};

std::vector<CachedView> cacheViews(const Dataset& d, const CameraIntrinsics& intr, const DsgdConfig& config,
                                   const DsgdOptions& o) {
  const int input_size = config.input_size;
  std::vector<CachedView> out;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const RgbdImage img = d.loadImage(i, intr);
    const cv::Mat rgd = makeRgdImage(img.rgb, img.depth);
    CachedView v;
    v.crop = dsgd::squareCrop(rgd.cols, rgd.rows, input_size, dsgdCropSide(config, rgd.cols, rgd.rows));
    v.rgd = dsgd::applyCrop(rgd, v.crop, input_size);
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

/// Scores the views and stores in the model the thresholds calibrateDsgdThresholds chooses on them.
DsgdCalibration calibrateOnViews(DsgdModel& model, const std::vector<CachedView>& views, const DsgdOptions& o,
                                 const MetricOptions& m, double significance) {
  DsgdCalibration c;
  c.branches = scoreViews(model, views, o, m);
  c.choice = calibrateDsgdThresholds(c.branches.per_image, 0.01, significance);
  model.setSelectionThresholds(c.choice.rgn_threshold, c.choice.pgn_threshold);
  return c;
}

nlohmann::json toJson(const DsgdEpochRecord& r) {
  nlohmann::json j = {{"epoch", r.epoch},
                      {"learning_rate", r.learning_rate},
                      {"train_images", r.train_images},
                      {"loss",
                       {{"ggpn", r.loss.ggpn},
                        {"gen", r.loss.gen},
                        {"srn", r.loss.srn},
                        {"rgpn", r.loss.rgpn},
                        {"rgn", r.loss.rgn},
                        {"pgn", r.loss.pgn}}},
                      {"seconds", r.seconds}};
  if (r.val)
    j["val"] = {{"images", r.val->images},
                {"ggn", r.val->ggn},
                {"pgn", r.val->pgn},
                {"rgn", r.val->rgn},
                {"dsgd", r.val->dsgd},
                {"selected", r.val->selected},
                {"ms_per_image", r.val->ms_per_image}};
  return j;
}

DsgdEpochRecord recordFromJson(const nlohmann::json& j) {
  DsgdEpochRecord r;
  r.epoch = j.at("epoch").get<int>();
  r.learning_rate = j.at("learning_rate").get<double>();
  r.train_images = j.at("train_images").get<std::size_t>();
  const auto& l = j.at("loss");
  r.loss.ggpn = l.at("ggpn"), r.loss.gen = l.at("gen"), r.loss.srn = l.at("srn"), r.loss.rgpn = l.at("rgpn");
  r.loss.rgn = l.at("rgn"), r.loss.pgn = l.at("pgn");
  r.seconds = j.at("seconds").get<double>();
  if (j.contains("val")) {
    const auto& v = j["val"];
    DsgdAccuracy a;
    a.images = v.at("images"), a.ggn = v.at("ggn"), a.pgn = v.at("pgn"), a.rgn = v.at("rgn"), a.dsgd = v.at("dsgd");
    a.selected = v.at("selected").get<std::map<std::string, int>>();
    a.ms_per_image = v.at("ms_per_image");
    r.val = a;
  }
  return r;
}

/// The run settings a checkpoint must share with a resumed run (everything that changes the result).
nlohmann::json runSettings(const DsgdTrainRunOptions& o, const std::string& train_ids_hash) {
  nlohmann::json settings = {{"config", nlohmann::json::parse(o.config.toJson())},
                             {"seed", o.seed},
                             {"batch", o.batch},
                             {"split", o.split},
                             {"val_split", o.val_split},
                             {"limit", o.limit ? nlohmann::json(*o.limit) : nlohmann::json()},
                             {"learning_rate", o.learning_rate},
                             {"weight_decay", o.weight_decay},
                             {"rotation_max_deg", o.rotation_max_deg},
                             {"angle_label_sigma_bins", o.angle_label_sigma_bins},
                             {"train_ids_fnv1a64", train_ids_hash}};
  // Settings added since the first checkpoints, each only where it is not its default, so those still resume.
  if (o.rgn_confidence_target != DsgdTrainOptions{}.rgn_confidence_target)
    settings["rgn_confidence_target"] = o.rgn_confidence_target;
  if (!o.init.empty()) settings["init_fnv1a64"] = fileFnv1a64(o.init);
  return settings;
}

std::string duration(double s) {
  if (!std::isfinite(s)) return "?";
  char b[32];
  if (s < 60)
    std::snprintf(b, sizeof b, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(b, sizeof b, "%dm%02ds", int(s) / 60, int(s) % 60);
  else
    std::snprintf(b, sizeof b, "%dh%02dm", int(s) / 3600, int(s) % 3600 / 60);
  return b;
}

Dataset limited(Dataset d, const std::optional<int>& limit) {
  if (limit && int(d.samples.size()) > *limit) d.samples.resize(size_t(*limit));
  return d;
}

}  // namespace

// ================================================================ pieces
double dsgdLearningRate(int epoch, int epochs, double base) {
  if (epochs < 1) throw std::invalid_argument("dsgdLearningRate: epochs: expected >= 1, got " + std::to_string(epochs));
  // Integer comparisons (2e >= E, 4e >= 3E) avoid rounding at the boundaries.
  if (4 * epoch >= 3 * epochs) return base / 100.0;
  if (2 * epoch >= epochs) return base / 10.0;
  return base;
}

GraspRect transformRect(const GraspRect& rect, const cv::Matx23d& m) {
  auto c = rect.corners();
  for (auto& p : c) {
    const double x = p[0], y = p[1];
    p = {m(0, 0) * x + m(0, 1) * y + m(0, 2), m(1, 0) * x + m(1, 1) * y + m(1, 2)};
  }
  GraspRect out = GraspRect::fromCorners(c);
  out.confidence = rect.confidence;
  out.branch = rect.branch;
  return out;
}

cv::Matx23d imageRotation(int width, int height, double angle) {
  const cv::Mat m = cv::getRotationMatrix2D(cv::Point2f(float((width - 1) / 2.0), float((height - 1) / 2.0)),
                                            angle * 180.0 / std::numbers::pi, 1.0);
  // getRotationMatrix2D takes a float centre; rebuild the translation in double precision.
  const double cx = (width - 1) / 2.0, cy = (height - 1) / 2.0, a = m.at<double>(0, 0), b = m.at<double>(0, 1);
  return cv::Matx23d(a, b, (1 - a) * cx - b * cy, -b, a, b * cx + (1 - a) * cy);
}

DsgdSample rotateSample(const DsgdSample& s, double angle) {
  const int w = s.image.rgb.cols, h = s.image.rgb.rows;
  const cv::Matx23d m = imageRotation(w, h, angle);
  DsgdSample out;
  out.image.intrinsics = s.image.intrinsics;
  cv::warpAffine(s.image.rgb, out.image.rgb, m, {w, h}, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::warpAffine(s.image.depth, out.image.depth, m, {w, h}, cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  if (!s.object_mask.empty())
    cv::warpAffine(s.object_mask, out.object_mask, m, {w, h}, cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
  for (const auto& g : s.grasps) out.grasps.push_back(transformRect(g, m));
  for (const auto& g : s.negatives) out.negatives.push_back(transformRect(g, m));
  return out;
}

double augmentationAngle(unsigned long long seed, int epoch, std::size_t index, double max_angle) {
  if (!(max_angle > 0)) return 0.0;
  std::seed_seq seq{std::uint32_t(seed),
                    std::uint32_t(seed >> 32),
                    std::uint32_t(epoch),
                    std::uint32_t(index),
                    std::uint32_t(std::uint64_t(index) >> 32),
                    0x726f74u /* "rot" */};
  std::mt19937_64 rng(seq);
  return random::uniform(rng, -max_angle, max_angle);
}

CameraIntrinsics readDatasetCamera(const fs::path& root, std::string* note) {
  const fs::path file = root / "camera.json";
  CameraIntrinsics c;
  if (!fs::exists(file)) {
    if (note)
      *note =
          file.string() + ": not found; using the Kinect intrinsics fx = fy = 570.3, cx = 319.5, cy = 239.5, 640x480";
    return c;
  }
  // The format `render` writes; a dataset's file may give only some of the intrinsics (the rest: Kinect's).
  const CameraFile f = readCameraFile(file, {.require_intrinsics = false});
  c.width = f.width, c.height = f.height, c.fx = f.fx, c.fy = f.fy, c.cx = f.cx, c.cy = f.cy;
  return c;
}

std::string dsgdEpochCsvHeader() {
  return "epoch,learning_rate,train_images,loss_ggpn,loss_gen,loss_srn,loss_rgpn,loss_rgn,loss_pgn,"
         "val_images,val_ggn,val_pgn,val_rgn,val_dsgd,seconds";
}

std::string dsgdEpochCsvRow(const DsgdEpochRecord& r) {
  char b[512];
  std::snprintf(b, sizeof b, "%d,%.6g,%zu,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,", r.epoch, r.learning_rate, r.train_images,
                r.loss.ggpn, r.loss.gen, r.loss.srn, r.loss.rgpn, r.loss.rgn, r.loss.pgn);
  std::string s = b;
  if (r.val) {
    std::snprintf(b, sizeof b, "%zu,%.4f,%.4f,%.4f,%.4f,", r.val->images, r.val->ggn, r.val->pgn, r.val->rgn,
                  r.val->dsgd);
    s += b;
  } else {
    s += ",,,,,";
  }
  std::snprintf(b, sizeof b, "%.3f", r.seconds);
  return s + b;
}

// ================================================================ training
DsgdTrainRunResult trainDsgd(const DsgdTrainRunOptions& options) {
  DsgdTrainRunOptions o = options;
  if (o.epochs < 1) throw std::invalid_argument("epochs: expected >= 1, got " + std::to_string(o.epochs));
  if (o.batch < 1) throw std::invalid_argument("batch: expected >= 1, got " + std::to_string(o.batch));
  if (o.threads < 0) throw std::invalid_argument("threads: expected >= 0, got " + std::to_string(o.threads));
  if (o.limit && *o.limit < 1) throw std::invalid_argument("limit: expected >= 1, got " + std::to_string(*o.limit));
  if (o.stop_after && *o.stop_after < 1)
    throw std::invalid_argument("stop_after: expected >= 1, got " + std::to_string(*o.stop_after));
  if (!(o.rotation_max_deg >= 0 && o.rotation_max_deg <= 180))
    throw std::invalid_argument("rotation_max_deg: expected in [0, 180], got " + std::to_string(o.rotation_max_deg));
  if (o.out.empty()) throw std::invalid_argument("out: expected a model file path");
  if (!fs::is_directory(o.data)) throw std::invalid_argument(o.data.string() + ": data: no such folder");
  // A fine-tuned model keeps the architecture of the one it starts from.
  std::optional<DsgdModel> init_model;
  if (!o.init.empty()) {
    if (!fs::is_regular_file(o.init)) throw std::invalid_argument(o.init.string() + ": init: no such model file");
    try {
      init_model.emplace(DsgdModel::load(o.init.string()));
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string("init: ") + e.what());
    }
    o.config = init_model->config();
  }
  o.config.validate("config");
  std::ostream* log = o.log;
  auto say = [&](const std::string& line) {
    if (log) *log << line << "\n" << std::flush;
  };

  Dataset all;
  try {
    all = readDataset(o.data, {.warn = [&](const std::string& w) { say("note: " + w); }});
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(o.data.string() + ": data: " + e.what());
  }
  const Dataset train = limited(datasetSplit(all, o.split), o.limit);
  if (train.samples.empty()) throw std::invalid_argument(o.data.string() + ": split '" + o.split + "': no samples");
  std::optional<Dataset> val;
  if (!o.val_split.empty()) val = limited(datasetSplit(all, o.val_split), o.limit);
  std::string camera_note;
  const CameraIntrinsics intr = readDatasetCamera(o.data, &camera_note);
  if (!camera_note.empty()) say("note: " + camera_note);

  std::string joined;
  for (const auto& s : train.samples) joined += s.id + "\n";
  const nlohmann::json settings = runSettings(o, hex64(fnv1a64(joined)));

  const fs::path ckpt = o.out.string() + ".ckpt", csv = o.out.string() + ".csv", state_file = ckpt / "state.json";
  DsgdTrainRunResult result;
  result.model = o.out, result.csv = csv, result.checkpoint = ckpt;
  if (o.out.has_parent_path()) fs::create_directories(o.out.parent_path());

  setThreads(o.threads);
  const int s = o.config.input_size;

  // Model, trainer and history: fresh or from the checkpoint.
  std::optional<DsgdModel> model;
  int start_epoch = 0;
  nlohmann::json state = nlohmann::json::object();
  if (o.resume) {
    if (!fs::exists(state_file))
      throw std::invalid_argument(state_file.string() + ": no checkpoint to resume (train without --resume first)");
    std::ifstream in(state_file);
    state = nlohmann::json::parse(in, nullptr, false);
    if (state.is_discarded() || !state.is_object() || state.value("format", "") != kCheckpointFormat)
      throw std::invalid_argument(state_file.string() + ": not a DSGD checkpoint state file");
    if (state.value("version", 0) != kCheckpointVersion)
      throw std::invalid_argument(state_file.string() + ": version: expected " + std::to_string(kCheckpointVersion) +
                                  ", got " + state["version"].dump());
    for (const auto& [key, value] : settings.items())
      if (!state["settings"].contains(key) || state["settings"][key] != value)
        throw std::invalid_argument(state_file.string() + ": settings." + key + ": the checkpoint has " +
                                    (state["settings"].contains(key) ? state["settings"][key].dump() : "nothing") +
                                    ", this run has " + value.dump() + " (resume with the same settings)");
    for (const auto& [key, value] : state["settings"].items())
      if (!settings.contains(key))
        throw std::invalid_argument(state_file.string() + ": settings." + key + ": the checkpoint has " + value.dump() +
                                    ", this run has nothing (resume with the same settings)");
    start_epoch = state.at("epoch").get<int>();
    if (state.at("epochs").get<int>() != o.epochs)
      say("note: " + state_file.string() + ": the checkpoint was made for " + state["epochs"].dump() +
          " epochs, continuing to " + std::to_string(o.epochs) + " (the learning-rate schedule follows the new total)");
    try {
      model.emplace(DsgdModel::load((ckpt / state.at("model").get<std::string>()).string()));
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(e.what());
    }
    for (const auto& r : state.at("history")) result.epochs.push_back(recordFromJson(r));
  } else {
    if (fs::exists(state_file))
      throw std::invalid_argument(ckpt.string() +
                                  ": a checkpoint exists; pass --resume to continue it or remove the folder");
    if (init_model)
      model.emplace(std::move(*init_model));
    else
      model.emplace(DsgdModel::create(o.config, o.seed));
  }
  DsgdTrainer trainer(*model, {.learning_rate = o.learning_rate,
                               .weight_decay = o.weight_decay,
                               .angle_label_sigma_bins = o.angle_label_sigma_bins,
                               .rgn_confidence_target = o.rgn_confidence_target,
                               .seed = o.seed});
  if (o.resume) {
    try {
      trainer.loadState((ckpt / state.at("trainer").get<std::string>()).string());
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(e.what());
    }
  }

  const int end_epoch = std::min(o.epochs, o.stop_after.value_or(o.epochs));
  if (start_epoch >= end_epoch) {
    say("nothing to do: the checkpoint has " + std::to_string(start_epoch) + " epochs");
  }
  std::vector<CachedView> views;  // validation images, network input
  if (start_epoch < end_epoch) {
    // Preload: decode every image once; training images at the scale of the network's crop.
    const auto t_load = Clock::now();
    std::vector<DsgdSample> cache;
    std::vector<std::size_t> cache_index;  // position in `train` (seeds the augmentation)
    std::size_t dropped = 0, masks = 0;
    for (std::size_t i = 0; i < train.size(); ++i) {
      const RgbdImage img = train.loadImage(i, intr);
      DsgdSample smp =
          scaledSample(img, train.samples[i].positives, train.samples[i].negatives,
                       sampleMask(train.samples[i], img.rgb.size(), say), s, model->config().crop_fraction);
      masks += !smp.object_mask.empty();
      smp.grasps = inView(smp.grasps, smp.image.rgb.cols, smp.image.rgb.rows, s);
      smp.negatives = inView(smp.negatives, smp.image.rgb.cols, smp.image.rgb.rows, s);
      if (smp.grasps.empty()) {
        ++dropped;
        continue;
      }
      cache.push_back(std::move(smp));
      cache_index.push_back(i);
    }
    result.images_with_masks = masks;
    if (dropped)
      say("note: " + std::to_string(dropped) +
          " training images have no positive rectangle inside the network's centre crop; skipped");
    if (cache.empty())
      throw std::invalid_argument(o.data.string() + ": split '" + o.split +
                                  "': no image has a positive rectangle inside the centre crop");
    if (val) views = cacheViews(*val, intr, model->config(), o.inference);
    say("loaded " + std::to_string(cache.size()) + " training images (" + std::to_string(masks) +
        " with object masks) and " + std::to_string(views.size()) + " validation images in " +
        duration(secondsSince(t_load)));
    DsgdOptions inference = o.inference;
    inference.threads = o.threads;

    const double max_angle = o.rotation_max_deg * std::numbers::pi / 180.0;
    for (int epoch = start_epoch; epoch < end_epoch; ++epoch) {
      const auto t0 = Clock::now();
      DsgdEpochRecord rec;
      rec.epoch = epoch + 1;
      rec.learning_rate = dsgdLearningRate(epoch, o.epochs, o.learning_rate);
      trainer.setLearningRate(rec.learning_rate);
      std::vector<std::size_t> order(cache.size());
      std::iota(order.begin(), order.end(), 0);
      std::seed_seq seq{std::uint32_t(o.seed), std::uint32_t(o.seed >> 32), std::uint32_t(epoch),
                        0x6f7264u /* "ord" */};
      std::mt19937_64 shuffle_rng(seq);
      random::shuffle(order.begin(), order.end(), shuffle_rng);
      const std::size_t batches = (order.size() + size_t(o.batch) - 1) / size_t(o.batch);
      for (std::size_t b = 0; b < batches; ++b) {
        std::vector<DsgdSample> batch;
        for (std::size_t k = b * size_t(o.batch); k < std::min(order.size(), (b + 1) * size_t(o.batch)); ++k) {
          const DsgdSample& base = cache[order[k]];
          DsgdSample r = rotateSample(base, augmentationAngle(o.seed, epoch, cache_index[order[k]], max_angle));
          r.grasps = inView(r.grasps, r.image.rgb.cols, r.image.rgb.rows, s);
          r.negatives = inView(r.negatives, r.image.rgb.cols, r.image.rgb.rows, s);
          batch.push_back(r.grasps.empty() ? base : std::move(r));  // rotated out of view: use the original
        }
        const DsgdLosses l = trainer.step(batch);
        const double n = double(batch.size());
        rec.loss.ggpn += n * l.ggpn, rec.loss.gen += n * l.gen, rec.loss.srn += n * l.srn;
        rec.loss.rgpn += n * l.rgpn, rec.loss.rgn += n * l.rgn, rec.loss.pgn += n * l.pgn;
        rec.train_images += batch.size();
        if (log && o.log_tty) {
          const double el = secondsSince(t0);
          const int width = 30, filled = int(width * (b + 1) / batches);
          char line[256];
          std::snprintf(line, sizeof line, "\r[%s%s] epoch %d/%d batch %zu/%zu  loss %.3f  elapsed %s  ETA %s   ",
                        std::string(size_t(filled), '#').c_str(), std::string(size_t(width - filled), '.').c_str(),
                        rec.epoch, o.epochs, b + 1, batches, l.ggpn + l.gen + l.rgn + l.pgn, duration(el).c_str(),
                        duration(el / double(b + 1) * double(batches - b - 1)).c_str());
          *log << line << std::flush;
        }
      }
      const double n = double(rec.train_images);
      rec.loss.ggpn /= n, rec.loss.gen /= n, rec.loss.srn /= n, rec.loss.rgpn /= n, rec.loss.rgn /= n,
          rec.loss.pgn /= n;
      if (val) rec.val = scoreViews(*model, views, inference, o.metric);
      rec.seconds = secondsSince(t0);
      result.epochs.push_back(rec);

      // Checkpoint: new files first, then the state file (renamed into place), then the old files go.
      fs::create_directories(ckpt);
      char tag[32];
      std::snprintf(tag, sizeof tag, "%04d", rec.epoch);
      const std::string model_name = std::string("model-") + tag + ".dsgd",
                        trainer_name = std::string("trainer-") + tag + ".pt";
      model->save((ckpt / model_name).string());
      trainer.saveState((ckpt / trainer_name).string());
      nlohmann::json history = nlohmann::json::array();
      for (const auto& r : result.epochs) history.push_back(toJson(r));
      const std::string old_model = state.value("model", ""), old_trainer = state.value("trainer", "");
      state = {{"format", kCheckpointFormat}, {"version", kCheckpointVersion},
               {"epoch", rec.epoch},          {"epochs", o.epochs},
               {"settings", settings},        {"model", model_name},
               {"trainer", trainer_name},     {"history", history}};
      writeFileAtomically(state_file, state.dump(1) + "\n");
      std::error_code ec;
      if (!old_model.empty() && old_model != model_name) fs::remove(ckpt / old_model, ec);
      if (!old_trainer.empty() && old_trainer != trainer_name) fs::remove(ckpt / old_trainer, ec);
      std::string table = dsgdEpochCsvHeader() + "\n";
      for (const auto& r : result.epochs) table += dsgdEpochCsvRow(r) + "\n";
      writeFileAtomically(csv, table);

      if (log) {
        char line[512];
        std::snprintf(line, sizeof line, "%sepoch %d/%d  lr %.3g  loss ggpn %.4f gen %.4f srn %.4f rgpn %.4f pgn %.4f",
                      o.log_tty ? "\r" : "", rec.epoch, o.epochs, rec.learning_rate, rec.loss.ggpn, rec.loss.gen,
                      rec.loss.srn, rec.loss.rgpn, rec.loss.pgn);
        std::string out = line;
        if (rec.val) {
          std::snprintf(line, sizeof line, "  val ggn %.3f pgn %.3f rgn %.3f dsgd %.3f (%zu images)", rec.val->ggn,
                        rec.val->pgn, rec.val->rgn, rec.val->dsgd, rec.val->images);
          out += line;
        }
        std::snprintf(line, sizeof line, "  %.1f s", rec.seconds);
        say(out + line + (o.log_tty ? "          " : ""));
      }
    }
  }
  const int done = result.epochs.empty() ? 0 : result.epochs.back().epoch;
  if (done >= o.epochs) {
    if (val && o.calibrate_thresholds) {
      if (views.empty()) views = cacheViews(*val, intr, model->config(), o.inference);
      DsgdOptions inference = o.inference;
      inference.threads = o.threads;
      const DsgdThresholdChoice c = calibrateOnViews(*model, views, inference, o.metric, 0.05).choice;
      result.thresholds = c;
      say("on " + std::to_string(c.images) + " validation images, " + describeDsgdThresholdChoice(c));
    }
    replaceFileAtomically(o.out, [&](const fs::path& tmp) { model->save(tmp.string()); });
    result.finished = true;
  }
  return result;
}

// ================================================================ selection thresholds
std::string describeDsgdThresholdChoice(const DsgdThresholdChoice& c) {
  char line[512];
  std::snprintf(
      line, sizeof line,
      "selection thresholds: rgn %.2f, pgn %.2f (dsgd %.1f%%). Best switching %.1f%% (%.1f%% with the paper's "
      "0.95 / 0.90), %s alone %.1f%%: switching right on %d images where the %s is wrong and wrong on %d, "
      "sign test p = %.3f, %s",
      c.rgn_threshold, c.pgn_threshold, 100 * c.accuracy, 100 * c.switching_accuracy, 100 * c.paper_accuracy,
      c.best_branch.c_str(), 100 * c.best_branch_accuracy, c.switching_gains, c.best_branch.c_str(), c.switching_losses,
      c.sign_test_p, c.switching ? "switching kept" : ("not significant, so the " + c.best_branch + " alone").c_str());
  return line;
}

bool branchCorrectAsExecuted(const DsgdImageOutcome& o, const std::string& branch) {
  if (branch == "rgn") return o.rgn_checked_correct.value_or(o.rgn_correct);
  if (branch == "pgn") return o.pgn_checked_correct.value_or(o.pgn_correct);
  if (branch == "ggn") return o.ggn_checked_correct.value_or(o.ggn_correct);
  return false;  // "": nothing proposed
}

SwitchingHeadroom switchingHeadroom(const std::vector<DsgdImageOutcome>& images, const std::string& branch) {
  const std::string names[] = {"rgn", "pgn", "ggn"};
  if (std::find(std::begin(names), std::end(names), branch) == std::end(names))
    throw std::invalid_argument("switchingHeadroom: branch: expected rgn, pgn or ggn, got '" + branch + "'");
  SwitchingHeadroom h;
  for (const auto& o : images) {
    if (branchCorrectAsExecuted(o, branch)) continue;
    ++h.misses;
    h.recoverable += std::any_of(std::begin(names), std::end(names), [&](const std::string& other) {
      return other != branch && branchCorrectAsExecuted(o, other);
    });
  }
  return h;
}

double oneSidedSignTestP(int gains, int losses) {
  if (gains < 0 || losses < 0)
    throw std::invalid_argument("oneSidedSignTestP: expected counts >= 0, got " + std::to_string(gains) + " and " +
                                std::to_string(losses));
  const int trials = gains + losses;
  if (trials == 0) return 1.0;
  double p = 0.0;  // P(X >= gains) for X ~ Binomial(trials, 1/2)
  for (int x = gains; x <= trials; ++x)
    p += std::exp(std::lgamma(trials + 1.0) - std::lgamma(x + 1.0) - std::lgamma(trials - x + 1.0) -
                  trials * std::log(2.0));
  return std::min(1.0, p);
}

namespace {
void checkGridArguments(const char* where, double step, double significance) {
  if (!(step > 0 && step <= 1))
    throw std::invalid_argument(std::string(where) + ": step: expected in (0, 1], got " + std::to_string(step));
  if (!(significance >= 0 && significance <= 1))
    throw std::invalid_argument(std::string(where) + ": significance: expected in [0, 1], got " +
                                std::to_string(significance));
}

/// The paper's switching rule (selectDsgdBranch) on each image's top grasps, scored as each branch would execute,
/// for any threshold pair; and the best branch alone as the pair that always selects it.
class SwitchingGrid {
 public:
  struct Single {
    const char* name;
    double dr, dp;
  };

  explicit SwitchingGrid(const std::vector<DsgdImageOutcome>& images) : images_(images) {
    // Each image's top grasps as the one-element lists selectDsgdBranch takes, built once for the whole grid.
    auto one = [](const std::optional<GraspRect>& g) {
      return g ? std::vector<GraspRect>{*g} : std::vector<GraspRect>{};
    };
    for (const auto& o : images) tops_.push_back({one(o.ggn), one(o.pgn), one(o.rgn)});
  }

  bool right(std::size_t k, double dr, double dp) const {
    const std::string b = selectDsgdBranch(tops_[k].ggn, tops_[k].pgn, tops_[k].rgn, dr, dp);
    return branchCorrectAsExecuted(images_[k], b);
  }

  double accuracy(double dr, double dp) const {
    std::size_t correct = 0;
    for (std::size_t k = 0; k < images_.size(); ++k) correct += right(k, dr, dp);
    return images_.empty() ? 0.0 : double(correct) / double(images_.size());
  }

  /// The most accurate branch alone, as thresholds: RGN whenever it proposes a grasp, PGN whenever it does, or
  /// the GGN. Ties prefer the RGN, then the PGN.
  Single bestSingle() const {
    const double paper_pgn = DsgdConfig{}.pgn_threshold;
    const Single singles[] = {{"rgn", 0.0, paper_pgn}, {"pgn", 1.0, 0.0}, {"ggn", 1.0, 1.0}};
    Single best = singles[0];
    for (const Single& c : singles)
      if (accuracy(c.dr, c.dp) > accuracy(best.dr, best.dp) + 1e-12) best = c;
    return best;
  }

  /// Per image, whether `single` is right: the baseline gainsAndLosses compares with.
  std::vector<char> verdicts(const Single& single) const {
    std::vector<char> v(images_.size());
    for (std::size_t k = 0; k < images_.size(); ++k) v[k] = right(k, single.dr, single.dp);
    return v;
  }

  /// Images the pair gets right and the baseline (verdicts()) wrong, and the reverse.
  std::pair<int, int> gainsAndLosses(double dr, double dp, const std::vector<char>& baseline) const {
    int gains = 0, losses = 0;
    for (std::size_t k = 0; k < images_.size(); ++k) {
      const bool s = right(k, dr, dp), b = baseline[k];
      gains += s && !b, losses += b && !s;
    }
    return {gains, losses};
  }

 private:
  struct Tops {
    std::vector<GraspRect> ggn, pgn, rgn;
  };
  const std::vector<DsgdImageOutcome>& images_;
  std::vector<Tops> tops_;
};

/// Every pair of a grid of `step` over [0, 1], in order (δ_rgn outer).
template <typename Visit>
void forEachThresholdPair(double step, Visit visit) {
  const int n = int(std::floor(1.0 / step + 1e-9));
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) visit(std::min(1.0, i * step), std::min(1.0, j * step));
}

double distanceToThePapersPair(double dr, double dp) {
  const DsgdConfig paper;
  return std::abs(dr - paper.rgn_threshold) + std::abs(dp - paper.pgn_threshold);
}
}  // namespace

DsgdThresholdChoice calibrateDsgdThresholds(const std::vector<DsgdImageOutcome>& images, double step,
                                            double significance) {
  checkGridArguments("calibrateDsgdThresholds", step, significance);
  const SwitchingGrid grid(images);
  const DsgdConfig paper;
  DsgdThresholdChoice best;
  best.images = images.size();
  best.paper_accuracy = best.accuracy = grid.accuracy(paper.rgn_threshold, paper.pgn_threshold);
  best.rgn_threshold = paper.rgn_threshold, best.pgn_threshold = paper.pgn_threshold;
  double best_distance = 0;
  forEachThresholdPair(step, [&](double dr, double dp) {
    const double a = grid.accuracy(dr, dp);
    const double distance = distanceToThePapersPair(dr, dp);
    if (a > best.accuracy + 1e-12 || (std::abs(a - best.accuracy) <= 1e-12 && distance < best_distance - 1e-12)) {
      best.accuracy = a, best.rgn_threshold = dr, best.pgn_threshold = dp, best_distance = distance;
    }
  });
  best.switching_accuracy = best.accuracy;

  const SwitchingGrid::Single single = grid.bestSingle();
  best.best_branch = single.name;
  best.best_branch_accuracy = grid.accuracy(single.dr, single.dp);
  // Switching is kept only when it beats that branch on significantly more images than it loses (one-sided sign
  // test): on a few hundred images the best grid point is otherwise mostly noise, and a noisy switch away from
  // the strongest branch costs more on new objects than it gains (docs/training.md).
  std::tie(best.switching_gains, best.switching_losses) =
      grid.gainsAndLosses(best.rgn_threshold, best.pgn_threshold, grid.verdicts(single));
  best.sign_test_p = oneSidedSignTestP(best.switching_gains, best.switching_losses);
  best.switching = best.sign_test_p < significance;
  if (!best.switching) {
    best.rgn_threshold = single.dr, best.pgn_threshold = single.dp;
    best.accuracy = best.best_branch_accuracy;
  }
  return best;
}

DsgdThresholdChoice mostSignificantSwitching(const std::vector<DsgdImageOutcome>& images, double step,
                                             double significance) {
  checkGridArguments("mostSignificantSwitching", step, significance);
  const SwitchingGrid grid(images);
  const SwitchingGrid::Single single = grid.bestSingle();
  const DsgdConfig paper;
  DsgdThresholdChoice best;
  best.images = images.size();
  best.paper_accuracy = grid.accuracy(paper.rgn_threshold, paper.pgn_threshold);
  best.best_branch = single.name;
  best.best_branch_accuracy = grid.accuracy(single.dr, single.dp);
  best.rgn_threshold = single.dr, best.pgn_threshold = single.dp;  // no pair differs from the branch: p = 1
  double best_distance = distanceToThePapersPair(single.dr, single.dp);
  const std::vector<char> baseline = grid.verdicts(single);
  forEachThresholdPair(step, [&](double dr, double dp) {
    const auto [gains, losses] = grid.gainsAndLosses(dr, dp, baseline);
    const double p = oneSidedSignTestP(gains, losses), distance = distanceToThePapersPair(dr, dp);
    const int net = gains - losses, best_net = best.switching_gains - best.switching_losses;
    // Only a pair that gains more images than it loses can show switching earns its keep; where none does,
    // the branch alone stays the answer.
    const bool better = net > 0 && (p < best.sign_test_p - 1e-12 ||
                                    (std::abs(p - best.sign_test_p) <= 1e-12 &&
                                     (net > best_net || (net == best_net && distance < best_distance - 1e-12))));
    if (better) {
      best.sign_test_p = p, best.switching_gains = gains, best.switching_losses = losses;
      best.rgn_threshold = dr, best.pgn_threshold = dp, best_distance = distance;
    }
  });
  best.accuracy = best.switching_accuracy = grid.accuracy(best.rgn_threshold, best.pgn_threshold);
  best.switching = best.sign_test_p < significance;
  return best;
}

DsgdCalibration calibrateDsgdModel(DsgdModel& model, const Dataset& images, const CameraIntrinsics& intrinsics,
                                   const DsgdOptions& options, const MetricOptions& metric, double significance) {
  if (images.size() == 0) throw std::invalid_argument("calibrateDsgdModel: expected at least one image, got none");
  return calibrateOnViews(model, cacheViews(images, intrinsics, model.config(), options), options, metric,
                          significance);
}

// ================================================================ evaluation
DsgdAccuracy evaluateDsgd(DsgdModel model, const Dataset& dataset, const CameraIntrinsics& intrinsics,
                          const DsgdOptions& options, const MetricOptions& metric) {
  DsgdDetector detector(std::move(model), options);
  Tally tally;
  for (std::size_t i = 0; i < dataset.size(); ++i) {
    const RgbdImage image = dataset.loadImage(i, intrinsics);
    const auto t0 = Clock::now();
    const DsgdResult r = detector.detectAll(image);
    tally.seconds += secondsSince(t0);
    tally.add(dataset.samples[i].id, r, dataset.samples[i].positives, metric,
              placementCheckRuns(options, image.intrinsics));
  }
  return tally.accuracy();
}

}  // namespace graspbench
