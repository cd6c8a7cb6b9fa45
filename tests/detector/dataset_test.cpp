#include "graspbench/detector/dataset.hpp"

#include <cmath>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "graspbench/detector/predictions.hpp"

#include "support/test_scratch.hpp"

namespace fs = std::filesystem;

namespace graspbench {
namespace {

const CameraIntrinsics kSmall{64, 48, 60.0, 62.0, 31.5, 23.5};

cv::Mat makeRgb(int seed) {
  cv::Mat rgb(48, 64, CV_8UC3);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(u * 4, v * 5, (seed * 37 + u + v) % 256);
  return rgb;
}

cv::Mat makeDepth(int seed) {  // a tilted plane with one missing pixel, metres
  cv::Mat d(48, 64, CV_32F);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) d.at<float>(v, u) = static_cast<float>(0.6 + 0.001 * u + 0.002 * v + 0.01 * seed);
  d.at<float>(5, 7) = 0.0f;
  return d;
}

GraspRect rect(double x, double y, double w, double h, double angle, double conf = 0.0) {
  GraspRect r;
  r.x = x, r.y = y, r.width = w, r.height = h, r.angle = angle, r.confidence = conf;
  return r;
}

void expectSameRect(const GraspRect& a, const GraspRect& b) {
  EXPECT_NEAR(a.x, b.x, 1e-6);
  EXPECT_NEAR(a.y, b.y, 1e-6);
  EXPECT_NEAR(a.width, b.width, 1e-6);
  EXPECT_NEAR(a.height, b.height, 1e-6);
  EXPECT_NEAR(angleDifference(a.angle, b.angle), 0.0, 1e-9);
  // Corners, the format's actual content, agree too.
  const auto ca = a.corners(), cb = b.corners();
  double best = 1e9;  // a rectangle at angle + pi lists the same corners in another order
  for (int shift = 0; shift < 4; shift += 2) {
    double err = 0;
    for (int i = 0; i < 4; ++i)
      err = std::max({err, std::abs(ca[i][0] - cb[(i + shift) % 4][0]), std::abs(ca[i][1] - cb[(i + shift) % 4][1])});
    best = std::min(best, err);
  }
  EXPECT_LT(best, 1e-6);
}

const std::vector<GraspRect> kPos = {rect(30.25, 20.5, 18.125, 7.5, 0.3), rect(12.0, 33.0, 10.0, 5.0, -1.2),
                                     rect(40.1, 10.7, 22.3, 8.9, 2.9)};
const std::vector<GraspRect> kNeg = {rect(5.5, 6.5, 9.0, 4.0, 1.0)};

TEST(Cornell, WriteReadRoundTrip) {
  const graspbench_test::ScratchDir scratch("cornell");
  const fs::path root = scratch.path();
  {
    CornellWriter w(root);
    w.add(100, makeRgb(0), makeDepth(0), kSmall, kPos, kNeg, "mug");
    w.add(101, makeRgb(1), makeDepth(1), kSmall, {kPos[1]}, {}, "mug");
    w.add(205, makeRgb(2), makeDepth(2), kSmall, {kPos[2], kPos[0]}, kNeg, "can");
    w.finish();
  }
  EXPECT_TRUE(fs::exists(root / "01" / "pcd0100r.png"));
  EXPECT_TRUE(fs::exists(root / "02" / "pcd0205d.tiff"));
  std::vector<std::string> warnings;
  const Dataset ds = readCornell(root, {.warn = [&](const std::string& m) { warnings.push_back(m); }});
  EXPECT_TRUE(warnings.empty());
  ASSERT_EQ(ds.size(), 3u);
  EXPECT_EQ(ds.samples[0].id, "pcd0100");
  EXPECT_EQ(ds.samples[2].id, "pcd0205");
  EXPECT_EQ(ds.samples[0].object, "mug");
  EXPECT_EQ(ds.samples[2].object, "can");
  EXPECT_EQ(ds.objects(), (std::vector<std::string>{"can", "mug"}));
  ASSERT_EQ(ds.samples[0].positives.size(), 3u);
  for (int i = 0; i < 3; ++i) expectSameRect(ds.samples[0].positives[i], kPos[i]);
  ASSERT_EQ(ds.samples[0].negatives.size(), 1u);
  expectSameRect(ds.samples[0].negatives[0], kNeg[0]);
  expectSameRect(ds.samples[2].positives[0], kPos[2]);

  EXPECT_EQ(cv::norm(ds.loadRgb(2), makeRgb(2), cv::NORM_INF), 0.0);
  // The TIFF holds range (the public tools' convention); converting back gives the axial depth.
  const cv::Mat range = ds.loadDepth(0), axial = ds.loadAxialDepth(0, kSmall);
  EXPECT_EQ(ds.depthKind(), DepthKind::kRange);
  const double a = (63 - kSmall.cx) / kSmall.fx, b = (47 - kSmall.cy) / kSmall.fy;
  EXPECT_NEAR(range.at<float>(47, 63), makeDepth(0).at<float>(47, 63) * std::sqrt(1 + a * a + b * b), 1e-6);
  EXPECT_LT(cv::norm(axial, makeDepth(0), cv::NORM_INF), 1e-6);
  EXPECT_EQ(axial.at<float>(5, 7), 0.0f);
  const RgbdImage frame = ds.loadImage(1, kSmall);
  EXPECT_EQ(frame.intrinsics.width, 64);
  EXPECT_LT(cv::norm(frame.depth, makeDepth(1), cv::NORM_INF), 1e-6);
  EXPECT_EQ(cv::norm(frame.rgb, makeRgb(1), cv::NORM_INF), 0.0);
}

TEST(Cornell, OpeningIsTheFirstEdgeOfEachBlock) {
  // Public loaders read |p1 - p0| as the gripper opening; check the bytes we write follow that.
  const graspbench_test::ScratchDir scratch("cornell_order");
  const fs::path root = scratch.path();
  writeCornellRectangles(root / "r.txt", {rect(50, 40, 30, 10, 0.0)});
  std::ifstream in(root / "r.txt");
  double x[4], y[4];
  for (int i = 0; i < 4; ++i) in >> x[i] >> y[i];
  EXPECT_NEAR(std::hypot(x[1] - x[0], y[1] - y[0]), 30.0, 1e-12);
  EXPECT_NEAR(std::hypot(x[2] - x[1], y[2] - y[1]), 10.0, 1e-12);
  EXPECT_NEAR(y[1] - y[0], 0.0, 1e-12);  // angle 0: the opening runs along +x
}

TEST(Cornell, DepthFromThePointCloudWhenTheTiffIsMissing) {
  const graspbench_test::ScratchDir scratch("cornell_pcd");
  const fs::path root = scratch.path();
  {
    CornellWriter w(root);
    w.add(300, makeRgb(3), makeDepth(3), kSmall, kPos, {}, "box");
  }
  fs::remove(root / "03" / "pcd0300d.tiff");
  const Dataset ds = readCornell(root);
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds.samples[0].depth_path.extension(), ".txt");
  const cv::Mat axial = ds.loadAxialDepth(0, kSmall);
  EXPECT_LT(cv::norm(axial, makeDepth(3), cv::NORM_INF), 1e-5);

  // Without the fallback the sample is reported and skipped; strict mode makes that an error.
  std::vector<std::string> warnings;
  const Dataset none = readCornell(
      root, {.warn = [&](const std::string& m) { warnings.push_back(m); }, .depth_from_point_cloud = false});
  EXPECT_EQ(none.size(), 0u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("pcd0300d.tiff"), std::string::npos) << warnings[0];
  DatasetReadOptions strict;
  strict.strict = true;
  strict.depth_from_point_cloud = false;
  EXPECT_THROW(readCornell(root, strict), std::runtime_error);
}

TEST(Cornell, MalformedAndNanRectangles) {
  const graspbench_test::ScratchDir scratch("cornell_bad");
  const fs::path root = scratch.path();
  const fs::path file = root / "pcd0001cpos.txt";
  {
    std::ofstream out(file);
    out << "10 20\n40 20\n40 30\n10 30\n"   // good
        << "NaN NaN\nNaN NaN\n1 2\n3 4\n"   // NaN block
        << "50 60\n80 60\n80 70\n50 70\n";  // good
  }
  std::vector<std::string> warnings;
  const auto rects = readCornellRectangles(file, [&](const std::string& m) { warnings.push_back(m); });
  ASSERT_EQ(rects.size(), 2u);
  EXPECT_NEAR(rects[1].x, 65.0, 1e-12);
  EXPECT_NEAR(rects[1].width, 30.0, 1e-12);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("pcd0001cpos.txt:5-8"), std::string::npos) << warnings[0];

  { std::ofstream(file) << "10 20\n40 20\n40 x30\n10 30\n"; }
  try {
    readCornellRectangles(file);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pcd0001cpos.txt:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("40 x30"), std::string::npos) << e.what();
  }
  { std::ofstream(file) << "10 20\n40 20\n40 30\n"; }
  EXPECT_THROW(readCornellRectangles(file), std::runtime_error);
}

