// Training runs on tiny synthetic Cornell datasets: threshold calibration written into a model, the learning-rate
// schedule, the rotation
// augmentation's geometry, losses and the per-epoch CSV, exact resume, and the train/eval commands.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>

#include <sys/wait.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support/dsgd_test_util.hpp"
#include "graspbench/detector/dsgd_training.hpp"
#include "graspbench/detector/predictions.hpp"

namespace graspbench {
namespace {
namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

constexpr int kWidth = 128, kHeight = 96;

CameraIntrinsics testCamera() {
  CameraIntrinsics c;
  c.width = kWidth, c.height = kHeight, c.fx = c.fy = 114.0, c.cx = 63.5, c.cy = 47.5;
  return c;
}

/// A bright bar (`length`×`breadth` px at `angle`) 5 cm above a table at 0.70 m.
DsgdSample barScene(double cx, double cy, double length, double breadth, double angle) {
  DsgdSample s = testing_dsgd::blockScene(kWidth, kHeight, cx, cy, length, breadth, angle);
  s.image.rgb.setTo(cv::Scalar(60, 60, 60), s.object_mask == 0);
  s.image.rgb.setTo(cv::Scalar(250, 250, 250), s.object_mask);
  return s;
}

/// A Cornell tree of `n` bar images with splits "train" (first n − n_val) and "val" and a camera.json.
fs::path writeBarDataset(const std::string& name, int n, int n_val, unsigned long long seed, bool masks = false) {
  const fs::path root = testing_dsgd::tempPath(name);
  fs::remove_all(root);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Splits splits;
  splits.options.fractions = {{"train", double(n - n_val) / n}, {"val", double(n_val) / n}};
  {
    CornellWriter writer(root, {.write_point_cloud = false});
    for (int i = 0; i < n; ++i) {
      const DsgdSample s =
          barScene(64 + 16 * (u(rng) - 0.5), 48 + 12 * (u(rng) - 0.5), 40 + 10 * u(rng), 10 + 4 * u(rng), u(rng) * kPi);
      writer.add(100 + i, s.image.rgb, s.image.depth, testCamera(), s.grasps, {}, "bar" + std::to_string(i));
      char id[16];
      std::snprintf(id, sizeof id, "pcd%04d", 100 + i);
      if (masks) cv::imwrite((root / "01" / (std::string(id) + "mask.png")).string(), s.object_mask * 255);
      splits.ids[i < n - n_val ? "train" : "val"].push_back(id);
    }
    writer.finish();
  }
  writeSplits(root / "splits.json", splits);
  const CameraIntrinsics c = testCamera();
  std::ofstream(root / "camera.json") << nlohmann::json{{"fx", c.fx}, {"fy", c.fy},       {"cx", c.cx},
                                                        {"cy", c.cy}, {"width", c.width}, {"height", c.height}}
                                             .dump();
  return root;
}

DsgdTrainRunOptions tinyRun(const fs::path& data, const fs::path& out, int epochs) {
  DsgdTrainRunOptions o;
  o.data = data;
  o.config = testing_dsgd::tinyConfig();
  o.epochs = epochs;
  o.out = out;
  o.batch = 2;
  o.seed = 3;
  o.threads = 1;
  o.learning_rate = 0.003;
  return o;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

TEST(DsgdTrainingLoop, CalibratedThresholdsSelectTheBranchThatIsRight) {
  auto outcome = [](double rgn_conf, bool rgn_ok, double pgn_conf, bool pgn_ok) {
    DsgdImageOutcome o;
    GraspRect g;
    g.confidence = 0.5;
    o.ggn = g;
    g.confidence = rgn_conf, o.rgn = g, o.rgn_correct = rgn_ok;
    g.confidence = pgn_conf, o.pgn = g, o.pgn_correct = pgn_ok;
    return o;
  };
  // With the paper's 0.95 / 0.90 image 2 falls through to a wrong PGN grasp: 3 of 4. The RGN is right
  // down to confidence 0.80 and wrong at 0.60, so any δ_rgn in [0.60, 0.80) gets all 4; the nearest to
  // 0.95 on the 0.01 grid is 0.79, and δ_pgn stays at 0.90.
  const std::vector<DsgdImageOutcome> images = {outcome(0.97, true, 0.99, false), outcome(0.80, true, 0.95, false),
                                                outcome(0.60, false, 0.93, true), outcome(0.97, true, 0.50, false)};
  const DsgdThresholdChoice c = calibrateDsgdThresholds(images, 0.01, /*significance=*/1.0);
  EXPECT_DOUBLE_EQ(c.paper_accuracy, 0.75);
  EXPECT_DOUBLE_EQ(c.accuracy, 1.0);
  EXPECT_NEAR(c.rgn_threshold, 0.79, 1e-9);
  EXPECT_NEAR(c.pgn_threshold, 0.90, 1e-9);
  EXPECT_EQ(c.images, 4u);
  EXPECT_TRUE(c.switching);
  // Against the RGN alone (3 of 4) that switch gains one image and loses none: p = 1/2, so at the default
  // significance of 0.05 the RGN alone is kept (δ_rgn = 0: whenever it proposes a grasp).
  const DsgdThresholdChoice plain = calibrateDsgdThresholds(images);
  EXPECT_FALSE(plain.switching);
  EXPECT_EQ(plain.best_branch, "rgn");
  EXPECT_DOUBLE_EQ(plain.best_branch_accuracy, 0.75);
  EXPECT_DOUBLE_EQ(plain.switching_accuracy, 1.0);
  EXPECT_EQ(plain.switching_gains, 1);
  EXPECT_EQ(plain.switching_losses, 0);
  EXPECT_DOUBLE_EQ(plain.sign_test_p, 0.5);
  EXPECT_DOUBLE_EQ(plain.rgn_threshold, 0.0);
  EXPECT_DOUBLE_EQ(plain.pgn_threshold, 0.90);
  EXPECT_DOUBLE_EQ(plain.accuracy, 0.75);
  // Five images where only the RGN is right (confident) and five where only the PGN is (the RGN less so):
  // each alone gets 5 of 10, switching all 10. Five gains, no loss: p = 1/32 < 0.05, switching is kept.
  std::vector<DsgdImageOutcome> halves;
  for (int i = 0; i < 5; ++i)
    halves.push_back(outcome(0.97, true, 0.50, false)), halves.push_back(outcome(0.60, false, 0.95, true));
  const DsgdThresholdChoice both = calibrateDsgdThresholds(halves);
  EXPECT_TRUE(both.switching);
  EXPECT_EQ(both.switching_gains, 5);
  EXPECT_NEAR(both.sign_test_p, 1.0 / 32, 1e-12);
  EXPECT_DOUBLE_EQ(both.accuracy, 1.0);
  EXPECT_GE(both.rgn_threshold, 0.60);
  EXPECT_LT(both.rgn_threshold, 0.97);
  EXPECT_LT(both.pgn_threshold, 0.95);
  // When the PGN alone is best, its thresholds select it on every image.
  const DsgdThresholdChoice pgn =
      calibrateDsgdThresholds({outcome(0.97, false, 0.2, true), outcome(0.97, false, 0.3, true)});
  EXPECT_EQ(pgn.best_branch, "pgn");
  EXPECT_DOUBLE_EQ(pgn.accuracy, 1.0);
  EXPECT_DOUBLE_EQ(pgn.rgn_threshold, 1.0);
  EXPECT_DOUBLE_EQ(pgn.pgn_threshold, 0.0);
  // Nothing to gain: the RGN alone.
  const DsgdThresholdChoice same = calibrateDsgdThresholds({outcome(0.97, true, 0.99, false)});
  EXPECT_DOUBLE_EQ(same.rgn_threshold, 0.0);
  EXPECT_DOUBLE_EQ(same.pgn_threshold, 0.90);
  EXPECT_THROW(calibrateDsgdThresholds(images, 0.0), std::invalid_argument);
  EXPECT_THROW(calibrateDsgdThresholds(images, 0.01, 1.5), std::invalid_argument);
  // A model file stores them.
  auto model = DsgdModel::create(DsgdConfig::named("cpu-small"), 1);
  model.setSelectionThresholds(c.rgn_threshold, c.pgn_threshold);
  const fs::path file = testing_dsgd::tempPath("calibrated.dsgd");
  model.save(file.string());
  const DsgdModel loaded = DsgdModel::load(file.string());
  EXPECT_NEAR(loaded.config().rgn_threshold, 0.79, 1e-9);
  EXPECT_NEAR(loaded.config().pgn_threshold, 0.90, 1e-9);
  EXPECT_THROW(model.setSelectionThresholds(1.5, 0.9), std::invalid_argument);
}

TEST(DsgdTrainingLoop, LearningRateDropsTenfoldAtHalfAndThreeQuarters) {
  EXPECT_DOUBLE_EQ(dsgdLearningRate(0, 100), 0.01);
  EXPECT_DOUBLE_EQ(dsgdLearningRate(49, 100), 0.01);   // 49%
  EXPECT_DOUBLE_EQ(dsgdLearningRate(50, 100), 0.001);  // 50%
  EXPECT_DOUBLE_EQ(dsgdLearningRate(74, 100), 0.001);
  EXPECT_DOUBLE_EQ(dsgdLearningRate(75, 100), 0.0001);  // 75%
  EXPECT_DOUBLE_EQ(dsgdLearningRate(149, 150), 0.0001);
  EXPECT_DOUBLE_EQ(dsgdLearningRate(74, 150), 0.01);  // 49.3% of 150
  EXPECT_DOUBLE_EQ(dsgdLearningRate(75, 150), 0.001);
  EXPECT_DOUBLE_EQ(dsgdLearningRate(2, 4, 0.5), 0.05);
  EXPECT_THROW(dsgdLearningRate(0, 0), std::invalid_argument);
}

TEST(DsgdTrainingLoop, RotationMovesTheBarAndItsRectanglesTogether) {
  const double bar_angle = 20 * kPi / 180, turn = 35 * kPi / 180;
  const DsgdSample s = barScene(70, 50, 56, 12, bar_angle);
  const DsgdSample r = rotateSample(s, turn);
  ASSERT_EQ(r.grasps.size(), 1u);
  // Counter-clockwise on screen (y down) lowers the image-axes angle; the centre turns about the image centre.
  const double cx = (kWidth - 1) / 2.0, cy = (kHeight - 1) / 2.0, dx = 70 - cx, dy = 50 - cy;
  EXPECT_NEAR(r.grasps[0].x, cx + std::cos(turn) * dx + std::sin(turn) * dy, 1e-9);
  EXPECT_NEAR(r.grasps[0].y, cy - std::sin(turn) * dx + std::cos(turn) * dy, 1e-9);
  EXPECT_NEAR(angleDifference(r.grasps[0].angle, s.grasps[0].angle - turn), 0.0, 1e-9);
  EXPECT_NEAR(r.grasps[0].width, s.grasps[0].width, 1e-9);

  // The bar's bright pixels lie under the rotated bar rectangle, and their centroid is its centre.
  GraspRect bar;
  bar.x = 70, bar.y = 50, bar.width = 56, bar.height = 12, bar.angle = bar_angle;
  const GraspRect moved = transformRect(bar, imageRotation(kWidth, kHeight, turn));
  GraspRect grown = moved;
  grown.width += 2, grown.height += 2;  // half a pixel of anti-aliasing each side, and then some
  const auto c = grown.corners();
  std::vector<cv::Point2f> poly;
  for (const auto& p : c) poly.emplace_back(float(p[0]), float(p[1]));
  int bright = 0, outside = 0;
  double sx = 0, sy = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const cv::Vec3b v = r.image.rgb.at<cv::Vec3b>(y, x);
      if (v[0] < 200) continue;
      ++bright, sx += x, sy += y;
      if (cv::pointPolygonTest(poly, cv::Point2f(float(x), float(y)), false) < 0) ++outside;
      EXPECT_FLOAT_EQ(r.image.depth.at<float>(y, x), 0.65f) << x << "," << y;
    }
  EXPECT_EQ(outside, 0);
  EXPECT_NEAR(bright, 56 * 12, 0.08 * 56 * 12);
  EXPECT_NEAR(sx / bright, moved.x, 0.5);
  EXPECT_NEAR(sy / bright, moved.y, 0.5);
  // The grasp's centre is on the bar and its closing direction is across the bar's narrow side.
  EXPECT_NEAR(angleDifference(r.grasps[0].angle, moved.angle + kPi / 2), 0.0, 1e-9);

  // Angles are seeded per (seed, epoch, image): reproducible, different across images and epochs.
  EXPECT_EQ(augmentationAngle(5, 2, 7, kPi), augmentationAngle(5, 2, 7, kPi));
  EXPECT_NE(augmentationAngle(5, 2, 7, kPi), augmentationAngle(5, 2, 8, kPi));
  EXPECT_NE(augmentationAngle(5, 2, 7, kPi), augmentationAngle(5, 3, 7, kPi));
  double lo = 10, hi = -10;
  for (int i = 0; i < 2000; ++i) {
    const double a = augmentationAngle(1, 0, size_t(i), 0.5);
    lo = std::min(lo, a), hi = std::max(hi, a);
  }
  EXPECT_GE(lo, -0.5);
  EXPECT_LT(hi, 0.5);
  EXPECT_LT(lo, -0.49);
  EXPECT_GT(hi, 0.49);
  EXPECT_EQ(augmentationAngle(1, 0, 0, 0.0), 0.0);
}

TEST(DsgdTrainingLoop, LossesFallAndTheCsvHasOneRowPerEpoch) {
  const fs::path data = writeBarDataset("loop_data", 8, 2, 4, /*masks=*/true);
  const fs::path out = testing_dsgd::tempPath("loop_out/model.dsgd");
  fs::remove_all(out.parent_path());
  DsgdTrainRunOptions o = tinyRun(data, out, 12);
  o.learning_rate = 0.01;  // the paper's base rate
  const DsgdTrainRunResult r = trainDsgd(o);
  ASSERT_TRUE(r.finished);
  ASSERT_EQ(r.epochs.size(), 12u);
  EXPECT_EQ(r.images_with_masks, 6u);
  auto total = [](const DsgdLosses& l) { return l.ggpn + l.gen + l.rgn + l.pgn; };
  const double first = total(r.epochs[0].loss) + total(r.epochs[1].loss),
               last = total(r.epochs[10].loss) + total(r.epochs[11].loss);
  EXPECT_LT(last, 0.9 * first) << "first two epochs " << first << ", last two " << last;
  for (auto [name, field] :
       std::initializer_list<std::pair<const char*, double DsgdLosses::*>>{{"ggpn", &DsgdLosses::ggpn},
                                                                           {"gen", &DsgdLosses::gen},
                                                                           {"srn", &DsgdLosses::srn},
                                                                           {"rgpn", &DsgdLosses::rgpn},
                                                                           {"pgn", &DsgdLosses::pgn}}) {
    const double a = r.epochs[0].loss.*field + r.epochs[1].loss.*field,
                 b = r.epochs[10].loss.*field + r.epochs[11].loss.*field;
    EXPECT_LT(b, a) << name << ": first two epochs " << a << ", last two " << b;
  }
  for (const auto& e : r.epochs) {
    EXPECT_EQ(e.train_images, 6u);
    ASSERT_TRUE(e.val.has_value());
    EXPECT_EQ(e.val->images, 2u);
    for (double a : {e.val->ggn, e.val->pgn, e.val->rgn, e.val->dsgd}) EXPECT_TRUE(a >= 0 && a <= 1) << a;
    EXPECT_NEAR(e.loss.rgn, e.loss.srn + e.loss.rgpn, 1e-9);
    EXPECT_GT(e.seconds, 0);
  }

  std::ifstream csv(r.csv);
  std::vector<std::string> lines;
  for (std::string l; std::getline(csv, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 13u);
  EXPECT_EQ(lines[0], dsgdEpochCsvHeader());
  EXPECT_EQ(lines[0],
            "epoch,learning_rate,train_images,loss_ggpn,loss_gen,loss_srn,loss_rgpn,loss_rgn,loss_pgn,"
            "val_images,val_ggn,val_pgn,val_rgn,val_dsgd,seconds");
  for (int i = 1; i <= 12; ++i) {
    const auto f = splitCsv(lines[size_t(i)]);
    ASSERT_EQ(f.size(), 15u) << lines[size_t(i)];
    EXPECT_EQ(std::stoi(f[0]), i);
    EXPECT_DOUBLE_EQ(std::stod(f[1]), dsgdLearningRate(i - 1, 12, 0.01));
    EXPECT_NEAR(std::stod(f[3]), r.epochs[size_t(i - 1)].loss.ggpn, 1e-5);
    EXPECT_EQ(f[9], "2");
  }
  // The final model is an ordinary model file of the configuration trained, with the thresholds calibrated
  // on the validation split.
  const DsgdModel m = DsgdModel::load(out.string());
  ASSERT_TRUE(r.thresholds.has_value());
  DsgdConfig trained = testing_dsgd::tinyConfig();
  trained.rgn_threshold = r.thresholds->rgn_threshold, trained.pgn_threshold = r.thresholds->pgn_threshold;
  EXPECT_EQ(m.config(), trained);
  DsgdOptions one_thread;
  one_thread.threads = 1;
  // Validation and calibration score the networks' selection; the detector's placement check, which passes over
  // grasps near the bar's ends, comes after it and is off here so that the two can be compared.
  one_thread.placement_candidates = 0;
  // Evaluation of the model file: one count per image, accuracies are fractions of two images.
  const Dataset val = datasetSplit(readDataset(data), "val");
  const DsgdAccuracy acc = evaluateDsgd(DsgdModel::load(out.string()), val, testCamera(), one_thread);
  EXPECT_EQ(acc.images, 2u);
  for (double a : {acc.ggn, acc.pgn, acc.rgn, acc.dsgd}) EXPECT_TRUE(a == 0 || a == 0.5 || a == 1) << a;
  int selections = 0;
  for (const auto& [k, v] : acc.selected) selections += v;
  EXPECT_EQ(selections, 2);
  EXPECT_GT(acc.ms_per_image, 0);
  // Validation in the loop scores the same model the same way as evaluateDsgd (same crop and metric).
  EXPECT_DOUBLE_EQ(acc.dsgd, r.epochs.back().val->dsgd);
  EXPECT_DOUBLE_EQ(acc.ggn, r.epochs.back().val->ggn);

  // Calibration, on the 8 images relabelled with one branch's own top grasps: that branch alone is right on
  // every image, so the calibrated thresholds must make DSGD pick it everywhere (100%), and the detector
  // run on the image files with the stored thresholds must score the same.
  const Dataset all = readDataset(data);
  const DsgdAccuracy tops = evaluateDsgd(DsgdModel::load(out.string()), all, testCamera(), one_thread);
  for (const std::string branch : {"rgn", "ggn"}) {
    Dataset relabelled = all;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const auto& top = branch == "rgn" ? tops.per_image[i].rgn : tops.per_image[i].ggn;
      ASSERT_TRUE(top.has_value()) << branch << " image " << i;
      relabelled.samples[i].positives = {*top};
    }
    DsgdModel calibrated = DsgdModel::load(out.string());
    const DsgdCalibration c = calibrateDsgdModel(calibrated, relabelled, testCamera(), one_thread);
    EXPECT_EQ(c.choice.images, 8u);
    EXPECT_DOUBLE_EQ(branch == "rgn" ? c.branches.rgn : c.branches.ggn, 1.0) << branch;
    EXPECT_DOUBLE_EQ(c.choice.accuracy, 1.0) << branch;
    EXPECT_EQ(c.choice.best_branch, branch);
    EXPECT_DOUBLE_EQ(calibrated.config().rgn_threshold, c.choice.rgn_threshold);
    EXPECT_DOUBLE_EQ(calibrated.config().pgn_threshold, c.choice.pgn_threshold);
    const DsgdAccuracy after = evaluateDsgd(std::move(calibrated), relabelled, testCamera(), one_thread);
    EXPECT_DOUBLE_EQ(after.dsgd, 1.0) << branch << ": thresholds " << c.choice.rgn_threshold << " / "
                                      << c.choice.pgn_threshold;
  }
  DsgdModel again = DsgdModel::load(out.string());
  EXPECT_THROW(calibrateDsgdModel(again, Dataset{}, testCamera()), std::invalid_argument);
}

TEST(DsgdTrainingLoop, ResumedRunEqualsAStraightRun) {
  const fs::path data = writeBarDataset("resume_data", 6, 0, 9);
  const fs::path dir = testing_dsgd::tempPath("resume_out");
  fs::remove_all(dir);
  DsgdTrainRunOptions straight = tinyRun(data, dir / "straight.dsgd", 4);
  straight.val_split = "";
  const DsgdTrainRunResult sr = trainDsgd(straight);
  ASSERT_TRUE(sr.finished);

  DsgdTrainRunOptions half = tinyRun(data, dir / "resumed.dsgd", 4);
  half.val_split = "";
  half.stop_after = 2;
  const DsgdTrainRunResult first = trainDsgd(half);
  EXPECT_FALSE(first.finished);
  EXPECT_EQ(first.epochs.size(), 2u);
  EXPECT_FALSE(fs::exists(dir / "resumed.dsgd"));
  EXPECT_THROW(trainDsgd(half), std::invalid_argument);  // a checkpoint exists and --resume is not given
  half.stop_after.reset();
  half.resume = true;
  const DsgdTrainRunResult second = trainDsgd(half);
  ASSERT_TRUE(second.finished);
  ASSERT_EQ(second.epochs.size(), 4u);
  // Identical weights, batch-norm statistics and configuration: the files are byte-identical.
  EXPECT_EQ(slurp(dir / "straight.dsgd"), slurp(dir / "resumed.dsgd"));
  for (size_t e = 0; e < 4; ++e) {
    EXPECT_EQ(sr.epochs[e].loss.pgn, second.epochs[e].loss.pgn) << e;
    EXPECT_EQ(sr.epochs[e].loss.rgpn, second.epochs[e].loss.rgpn) << e;
  }
  // Resuming with another seed would not continue the same run: refused, naming the setting.
  DsgdTrainRunOptions other = half;
  other.seed = 4;
  try {
    trainDsgd(other);
    FAIL() << "resume with another seed accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("settings.seed"), std::string::npos) << e.what();
  }
  // ρ_r's labels change the result too, whichever side names them: a region-label checkpoint resumed with grasp
  // labels, and a grasp-label checkpoint resumed with the default, are both refused.
  DsgdTrainRunOptions relabelled = half;
  relabelled.rgn_confidence_target = "grasp";
  try {
    trainDsgd(relabelled);
    FAIL() << "resume with other rho_r labels accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("settings.rgn_confidence_target: the checkpoint has nothing"),
              std::string::npos)
        << e.what();
  }
  DsgdTrainRunOptions grasp = tinyRun(data, dir / "grasp.dsgd", 2);
  grasp.val_split = "";
  grasp.rgn_confidence_target = "grasp";
  grasp.stop_after = 1;
  ASSERT_FALSE(trainDsgd(grasp).finished);
  grasp.stop_after.reset();
  grasp.resume = true;
  grasp.rgn_confidence_target = "region";
  try {
    trainDsgd(grasp);
    FAIL() << "a grasp-label checkpoint resumed with region labels";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("settings.rgn_confidence_target: the checkpoint has \"grasp\""),
              std::string::npos)
        << e.what();
  }
}

TEST(DsgdTrainingLoop, FineTuningStartsFromTheInitModelAndKeepsItsConfiguration) {
  const fs::path data = writeBarDataset("init_data", 6, 0, 9);
  const fs::path dir = testing_dsgd::tempPath("init_out");
  fs::remove_all(dir);
  DsgdTrainRunOptions base = tinyRun(data, dir / "base.dsgd", 6);
  base.val_split = "";
  base.calibrate_thresholds = false;
  base.learning_rate = 0.01;
  const DsgdTrainRunResult trained = trainDsgd(base);
  ASSERT_TRUE(trained.finished);

  // The run names another configuration: the init model's is kept. At a vanishing step size the tuned run's
  // loss is the trained model's, not a fresh one's (batch-norm statistics still move, so outputs are not equal).
  DsgdTrainRunOptions tune = tinyRun(data, dir / "tuned.dsgd", 1);
  tune.val_split = "";
  tune.calibrate_thresholds = false;
  tune.init = dir / "base.dsgd";
  tune.config = DsgdConfig::named("cpu-small");
  tune.learning_rate = 1e-12;
  tune.rgn_confidence_target = "grasp";
  const DsgdTrainRunResult tuned = trainDsgd(tune);
  ASSERT_TRUE(tuned.finished);
  EXPECT_EQ(DsgdModel::load((dir / "tuned.dsgd").string()).config(),
            DsgdModel::load((dir / "base.dsgd").string()).config());
  auto total = [](const DsgdLosses& l) { return l.ggpn + l.gen + l.srn + l.pgn; };  // ρ_r's labels differ
  const double fresh = total(trained.epochs.front().loss), last = total(trained.epochs.back().loss);
  const double start = total(tuned.epochs.front().loss);
  ASSERT_LT(last, 0.8 * fresh) << "the base run did not learn";
  EXPECT_LT(start, 0.5 * (fresh + last)) << "fresh " << fresh << ", trained " << last << ", tuned run's first epoch "
                                         << start;

  DsgdTrainRunOptions missing = tune;
  missing.out = dir / "missing.dsgd";
  missing.init = dir / "no_such.dsgd";
  try {
    trainDsgd(missing);
    FAIL() << "a missing init file was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such.dsgd: init"), std::string::npos) << e.what();
  }
}

