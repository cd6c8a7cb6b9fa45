// The `dsgd` detector on camera-sized images: RGD input, crop mapping, selection and ranking.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "support/dsgd_test_util.hpp"
#include "graspbench/detector/dsgd.hpp"
#include "graspbench/detector/torch_detectors.hpp"

namespace graspbench {
namespace {

TEST(DsgdRgd, BlueChannelIsNormalisedDepth) {
  cv::Mat rgb(4, 4, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::Mat depth(4, 4, CV_32FC1, cv::Scalar(0.8f));
  depth.at<float>(0, 0) = 0.6f;  // nearest -> 0
  depth.at<float>(1, 1) = 0.7f;  // halfway -> 127.5
  depth.at<float>(2, 2) = 0.0f;  // missing -> 255 (far)
  const cv::Mat rgd = makeRgdImage(rgb, depth);
  EXPECT_EQ(rgd.at<cv::Vec3b>(0, 0), cv::Vec3b(10, 20, 0));
  EXPECT_NEAR(rgd.at<cv::Vec3b>(1, 1)[2], 127.5, 1.0);
  EXPECT_EQ(rgd.at<cv::Vec3b>(2, 2)[2], 255);
  EXPECT_EQ(rgd.at<cv::Vec3b>(3, 3), cv::Vec3b(10, 20, 255));
  EXPECT_THROW(makeRgdImage(rgb, cv::Mat(3, 4, CV_32FC1, cv::Scalar(1))), std::invalid_argument);
}

TEST(DsgdDetector, MapsGraspsBackToCameraPixels) {
  auto model = DsgdModel::create(testing_dsgd::tinyConfig(), 4);
  DsgdOptions options{.threads = 1, .pgn_candidates = 8, .rgn_candidates = 8};
  // Reference: the centred 480×480 square of a 640×480 image, resized to 64×64, run directly.
  auto scene = testing_dsgd::blockScene(640, 480, 300, 250, 200, 60, 0.3);
  const cv::Mat rgd = makeRgdImage(scene.image.rgb, scene.image.depth);
  cv::Mat net_input;
  cv::resize(rgd(cv::Rect(80, 0, 480, 480)), net_input, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
  const DsgdResult direct = model.inferRgd(net_input, options);

  DsgdDetector detector(std::move(model), options);
  const DsgdResult all = detector.detectAll(scene.image);
  const double scale = 480.0 / 64.0;
  ASSERT_EQ(all.pgn.size(), direct.pgn.size());
  ASSERT_EQ(all.rgn.size(), direct.rgn.size());
  ASSERT_EQ(all.ggn.size(), 1u);
  auto check = [&](const GraspRect& a, const GraspRect& n) {
    // Pixel centre i of the network maps to 80 + (i + 0.5)·scale − 0.5 in the camera image.
    EXPECT_NEAR(a.x, 80 + (n.x + 0.5) * scale - 0.5, 1e-6);
    EXPECT_NEAR(a.y, (n.y + 0.5) * scale - 0.5, 1e-6);
    EXPECT_NEAR(a.width, n.width * scale, 1e-6);
    EXPECT_NEAR(a.height, n.height * scale, 1e-6);
    EXPECT_LT(angleDifference(a.angle, n.angle), 1e-6);  // float noise in the regressed (cos 2θ, sin 2θ)
    EXPECT_DOUBLE_EQ(a.confidence, n.confidence);
    EXPECT_EQ(a.branch, n.branch);
  };
  check(all.ggn[0], direct.ggn[0]);
  for (size_t i = 0; i < all.pgn.size(); ++i) check(all.pgn[i], direct.pgn[i]);
  for (size_t i = 0; i < all.rgn.size(); ++i) check(all.rgn[i], direct.rgn[i]);
  for (size_t i = 1; i < all.rgn.size(); ++i) EXPECT_GE(all.rgn[i - 1].confidence, all.rgn[i].confidence);
  for (size_t i = 1; i < all.pgn.size(); ++i) EXPECT_GE(all.pgn[i - 1].confidence, all.pgn[i].confidence);
  EXPECT_EQ(all.selected_branch,
            selectDsgdBranch(all.ggn, all.pgn, all.rgn, options.rgn_threshold.value_or(DsgdConfig{}.rgn_threshold),
                             options.pgn_threshold.value_or(DsgdConfig{}.pgn_threshold)));

  // detect() without the cascade: the selection first, then every other candidate by confidence.
  DsgdOptions every_branch = options;
  every_branch.cascade = false;
  DsgdDetector all_branches(DsgdModel::create(testing_dsgd::tinyConfig(), 4), every_branch);
  const auto ranked = all_branches.detect(scene.image);
  ASSERT_EQ(ranked.size(), all.ggn.size() + all.pgn.size() + all.rgn.size());
  EXPECT_EQ(ranked.front().branch, all.selected_branch);
  EXPECT_DOUBLE_EQ(ranked.front().x, all.selected.x);
  for (size_t i = 2; i < ranked.size(); ++i) EXPECT_GE(ranked[i - 1].confidence, ranked[i].confidence);
}

TEST(DsgdDetector, ThresholdsSwitchBranches) {
  auto model = DsgdModel::create(testing_dsgd::tinyConfig(), 4);
  auto scene = testing_dsgd::blockScene(64, 64, 30, 30, 25, 8, 0.0);
  DsgdDetector always_rgn(DsgdModel::create(testing_dsgd::tinyConfig(), 4), {.rgn_threshold = 0.0, .threads = 1});
  EXPECT_EQ(always_rgn.detectAll(scene.image).selected_branch, "rgn");
  DsgdDetector always_pgn(DsgdModel::create(testing_dsgd::tinyConfig(), 4),
                          {.rgn_threshold = 1.0, .pgn_threshold = 0.0, .threads = 1});
  EXPECT_EQ(always_pgn.detectAll(scene.image).selected_branch, "pgn");
  DsgdDetector always_ggn(std::move(model), {.rgn_threshold = 1.0, .pgn_threshold = 1.0, .threads = 1});
  const auto r = always_ggn.detectAll(scene.image);
  EXPECT_EQ(r.selected_branch, "ggn");
  EXPECT_EQ(r.selected.branch, "ggn");
}

// The cascade runs a branch only where those above it did not decide; the selection is the same as with all three.
TEST(DsgdDetector, CascadeStopsAtTheDecidingBranch) {
  auto scene = testing_dsgd::blockScene(64, 64, 30, 30, 25, 8, 0.0);
  struct Case {
    double rgn_threshold, pgn_threshold;
    const char* selected;
    std::set<std::string> branches_listed;
  };
  for (const Case& c : {Case{0.0, 0.0, "rgn", {"rgn"}}, Case{1.0, 0.0, "pgn", {"rgn", "pgn"}},
                        Case{1.0, 1.0, "ggn", {"rgn", "pgn", "ggn"}}}) {
    SCOPED_TRACE(c.selected);
    DsgdOptions o{.rgn_threshold = c.rgn_threshold, .pgn_threshold = c.pgn_threshold, .threads = 1};
    DsgdDetector cascade(DsgdModel::create(testing_dsgd::tinyConfig(), 4), o);
    o.cascade = false;
    DsgdDetector full(DsgdModel::create(testing_dsgd::tinyConfig(), 4), o);
    const DsgdResult all = full.detectAll(scene.image);
    ASSERT_EQ(all.selected_branch, c.selected);
    const auto ranked = cascade.detect(scene.image);
    ASSERT_FALSE(ranked.empty());
    EXPECT_EQ(ranked.front().branch, c.selected);
    EXPECT_DOUBLE_EQ(ranked.front().x, all.selected.x);
    EXPECT_DOUBLE_EQ(ranked.front().confidence, all.selected.confidence);
    std::set<std::string> listed;
    for (const auto& g : ranked) listed.insert(g.branch);
    EXPECT_EQ(listed, c.branches_listed);
    size_t expected = 0;
    if (c.branches_listed.count("rgn")) expected += all.rgn.size();
    if (c.branches_listed.count("pgn")) expected += all.pgn.size();
    if (c.branches_listed.count("ggn")) expected += all.ggn.size();
    EXPECT_EQ(ranked.size(), expected);
    // detectAll ignores the cascade: evaluation always scores every branch.
    const DsgdResult every = cascade.detectAll(scene.image);
    EXPECT_EQ(every.ggn.size(), 1u);
    EXPECT_EQ(every.pgn.size(), all.pgn.size());
    EXPECT_EQ(every.rgn.size(), all.rgn.size());
  }
}

// Inference flushes subnormal floats to zero for speed, but the calling thread steps the physics next: its
// floating-point mode must come back as it was.
TEST(DsgdDetector, LeavesTheCallersFloatingPointModeAsItFoundIt) {
  DsgdDetector detector(DsgdModel::create(testing_dsgd::tinyConfig(), 4), {.threads = 1});
  auto scene = testing_dsgd::blockScene(64, 64, 30, 30, 25, 8, 0.0);
  volatile float tiny = 1e-30f, factor = 1e-10f;
  ASSERT_GT(tiny * factor, 0.0f);  // 1e-40 is subnormal, not zero, under IEEE arithmetic
  detector.detect(scene.image);
  EXPECT_GT(tiny * factor, 0.0f);
  EXPECT_FLOAT_EQ(float(tiny * factor) / 1e-40f, 1.0f);
  volatile double tiny_d = 1e-300, factor_d = 1e-15;
  detector.detectAll(scene.image);
  EXPECT_GT(tiny_d * factor_d, 0.0);
}

TEST(DsgdDetector, RegisteredWithTheRegistry) {
  registerTorchDetectors();
  auto& reg = DetectorRegistry::instance();
  ASSERT_TRUE(reg.contains("dsgd"));
  ASSERT_TRUE(reg.contains("torchscript"));
  const std::string path = testing_dsgd::tempPath("registry.dsgd");
  DsgdModel::create(testing_dsgd::tinyConfig(), 1).save(path);
  DetectorConfig config;
  config.model_path = path;
  config.threads = 1;
  config.params["pgn_threshold"] = "0.5";
  auto det = reg.create("dsgd", config);
  EXPECT_EQ(det->name(), "dsgd");
  auto scene = testing_dsgd::blockScene(64, 64, 30, 30, 25, 8, 0.0);
  const auto grasps = det->detect(scene.image);
  ASSERT_FALSE(grasps.empty());
  config.params["pgn_threshold"] = "high";
  EXPECT_THROW(reg.create("dsgd", config), std::invalid_argument);
  config.params["pgn_threshold"] = "1.5";  // a threshold on a confidence in [0, 1]
  EXPECT_THROW(reg.create("dsgd", config), std::invalid_argument);
  config.params["pgn_threshold"] = "0.5";
  config.params["rgn_candidates"] = "0";
  EXPECT_THROW(reg.create("dsgd", config), std::invalid_argument);
  config.params.erase("rgn_candidates");
  config.params.clear();
  config.params["cascade"] = "false";
  EXPECT_NO_THROW(reg.create("dsgd", config));
  config.params["cascade"] = "sometimes";
  EXPECT_THROW(reg.create("dsgd", config), std::invalid_argument);
  config.params.clear();
  config.params["colour"] = "red";
  EXPECT_THROW(reg.create("dsgd", config), std::invalid_argument);
  EXPECT_THROW(reg.create("dsgd", DetectorConfig{}), std::invalid_argument);  // no model_path
  std::filesystem::remove(path);
}

// The placement check through the detector: the selected grasp is the one placementCheckedRank picks among the
// RGN's grasps on the image's own object regions, it leads detect()'s list, and off it is the RGN's best.
TEST(DsgdDetector, PlacementCheckPicksAmongTheSelectedBranchsGrasps) {
  auto scene = testing_dsgd::blockScene(128, 128, 64, 64, 100, 12, 0.3);  // a long bar: elongation about 8
  scene.image.intrinsics = {128, 128, 120.0, 120.0, 63.5, 63.5};
  scene.image.table_depth = 0.70;
  DsgdOptions on{.rgn_threshold = 0.0, .threads = 1, .rgn_candidates = 20};
  on.placement_candidates = 20;  // every RGN grasp may be chosen: an untrained RGN puts its best anywhere
  on.placement_max_end_offset = 0.2;
  DsgdDetector with_check(DsgdModel::create(testing_dsgd::tinyConfig(), 4), on);
  const DsgdResult r = with_check.detectAll(scene.image);
  ASSERT_EQ(r.selected_branch, "rgn");
  ASSERT_GE(r.rgn.size(), 2u);
  const ObjectRegions regions(objectMask(heightAboveSupport(scene.image), on.placement_min_height));
  const int rank = placementCheckedRank(r.rgn, regions, on);
  EXPECT_EQ(r.selected_rank, rank);
  EXPECT_EQ(r.selected.x, r.rgn[size_t(rank)].x);
  EXPECT_EQ(r.selected.confidence, r.rgn[size_t(rank)].confidence);
  const auto ranked = with_check.detect(scene.image);
  ASSERT_FALSE(ranked.empty());
  EXPECT_EQ(ranked.front().x, r.selected.x);
  EXPECT_EQ(ranked.size(), r.rgn.size());  // the cascade ran the RGN alone; each of its grasps once

  DsgdOptions off = on;
  off.placement_candidates = 0;
  DsgdDetector without(DsgdModel::create(testing_dsgd::tinyConfig(), 4), off);
  const DsgdResult r0 = without.detectAll(scene.image);
  EXPECT_EQ(r0.selected_rank, 0);
  EXPECT_EQ(r0.selected.x, r0.rgn.front().x);
  // Same weights, same image: the check changes only which grasp is selected.
  ASSERT_EQ(r0.rgn.size(), r.rgn.size());
  for (size_t i = 0; i < r.rgn.size(); ++i) EXPECT_EQ(r0.rgn[i].x, r.rgn[i].x);
}

TEST(DsgdDetector, BadPlacementOptionsThrowNamingThem) {
  DsgdOptions o{.threads = 1};
  o.placement_candidates = -1;
  EXPECT_THROW(DsgdDetector(DsgdModel::create(testing_dsgd::tinyConfig(), 4), o), std::invalid_argument);
  o.placement_candidates = 5;
  o.placement_min_elongation = std::nan("");
  try {
    DsgdDetector d(DsgdModel::create(testing_dsgd::tinyConfig(), 4), o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("placement_min_elongation"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspbench
