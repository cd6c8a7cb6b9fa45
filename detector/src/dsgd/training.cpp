// DSGD training runs (recipe, augmentation, checkpoints, resume); docs/training.md. Validation scoring is
// dsgd/evaluation.cpp's, the choice of selection thresholds threshold_calibration.cpp's.
#include "graspbench/detector/dsgd_training.hpp"

#include <ATen/Parallel.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dsgd/evaluation.hpp"
#include "dsgd/preprocess.hpp"
#include "graspbench/common/cores.hpp"
#include "graspbench/common/atomic_file.hpp"
#include "graspbench/common/camera_file.hpp"
#include "graspbench/common/fnv1a.hpp"
#include "graspbench/common/random.hpp"

namespace graspbench {
namespace fs = std::filesystem;
using dsgd::CachedView;
using dsgd::Clock;
using dsgd::secondsSince;

namespace {

constexpr const char* kCheckpointFormat = "graspbench-dsgd-checkpoint";
constexpr int kCheckpointVersion = 1;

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
namespace {

using Say = std::function<void(const std::string&)>;

/// Throws std::invalid_argument naming the first option out of range (the configuration is checked once the
/// init model has set it).
void checkRunOptions(const DsgdTrainRunOptions& o) {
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
}

/// The model a fine-tuning run starts from; unset when `init` is empty.
std::optional<DsgdModel> loadInitModel(const fs::path& init) {
  std::optional<DsgdModel> model;
  if (init.empty()) return model;
  if (!fs::is_regular_file(init)) throw std::invalid_argument(init.string() + ": init: no such model file");
  try {
    model.emplace(DsgdModel::load(init.string()));
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(std::string("init: ") + e.what());
  }
  return model;
}

/// A run's images: the training split and the validation split (each cut to `limit`), and the dataset's camera.
struct RunImages {
  Dataset train;
  std::optional<Dataset> val;
  CameraIntrinsics intrinsics;
};

RunImages readRunImages(const DsgdTrainRunOptions& o, const Say& say) {
  Dataset all;
  try {
    all = readDataset(o.data, {.warn = [&](const std::string& w) { say("note: " + w); }});
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(o.data.string() + ": data: " + e.what());
  }
  RunImages images;
  images.train = limited(datasetSplit(all, o.split), o.limit);
  if (images.train.samples.empty())
    throw std::invalid_argument(o.data.string() + ": split '" + o.split + "': no samples");
  if (!o.val_split.empty()) images.val = limited(datasetSplit(all, o.val_split), o.limit);
  std::string camera_note;
  images.intrinsics = readDatasetCamera(o.data, &camera_note);
  if (!camera_note.empty()) say("note: " + camera_note);
  return images;
}

/// FNV-1a of the training ids, one per line: a resumed run must train on the same images.
std::string trainIdsHash(const Dataset& train) {
  std::string joined;
  for (const auto& s : train.samples) joined += s.id + "\n";
  return hex64(fnv1a64(joined));
}

/// The files a run writes beside its model file.
struct RunFiles {
  fs::path checkpoint, csv, state;
  explicit RunFiles(const fs::path& out)
      : checkpoint(out.string() + ".ckpt"), csv(out.string() + ".csv"), state(checkpoint / "state.json") {}
};

/// The state file of the checkpoint a resumed run continues, once it is known to be one and to have been made
/// with this run's settings.
nlohmann::json readCheckpointState(const fs::path& state_file, const nlohmann::json& settings) {
  if (!fs::exists(state_file))
    throw std::invalid_argument(state_file.string() + ": no checkpoint to resume (train without --resume first)");
  std::ifstream in(state_file);
  nlohmann::json state = nlohmann::json::parse(in, nullptr, false);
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
  return state;
}

/// Where a run starts: the checkpoint's model, epoch and state file when resuming, else a new model (or the init
/// model) at epoch 0 and no state.
struct RunStart {
  std::optional<DsgdModel> model;
  int epoch = 0;
  nlohmann::json state = nlohmann::json::object();
};

/// The run's start; a resumed run's earlier epochs are appended to `history`.
RunStart startRun(const DsgdTrainRunOptions& o, const RunFiles& files, const nlohmann::json& settings,
                  std::optional<DsgdModel> init_model, std::vector<DsgdEpochRecord>& history, const Say& say) {
  RunStart start;
  if (!o.resume) {
    if (fs::exists(files.state))
      throw std::invalid_argument(files.checkpoint.string() +
                                  ": a checkpoint exists; pass --resume to continue it or remove the folder");
    if (init_model)
      start.model.emplace(std::move(*init_model));
    else
      start.model.emplace(DsgdModel::create(o.config, o.seed));
    return start;
  }
  nlohmann::json& state = start.state;
  state = readCheckpointState(files.state, settings);
  start.epoch = state.at("epoch").get<int>();
  if (state.at("epochs").get<int>() != o.epochs)
    say("note: " + files.state.string() + ": the checkpoint was made for " + state["epochs"].dump() +
        " epochs, continuing to " + std::to_string(o.epochs) + " (the learning-rate schedule follows the new total)");
  try {
    start.model.emplace(DsgdModel::load((files.checkpoint / state.at("model").get<std::string>()).string()));
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
  for (const auto& r : state.at("history")) history.push_back(recordFromJson(r));
  return start;
}

DsgdTrainOptions trainerOptions(const DsgdTrainRunOptions& o) {
  return {.learning_rate = o.learning_rate,
          .weight_decay = o.weight_decay,
          .angle_label_sigma_bins = o.angle_label_sigma_bins,
          .rgn_confidence_target = o.rgn_confidence_target,
          .seed = o.seed};
}

/// Restores the optimiser and sampling state a resumed run's checkpoint saved.
void loadTrainerState(DsgdTrainer& trainer, const RunFiles& files, const nlohmann::json& state) {
  try {
    trainer.loadState((files.checkpoint / state.at("trainer").get<std::string>()).string());
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
}

/// The training images decoded once, at the scale where the network's crop needs no resizing, with the
/// rectangles inside that crop.
struct TrainingImages {
  std::vector<DsgdSample> samples;
  std::vector<std::size_t> index;  // position in the training split (seeds the augmentation)
  std::size_t masks = 0;           // images with an object mask
};

/// Images with no positive rectangle inside the crop are left out (a note counts them); throws
/// std::invalid_argument when none is left.
TrainingImages preloadTrainingImages(const Dataset& train, const CameraIntrinsics& intr, const DsgdConfig& config,
                                     const DsgdTrainRunOptions& o, const Say& say) {
  const int s = o.config.input_size;
  TrainingImages images;
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < train.size(); ++i) {
    const RgbdImage img = train.loadImage(i, intr);
    DsgdSample smp = scaledSample(img, train.samples[i].positives, train.samples[i].negatives,
                                  sampleMask(train.samples[i], img.rgb.size(), say), s, config.crop_fraction);
    images.masks += !smp.object_mask.empty();
    smp.grasps = inView(smp.grasps, smp.image.rgb.cols, smp.image.rgb.rows, s);
    smp.negatives = inView(smp.negatives, smp.image.rgb.cols, smp.image.rgb.rows, s);
    if (smp.grasps.empty()) {
      ++dropped;
      continue;
    }
    images.samples.push_back(std::move(smp));
    images.index.push_back(i);
  }
  if (dropped)
    say("note: " + std::to_string(dropped) +
        " training images have no positive rectangle inside the network's centre crop; skipped");
  if (images.samples.empty())
    throw std::invalid_argument(o.data.string() + ": split '" + o.split +
                                "': no image has a positive rectangle inside the centre crop");
  return images;
}

/// The order of the training images in `epoch`, shuffled by a generator seeded with (seed, epoch) alone, so that
/// a resumed run draws what a straight one does.
std::vector<std::size_t> epochOrder(std::size_t images, unsigned long long seed, int epoch) {
  std::vector<std::size_t> order(images);
  std::iota(order.begin(), order.end(), 0);
  std::seed_seq seq{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(epoch), 0x6f7264u /* "ord" */};
  std::mt19937_64 shuffle_rng(seq);
  random::shuffle(order.begin(), order.end(), shuffle_rng);
  return order;
}

/// Batch `b` of `order`, each image rotated by its augmentation angle (max_angle radians at most); an image the
/// rotation leaves with no positive in view goes in unrotated.
std::vector<DsgdSample> augmentedBatch(const TrainingImages& images, const std::vector<std::size_t>& order,
                                       std::size_t b, int epoch, double max_angle, const DsgdTrainRunOptions& o) {
  const int s = o.config.input_size;
  std::vector<DsgdSample> batch;
  for (std::size_t k = b * size_t(o.batch); k < std::min(order.size(), (b + 1) * size_t(o.batch)); ++k) {
    const DsgdSample& base = images.samples[order[k]];
    DsgdSample r = rotateSample(base, augmentationAngle(o.seed, epoch, images.index[order[k]], max_angle));
    r.grasps = inView(r.grasps, r.image.rgb.cols, r.image.rgb.rows, s);
    r.negatives = inView(r.negatives, r.image.rgb.cols, r.image.rgb.rows, s);
    batch.push_back(r.grasps.empty() ? base : std::move(r));  // rotated out of view: use the original
  }
  return batch;
}

/// Redraws an epoch's progress bar on a terminal after batch `b` (0-based) of `batches`.
void drawProgress(std::ostream& log, const DsgdEpochRecord& rec, int epochs, std::size_t b, std::size_t batches,
                  const DsgdLosses& l, double elapsed) {
  const int width = 30, filled = int(width * (b + 1) / batches);
  char line[256];
  std::snprintf(line, sizeof line, "\r[%s%s] epoch %d/%d batch %zu/%zu  loss %.3f  elapsed %s  ETA %s   ",
                std::string(size_t(filled), '#').c_str(), std::string(size_t(width - filled), '.').c_str(), rec.epoch,
                epochs, b + 1, batches, l.ggpn + l.gen + l.rgn + l.pgn, duration(elapsed).c_str(),
                duration(elapsed / double(b + 1) * double(batches - b - 1)).c_str());
  log << line << std::flush;
}

/// One epoch of optimisation steps over the shuffled, augmented training images, begun at `t0`; the record's
/// losses are means over the epoch's images (validation and seconds are the caller's).
DsgdEpochRecord trainEpoch(DsgdTrainer& trainer, const TrainingImages& images, int epoch, const DsgdTrainRunOptions& o,
                           Clock::time_point t0) {
  DsgdEpochRecord rec;
  rec.epoch = epoch + 1;
  rec.learning_rate = dsgdLearningRate(epoch, o.epochs, o.learning_rate);
  trainer.setLearningRate(rec.learning_rate);
  const std::vector<std::size_t> order = epochOrder(images.samples.size(), o.seed, epoch);
  const double max_angle = o.rotation_max_deg * std::numbers::pi / 180.0;
  const std::size_t batches = (order.size() + size_t(o.batch) - 1) / size_t(o.batch);
  for (std::size_t b = 0; b < batches; ++b) {
    const std::vector<DsgdSample> batch = augmentedBatch(images, order, b, epoch, max_angle, o);
    const DsgdLosses l = trainer.step(batch);
    const double n = double(batch.size());
    rec.loss.ggpn += n * l.ggpn, rec.loss.gen += n * l.gen, rec.loss.srn += n * l.srn;
    rec.loss.rgpn += n * l.rgpn, rec.loss.rgn += n * l.rgn, rec.loss.pgn += n * l.pgn;
    rec.train_images += batch.size();
    if (o.log && o.log_tty) drawProgress(*o.log, rec, o.epochs, b, batches, l, secondsSince(t0));
  }
  const double n = double(rec.train_images);
  rec.loss.ggpn /= n, rec.loss.gen /= n, rec.loss.srn /= n, rec.loss.rgpn /= n, rec.loss.rgn /= n, rec.loss.pgn /= n;
  return rec;
}

/// Writes the checkpoint of the last epoch in `history`: new files first, then the state file (renamed into
/// place), then the files `previous` (the state before) named go. Returns the new state.
nlohmann::json writeCheckpoint(const DsgdModel& model, const DsgdTrainer& trainer, const RunFiles& files,
                               const nlohmann::json& settings, int epochs, const std::vector<DsgdEpochRecord>& history,
                               const nlohmann::json& previous) {
  const int epoch = history.back().epoch;
  fs::create_directories(files.checkpoint);
  char tag[32];
  std::snprintf(tag, sizeof tag, "%04d", epoch);
  const std::string model_name = std::string("model-") + tag + ".dsgd",
                    trainer_name = std::string("trainer-") + tag + ".pt";
  model.save((files.checkpoint / model_name).string());
  trainer.saveState((files.checkpoint / trainer_name).string());
  nlohmann::json records = nlohmann::json::array();
  for (const auto& r : history) records.push_back(toJson(r));
  const std::string old_model = previous.value("model", ""), old_trainer = previous.value("trainer", "");
  const nlohmann::json state = {
      {"format", kCheckpointFormat}, {"version", kCheckpointVersion}, {"epoch", epoch},          {"epochs", epochs},
      {"settings", settings},        {"model", model_name},           {"trainer", trainer_name}, {"history", records}};
  writeFileAtomically(files.state, state.dump(1) + "\n");
  std::error_code ec;
  if (!old_model.empty() && old_model != model_name) fs::remove(files.checkpoint / old_model, ec);
  if (!old_trainer.empty() && old_trainer != trainer_name) fs::remove(files.checkpoint / old_trainer, ec);
  return state;
}

void writeEpochCsv(const fs::path& csv, const std::vector<DsgdEpochRecord>& epochs) {
  std::string table = dsgdEpochCsvHeader() + "\n";
  for (const auto& r : epochs) table += dsgdEpochCsvRow(r) + "\n";
  writeFileAtomically(csv, table);
}

/// The log line of a finished epoch (over the progress bar on a terminal).
std::string epochLine(const DsgdEpochRecord& rec, const DsgdTrainRunOptions& o) {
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
  return out + line + (o.log_tty ? "          " : "");
}

/// Runs epochs [start_epoch, end_epoch): each trains, scores the validation views (cached into `views`), and
/// writes the checkpoint (updating `state`) and the CSV.
void runEpochs(DsgdModel& model, DsgdTrainer& trainer, const RunImages& images, int start_epoch, int end_epoch,
               const DsgdTrainRunOptions& o, const RunFiles& files, const nlohmann::json& settings,
               nlohmann::json& state, std::vector<CachedView>& views, DsgdTrainRunResult& result, const Say& say) {
  const auto t_load = Clock::now();
  const TrainingImages training = preloadTrainingImages(images.train, images.intrinsics, model.config(), o, say);
  result.images_with_masks = training.masks;
  if (images.val) views = dsgd::cacheViews(*images.val, images.intrinsics, model.config(), o.inference);
  say("loaded " + std::to_string(training.samples.size()) + " training images (" + std::to_string(training.masks) +
      " with object masks) and " + std::to_string(views.size()) + " validation images in " +
      duration(secondsSince(t_load)));
  DsgdOptions inference = o.inference;
  inference.threads = o.threads;
  for (int epoch = start_epoch; epoch < end_epoch; ++epoch) {
    const auto t0 = Clock::now();
    DsgdEpochRecord rec = trainEpoch(trainer, training, epoch, o, t0);
    if (images.val) rec.val = dsgd::scoreViews(model, views, inference, o.metric);
    rec.seconds = secondsSince(t0);
    result.epochs.push_back(rec);
    state = writeCheckpoint(model, trainer, files, settings, o.epochs, result.epochs, state);
    writeEpochCsv(files.csv, result.epochs);
    if (o.log) say(epochLine(rec, o));
  }
}

/// After the last epoch: the thresholds calibrated on the validation views (when asked for), then the model file.
void finishRun(DsgdModel& model, const RunImages& images, const DsgdTrainRunOptions& o, std::vector<CachedView>& views,
               DsgdTrainRunResult& result, const Say& say) {
  if (images.val && o.calibrate_thresholds) {
    if (views.empty()) views = dsgd::cacheViews(*images.val, images.intrinsics, model.config(), o.inference);
    DsgdOptions inference = o.inference;
    inference.threads = o.threads;
    const DsgdThresholdChoice c = dsgd::calibrateOnViews(model, views, inference, o.metric, 0.05).choice;
    result.thresholds = c;
    say("on " + std::to_string(c.images) + " validation images, " + describeDsgdThresholdChoice(c));
  }
  replaceFileAtomically(o.out, [&](const fs::path& tmp) { model.save(tmp.string()); });
  result.finished = true;
}

}  // namespace

DsgdTrainRunResult trainDsgd(const DsgdTrainRunOptions& options) {
  DsgdTrainRunOptions o = options;
  checkRunOptions(o);
  // A fine-tuned model keeps the architecture of the one it starts from.
  std::optional<DsgdModel> init_model = loadInitModel(o.init);
  if (init_model) o.config = init_model->config();
  o.config.validate("config");
  const Say say = [log = o.log](const std::string& line) {
    if (log) *log << line << "\n" << std::flush;
  };

  const RunImages images = readRunImages(o, say);
  const nlohmann::json settings = runSettings(o, trainIdsHash(images.train));
  const RunFiles files(o.out);
  DsgdTrainRunResult result;
  result.model = o.out, result.csv = files.csv, result.checkpoint = files.checkpoint;
  if (o.out.has_parent_path()) fs::create_directories(o.out.parent_path());

  setThreads(o.threads);
  // Model, trainer and history: fresh or from the checkpoint.
  RunStart start = startRun(o, files, settings, std::move(init_model), result.epochs, say);
  DsgdModel& model = *start.model;
  DsgdTrainer trainer(model, trainerOptions(o));
  if (o.resume) loadTrainerState(trainer, files, start.state);

  const int end_epoch = std::min(o.epochs, o.stop_after.value_or(o.epochs));
  std::vector<CachedView> views;  // validation images, network input
  if (start.epoch >= end_epoch)
    say("nothing to do: the checkpoint has " + std::to_string(start.epoch) + " epochs");
  else
    runEpochs(model, trainer, images, start.epoch, end_epoch, o, files, settings, start.state, views, result, say);
  const int done = result.epochs.empty() ? 0 : result.epochs.back().epoch;
  if (done >= o.epochs) finishRun(model, images, o, views, result, say);
  return result;
}

}  // namespace graspbench