/// Runs the graspbench program (built beside the tests) and returns its exit status; output goes to `log`.
int graspbench(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(GRASPBENCH_BINARY_DIR) + "/graspbench " + args + " > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(DsgdTrainingLoop, TrainAndEvalCommands) {
  if (!fs::exists(fs::path(GRASPBENCH_BINARY_DIR) / "graspbench"))
    GTEST_SKIP() << "the graspbench program is not built";
  const fs::path data = writeBarDataset("cli_data", 5, 2, 12);
  const fs::path dir = testing_dsgd::tempPath("cli_out");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path log = dir / "log.txt";
  const std::string d = " --data " + data.string();
  // Bad input: exit 2 with a message naming the thing.
  EXPECT_EQ(graspbench("train" + d + " --config nope --epochs 1 --out " + (dir / "m.dsgd").string(), log), 2);
  EXPECT_NE(slurp(log).find("cpu-small"), std::string::npos) << slurp(log);  // the known configurations are listed
  EXPECT_EQ(graspbench("train" + d + " --epochs 0 --out " + (dir / "m.dsgd").string(), log), 2);
  EXPECT_NE(slurp(log).find("--epochs"), std::string::npos) << slurp(log);
  EXPECT_EQ(graspbench("train" + d + " --split nosuch --epochs 1 --out " + (dir / "m.dsgd").string(), log), 2);
  EXPECT_NE(slurp(log).find("nosuch"), std::string::npos) << slurp(log);
  EXPECT_EQ(
      graspbench("train --data " + (dir / "missing").string() + " --epochs 1 --out " + (dir / "m.dsgd").string(), log),
      2);
  EXPECT_NE(slurp(log).find("missing"), std::string::npos) << slurp(log);
  EXPECT_EQ(graspbench("train" + d + " --pgn-orientation degrees --epochs 1 --out " + (dir / "m.dsgd").string(), log),
            2);
  EXPECT_NE(slurp(log).find("--pgn-orientation"), std::string::npos) << slurp(log);
  EXPECT_NE(slurp(log).find("degrees"), std::string::npos) << slurp(log);
  EXPECT_EQ(graspbench("train" + d + " --rgn-confidence box --epochs 1 --out " + (dir / "m.dsgd").string(), log), 2);
  EXPECT_NE(slurp(log).find("--rgn-confidence"), std::string::npos) << slurp(log);
  EXPECT_EQ(graspbench("train" + d + " --init " + (dir / "none.dsgd").string() + " --epochs 1 --out " +
                           (dir / "m.dsgd").string(),
                       log),
            2);
  EXPECT_NE(slurp(log).find("none.dsgd: init: no such model file"), std::string::npos) << slurp(log);
  // A fine-tuned model keeps its starting model's architecture, so naming one as well is refused.
  EXPECT_EQ(graspbench("train" + d + " --init " + (dir / "none.dsgd").string() +
                           " --config cpu-small --epochs 1 --out " + (dir / "m.dsgd").string(),
                       log),
            2);
  EXPECT_NE(slurp(log).find("--config: not with --init"), std::string::npos) << slurp(log);

  // A freshly initialised model file evaluated per branch: Table II's keys, accuracies in [0, 1].
  ASSERT_EQ(graspbench("model create --config cpu-small --out " + (dir / "m.dsgd").string(), log), 0) << slurp(log);
  ASSERT_EQ(graspbench("eval --model " + (dir / "m.dsgd").string() + d + " --split val --threads 1 --out " +
                           (dir / "eval.json").string() + " --per-image " + (dir / "per_image.jsonl").string(),
                       log),
            0)
      << slurp(log);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "eval.json"));
  EXPECT_EQ(j.at("images").get<int>(), 2);
  // One line per image; each branch's accuracy is the mean of its per-image verdicts.
  std::map<std::string, int> correct, checked;
  std::vector<nlohmann::json> image_lines;
  int lines = 0;
  {
    std::ifstream in(dir / "per_image.jsonl");
    for (std::string line; std::getline(in, line); ++lines) {
      const auto r = nlohmann::json::parse(line);
      image_lines.push_back(r);
      for (const char* k : {"ggn", "pgn", "rgn", "dsgd"}) correct[k] += r.at("correct").at(k).get<bool>();
      // The branch alone with the check; the dataset has intrinsics, so every image is checked.
      for (const char* k : {"ggn", "pgn", "rgn"}) {
        ASSERT_TRUE(r.at("correct_checked").at(k).is_boolean()) << k;
        checked[k] += r.at("correct_checked").at(k).get<bool>();
      }
      EXPECT_TRUE(r.at("id").is_string());
      // Every candidate of a branch, best first; the first is the branch's top grasp with its verdict.
      for (const char* k : {"ggn", "pgn", "rgn"}) {
        const auto& list = r.at("candidates").at(k);
        ASSERT_EQ(list.empty(), r.at(k).is_null()) << k;
        if (list.empty()) continue;
        EXPECT_EQ(list.front().at("x"), r.at(k).at("x")) << k;
        EXPECT_EQ(list.front().at("correct"), r.at("correct").at(k)) << k;
        for (size_t i = 1; i < list.size(); ++i)
          EXPECT_LE(list[i].at("confidence").get<double>(), list[i - 1].at("confidence").get<double>())
              << k << " " << i;
      }
      EXPECT_EQ(r.at("candidates").at("ggn").size(), 1u);
    }
  }
  EXPECT_EQ(lines, 2);
  EXPECT_EQ(j.at("placement_candidates").get<int>(), 5);  // the default check
  EXPECT_LE(j.at("placement_moved").get<int>(), 2);
  // DSGD options through --param, as trials take them: the check off, and a bad value exits 2 naming the key.
  ASSERT_EQ(
      graspbench("eval --model " + (dir / "m.dsgd").string() + d +
                     " --split val --threads 1 --param placement_candidates=0 --out " + (dir / "eval0.json").string(),
                 log),
      0)
      << slurp(log);
  const nlohmann::json j0 = nlohmann::json::parse(slurp(dir / "eval0.json"));
  EXPECT_EQ(j0.at("placement_candidates").get<int>(), 0);
  EXPECT_EQ(j0.at("placement_moved").get<int>(), 0);
  EXPECT_EQ(j0.at("accuracy").at("rgn"), j.at("accuracy").at("rgn"));  // the branches do not depend on the check
  EXPECT_EQ(
      graspbench("eval --model " + (dir / "m.dsgd").string() + d + " --split val --param placement_max_end_offset=-1",
                 log),
      2);
  EXPECT_NE(slurp(log).find("placement_max_end_offset"), std::string::npos) << slurp(log);
  EXPECT_EQ(graspbench("eval --model " + (dir / "m.dsgd").string() + d + " --split val --param nonsense", log), 2);
  EXPECT_NE(slurp(log).find("key=value"), std::string::npos) << slurp(log);
  for (const char* k : {"ggn", "pgn", "rgn", "dsgd"}) {
    const double a = j.at("accuracy").at(k).get<double>();
    EXPECT_TRUE(a >= 0 && a <= 1) << k << " " << a;
    EXPECT_DOUBLE_EQ(a, correct[k] / 2.0) << k;
  }
  EXPECT_GT(j.at("ms_per_image").get<double>(), 0);
  EXPECT_EQ(j.at("config").get<std::string>(), "cpu-small");
  // The switching line: DSGD against the best branch alone with the check, recounted from the per-image lines.
  for (const char* k : {"ggn", "pgn", "rgn"})
    EXPECT_DOUBLE_EQ(j.at("accuracy_checked").at(k).get<double>(), checked[k] / 2.0) << k;
  const auto& sw = j.at("switching");
  const std::string best = sw.at("best_branch");
  EXPECT_DOUBLE_EQ(sw.at("best_branch_checked").get<double>(), j.at("accuracy_checked").at(best).get<double>());
  for (const char* k : {"ggn", "pgn", "rgn"})
    EXPECT_LE(j.at("accuracy_checked").at(k).get<double>(), sw.at("best_branch_checked").get<double>()) << k;
  int gained = 0, lost = 0;
  for (const auto& r : image_lines) {
    const bool d = r.at("correct").at("dsgd"), b = r.at("correct_checked").at(best);
    gained += d && !b, lost += b && !d;
  }
  EXPECT_EQ(sw.at("gained").get<int>(), gained);
  EXPECT_EQ(sw.at("lost").get<int>(), lost);
  EXPECT_DOUBLE_EQ(sw.at("sign_test_p").get<double>(), oneSidedSignTestP(gained, lost));
  int misses = 0, recoverable = 0;
  for (const auto& r : image_lines) {
    if (r.at("correct_checked").at(best).get<bool>()) continue;
    ++misses;
    bool other_right = false;
    for (const char* k : {"ggn", "pgn", "rgn"})
      other_right = other_right || (k != best && r.at("correct_checked").at(k).get<bool>());
    recoverable += other_right;
  }
  EXPECT_EQ(sw.at("best_branch_misses").get<int>(), misses);
  EXPECT_EQ(sw.at("recoverable").get<int>(), recoverable);
  EXPECT_LE(gained, recoverable);  // no switching gains more than the headroom
  const auto& in_sample = sw.at("in_sample");
  EXPECT_LE(in_sample.at("gained").get<int>(), recoverable);
  EXPECT_DOUBLE_EQ(in_sample.at("sign_test_p").get<double>(),
                   oneSidedSignTestP(in_sample.at("gained").get<int>(), in_sample.at("lost").get<int>()));
  EXPECT_LE(in_sample.at("sign_test_p").get<double>(), sw.at("sign_test_p").get<double>() + 1e-12)
      << "the model's own thresholds are one of the grid's pairs";

  // Predictions made from the ground truth score 1; the same rectangles moved off the bar score 0.
  const Dataset val = datasetSplit(readDataset(data), "val");
  Predictions truth, shifted;
  for (const auto& s : val.samples) {
    truth[s.id] = {s.positives.front()};
    GraspRect g = s.positives.front();
    g.x += 3 * std::max(g.width, g.height);  // no overlap left
    shifted[s.id] = {g};
  }
  writePredictions(dir / "truth.jsonl", truth);
  writePredictions(dir / "shifted.jsonl", shifted);
  for (const auto& [file, expected] : {std::pair{"truth", 1.0}, {"shifted", 0.0}}) {
    ASSERT_EQ(graspbench("eval --predictions " + (dir / (std::string(file) + ".jsonl")).string() + d +
                             " --split val --out " + (dir / "p.json").string(),
                         log),
              0)
        << slurp(log);
    const nlohmann::json p = nlohmann::json::parse(slurp(dir / "p.json"));
    EXPECT_EQ(p.at("images").get<int>(), 2);
    EXPECT_DOUBLE_EQ(p.at("accuracy").at("predictions").get<double>(), expected) << file;
    EXPECT_EQ(p.at("missing").get<int>(), 0);
  }

  // Two epochs from the command line: the model file, a CSV row per epoch and the checkpoint.
  ASSERT_EQ(graspbench("train" + d + " --config cpu-small --epochs 2 --batch 2 --limit 2 --threads 1 --out " +
                           (dir / "t.dsgd").string(),
                       log),
            0)
      << slurp(log);
  EXPECT_EQ(DsgdModel::load((dir / "t.dsgd").string()).config().pgn_orientation, "bins");
  // Calibrated in place on every image: eval then reports the stored thresholds and a DSGD accuracy no
  // lower than any branch's alone with the check (what the calibration compares it with).
  const std::string t = (dir / "t.dsgd").string(), c = (dir / "c.dsgd").string();
  fs::copy_file(t, c);
  ASSERT_EQ(graspbench("model calibrate --model " + c + d + " --split all --threads 1 --out " + c, log), 0)
      << slurp(log);
  EXPECT_NE(slurp(log).find("selection thresholds: rgn"), std::string::npos) << slurp(log);
  ASSERT_EQ(graspbench("eval --model " + c + d + " --split all --threads 1 --out " + (dir / "c.json").string(), log), 0)
      << slurp(log);
  const nlohmann::json ce = nlohmann::json::parse(slurp(dir / "c.json"));
  const DsgdModel cm = DsgdModel::load(c);
  EXPECT_DOUBLE_EQ(ce.at("rgn_threshold").get<double>(), cm.config().rgn_threshold);
  EXPECT_DOUBLE_EQ(ce.at("pgn_threshold").get<double>(), cm.config().pgn_threshold);
  for (const char* k : {"ggn", "pgn", "rgn"})
    EXPECT_GE(ce.at("accuracy").at("dsgd").get<double>(), ce.at("accuracy_checked").at(k).get<double>()) << k;
  EXPECT_EQ(graspbench("model calibrate --model " + c + d + " --split nosuch --out " + c, log), 2);
  EXPECT_NE(slurp(log).find("nosuch"), std::string::npos) << slurp(log);
  EXPECT_EQ(graspbench("model calibrate --model " + (dir / "none.dsgd").string() + d + " --out " + c, log), 2);
  EXPECT_NE(slurp(log).find("none.dsgd"), std::string::npos) << slurp(log);
  EXPECT_EQ(graspbench("model calibrate --model " + c + d + " --metric pixels --out " + c, log), 2);
  EXPECT_NE(slurp(log).find("--metric"), std::string::npos) << slurp(log);
  // The same with the vector orientation: it is stored in the model file.
  ASSERT_EQ(
      graspbench("train" + d +
                     " --config cpu-small --pgn-orientation vector --epochs 1 --batch 2 --limit 2 --threads 1 --out " +
                     (dir / "v.dsgd").string(),
                 log),
      0)
      << slurp(log);
  EXPECT_EQ(DsgdModel::load((dir / "v.dsgd").string()).config().pgn_orientation, "vector");
  std::ifstream csv(dir / "t.dsgd.csv");
  int rows = 0;
  for (std::string l; std::getline(csv, l);) ++rows;
  EXPECT_EQ(rows, 3);
  EXPECT_TRUE(fs::exists(dir / "t.dsgd.ckpt" / "state.json"));
}

}  // namespace
}  // namespace graspbench