TEST(Cornell, BadPointCloudAndMissingImagesAreReported) {
  const graspbench_test::ScratchDir scratch("cornell_bad_pcd");
  const fs::path root = scratch.path();
  const fs::path cloud = root / "pcd0001.txt";
  {
    std::ofstream out(cloud);
    out << "# .PCD v.7 - Point Cloud Data file format\nFIELDS x y z rgb index\nSIZE 4 4 4 4 4\nTYPE F F F F U\n"
           "COUNT 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n"
           "30 40 1200 4.2e-39 3\n1 2 3 0 99999\n";
  }
  try {
    readCornellPointCloud(cloud, 4, 4);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pcd0001.txt:11: index 99999"), std::string::npos) << e.what();
  }
  // The first point alone: range sqrt(30^2 + 40^2 + 1200^2) mm at row 0, column 3.
  { std::ofstream(cloud, std::ios::trunc) << "FIELDS x y z rgb index\nDATA ascii\n30 40 1200 0 3\n"; }
  const cv::Mat range = readCornellPointCloud(cloud, 4, 4);
  EXPECT_NEAR(range.at<float>(0, 3), std::sqrt(30.0 * 30 + 40 * 40 + 1200 * 1200) / 1000.0, 1e-6);
  EXPECT_EQ(cv::countNonZero(range), 1);

  Dataset ds;
  ds.samples.push_back({"pcd0002", root / "nope.png", root / "nope.tiff", {}, {}, {}, "x"});
  try {
    ds.loadRgb(0);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nope.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ds.loadDepth(0), std::runtime_error);
}

TEST(Jacquard, WriteReadRoundTrip) {
  const graspbench_test::ScratchDir scratch("jacquard");
  const fs::path root = scratch.path();
  const std::vector<GraspRect> g0 = {rect(30.5, 20.25, 25.0, 9.0, 0.7), rect(28.0, 22.0, 15.0, 9.0, -0.4)};
  const std::vector<GraspRect> g1 = {rect(10.0, 11.0, 12.0, 6.0, 1.5)};
  writeJacquardSample(root, "1a2b3c", 0, makeRgb(0), makeDepth(0), g0);
  writeJacquardSample(root, "1a2b3c", 1, makeRgb(1), makeDepth(1), g1);
  writeJacquardSample(root, "ffee99", 0, makeRgb(2), makeDepth(2), g1);
  EXPECT_TRUE(fs::exists(root / "1a2b3c" / "0_1a2b3c_perfect_depth.tiff"));
  const Dataset ds = readJacquard(root);
  ASSERT_EQ(ds.size(), 3u);
  EXPECT_EQ(ds.samples[0].id, "0_1a2b3c");
  EXPECT_EQ(ds.samples[0].object, "1a2b3c");
  EXPECT_EQ(ds.samples[1].id, "0_ffee99");  // ids sort as text
  EXPECT_EQ(ds.samples[1].object, "ffee99");
  EXPECT_EQ(ds.samples[2].id, "1_1a2b3c");
  ASSERT_EQ(ds.samples[0].positives.size(), 2u);
  for (int i = 0; i < 2; ++i) expectSameRect(ds.samples[0].positives[i], g0[i]);
  EXPECT_EQ(ds.depthKind(), DepthKind::kAxial);
  EXPECT_LT(cv::norm(ds.loadDepth(2), makeDepth(1), cv::NORM_INF), 1e-7);
  EXPECT_EQ(readDataset(root).format, DatasetFormat::kJacquard);

  // Angles are degrees in image axes: 90 means closing along +y.
  { std::ofstream(root / "ffee99" / "0_ffee99_grasps.txt") << "10;20;90;30;8\n"; }
  const auto g = readJacquardGrasps(root / "ffee99" / "0_ffee99_grasps.txt");
  ASSERT_EQ(g.size(), 1u);
  EXPECT_NEAR(g[0].corners()[2][1] - g[0].corners()[1][1], 30.0, 1e-9);

  { std::ofstream(root / "ffee99" / "0_ffee99_grasps.txt") << "10;20;90;30;8\n10;20;abc;30;8\n"; }
  try {
    readJacquard(root);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("0_ffee99_grasps.txt:2"), std::string::npos) << e.what();
  }
  fs::remove(root / "ffee99" / "0_ffee99_grasps.txt");
  fs::remove(root / "1a2b3c" / "1_1a2b3c_perfect_depth.tiff");
  std::vector<std::string> warnings;
  EXPECT_EQ(readJacquard(root, {.warn = [&](const std::string& m) { warnings.push_back(m); }}).size(), 1u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("1_1a2b3c_perfect_depth.tiff"), std::string::npos);
}

Dataset syntheticDataset(int n, int objects) {
  Dataset ds;
  for (int i = 0; i < n; ++i) {
    GraspSample s;
    char id[16];
    std::snprintf(id, sizeof id, "pcd%04d", i);
    s.id = id;
    s.object = "obj" + std::to_string(i % objects);
    ds.samples.push_back(s);
  }
  return ds;
}

TEST(Splits, ReproducibleDisjointAndComplete) {
  const Dataset ds = syntheticDataset(50, 12);
  SplitOptions opt{.kind = SplitKind::kImage, .fractions = {{"train", 0.6}, {"val", 0.2}, {"test", 0.2}}, .seed = 5};
  const Splits a = makeSplits(ds, opt), b = makeSplits(ds, opt);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(a.ids.at("train").size(), 30u);
  EXPECT_EQ(a.ids.at("val").size(), 10u);
  EXPECT_EQ(a.ids.at("test").size(), 10u);
  std::set<std::string> all;
  for (const auto& [name, ids] : a.ids) all.insert(ids.begin(), ids.end());
  EXPECT_EQ(all.size(), 50u);
  opt.seed = 6;
  EXPECT_NE(makeSplits(ds, opt).ids, a.ids);

  opt.kind = SplitKind::kObject;
  const Splits o = makeSplits(ds, opt);
  std::map<std::string, std::string> split_of_object;
  for (const auto& [name, ids] : o.ids)
    for (const auto& id : ids) {
      const std::string obj = ds.find(id)->object;
      auto [it, inserted] = split_of_object.emplace(obj, name);
      EXPECT_EQ(it->second, name) << obj << " appears in two splits";
    }
  EXPECT_EQ(split_of_object.size(), 12u);

  const graspbench_test::ScratchDir scratch("splits");
  const fs::path file = scratch.path() / "splits.json";
  writeSplits(file, o);
  const Splits back = readSplits(file);
  EXPECT_EQ(back.ids, o.ids);
  EXPECT_EQ(back.options.seed, 6u);
  EXPECT_EQ(back.options.kind, SplitKind::kObject);
  EXPECT_EQ(back.options.fractions, opt.fractions);
  EXPECT_EQ(ds.subset(back.ids.at("test")).size(), back.ids.at("test").size());

  opt.fractions = {{"train", 0.7}, {"test", 0.2}};
  EXPECT_THROW(makeSplits(ds, opt), std::invalid_argument);
  { std::ofstream(file) << R"({"kind": "pixel", "seed": 1, "fractions": [], "splits": {}})"; }
  EXPECT_THROW(readSplits(file), std::runtime_error);
}

TEST(Predictions, RoundTripAndEvaluate) {
  Dataset ds = syntheticDataset(4, 4);
  for (auto& s : ds.samples) s.positives = {rect(100, 80, 60, 20, 0.2)};
  Predictions p;
  p["pcd0000"] = {rect(100, 80, 60, 20, 0.2, 0.9)};                                   // exact hit
  p["pcd0001"] = {rect(300, 80, 60, 20, 0.2, 0.9), rect(100, 80, 60, 20, 0.2, 0.1)};  // top one misses
  p["pcd0002"] = {rect(104, 83, 60, 20, 0.2 + 0.4, 0.5)};                             // 23 degrees off: hit
  p["other"] = {rect(1, 1, 1, 1, 0)};                                                 // not in the dataset
  const graspbench_test::ScratchDir scratch("pred");
  const fs::path file = scratch.path() / "predictions.jsonl";
  writePredictions(file, p);
  const Predictions back = readPredictions(file);
  ASSERT_EQ(back.size(), 4u);
  expectSameRect(back.at("pcd0001")[1], p.at("pcd0001")[1]);
  EXPECT_DOUBLE_EQ(back.at("pcd0001")[0].confidence, 0.9);

  const EvaluationResult r = evaluate(ds, back);
  EXPECT_EQ(r.images, 4u);
  EXPECT_EQ(r.correct, 2u);
  EXPECT_EQ(r.missing, 1u);
  EXPECT_EQ(r.unknown, 1u);
  EXPECT_DOUBLE_EQ(r.accuracy, 0.5);
  EXPECT_TRUE(r.per_image[0].correct);
  EXPECT_FALSE(r.per_image[1].correct);
  EXPECT_FALSE(r.per_image[3].predicted);
  EXPECT_NEAR(*r.per_image[0].best_iou, 1.0, 1e-5);
  EXPECT_EQ(evaluate(ds, back, {.mode = IouMode::kRasterised}).correct, 2u);

  {
    std::ofstream(file) << R"({"id": "a", "grasps": []})"
                        << "\n"
                        << R"({"id": "b", "grasps": [{"x": 1, "y": 2}]})"
                        << "\n";
  }
  try {
    readPredictions(file);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("predictions.jsonl:2: grasps[0].width: missing"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace graspbench
