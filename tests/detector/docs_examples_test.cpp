// The worked examples of docs/detectors.md and docs/datasets.md, compiled and checked here so that the
// documentation keeps running.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "graspbench/detector/baselines.hpp"
#include "graspbench/detector/dataset.hpp"
#include "graspbench/detector/detector.hpp"
#include "graspbench/detector/metric.hpp"
#include "graspbench/detector/predictions.hpp"

#include "support/test_scratch.hpp"

namespace fs = std::filesystem;
using namespace graspbench;

namespace {

// A table at 0.8 m and a 40 mm x 120 mm block whose top is 50 mm above it (no perspective on the
// sides: good enough for an example), seen by a Kinect-like camera.
RgbdImage exampleImage() {
  RgbdImage image;
  image.intrinsics = CameraIntrinsics{};  // 640x480, fx = fy = 570.3
  image.depth = cv::Mat(480, 640, CV_32F, cv::Scalar(0.8f));
  image.rgb = cv::Mat(480, 640, CV_8UC3, cv::Scalar(120, 120, 120));
  const int half_w = static_cast<int>(0.02 * 570.3 / 0.75), half_h = static_cast<int>(0.06 * 570.3 / 0.75);
  image.depth(cv::Rect(320 - half_w, 240 - half_h, 2 * half_w, 2 * half_h)).setTo(0.75f);
  image.table_depth = 0.8;
  return image;
}

// docs/detectors.md, "A detector of your own".
class CentreDetector : public Detector {
 public:
  explicit CentreDetector(double width_px) : width_px_(width_px) {}
  std::vector<GraspRect> detect(const RgbdImage& image) override {
    GraspRect g;
    g.x = image.depth.cols / 2.0;
    g.y = image.depth.rows / 2.0;
    g.width = width_px_;
    g.height = 15;
    g.confidence = 1.0;
    g.branch = "centre";
    return {g};
  }
  std::string name() const override { return "centre"; }

 private:
  double width_px_;
};

}  // namespace

TEST(DocsExamples, DetectorsMd) {
  // --- docs/detectors.md: using the registry
  registerBuiltinDetectors();
  DetectorConfig config;
  config.params = {{"max_opening", "0.085"}, {"angles", "12"}};
  std::unique_ptr<Detector> detector = DetectorRegistry::instance().create("analytic", config);
  const std::vector<GraspRect> grasps = detector->detect(exampleImage());
  // grasps[0]: centre (319.5, 239.5) px, angle 0 (closing along the 40 mm side), width ~38 px
  // (40 mm + 10 mm margin at 0.75 m), height ~15 px (20 mm pad).
  ASSERT_FALSE(grasps.empty());
  EXPECT_NEAR(grasps[0].x, 319.5, 1.5);
  EXPECT_NEAR(grasps[0].y, 239.5, 1.5);
  EXPECT_NEAR(angleDifference(grasps[0].angle, 0.0), 0.0, 0.01);
  EXPECT_NEAR(grasps[0].width, 0.05 * 570.3 / 0.75, 2.0);
  EXPECT_NEAR(grasps[0].height, 0.02 * 570.3 / 0.75, 0.5);

  // --- docs/detectors.md: a detector of your own
  DetectorRegistry::instance().add("centre", "one grasp at the image centre", [](const DetectorConfig& cfg) {
    const auto it = cfg.params.find("width_px");
    return std::make_unique<CentreDetector>(it == cfg.params.end() ? 40.0 : std::stod(it->second));
  });
  auto centre = DetectorRegistry::instance().create("centre", {});
  EXPECT_EQ(centre->detect(exampleImage()).at(0).width, 40.0);
}

TEST(DocsExamples, DatasetsMd) {
  const graspbench_test::ScratchDir scratch;
  const fs::path root = scratch / "cornell";

  // --- docs/datasets.md: writing a Cornell tree
  const RgbdImage image = exampleImage();
  GraspRect good;  // across the block
  good.x = 319.5, good.y = 239.5, good.width = 38, good.height = 15, good.angle = 0.0;
  GraspRect bad = good;  // along it: far wider than the stroke
  bad.angle = std::numbers::pi / 2, bad.width = 100;
  {
    CornellWriter writer(root, {.write_point_cloud = false});
    for (int n = 100; n < 110; ++n)
      writer.add(n, image.rgb, image.depth, image.intrinsics, {good}, {bad}, n < 105 ? "block" : "brick");
    writer.finish();  // writes objects.json
  }

  // --- docs/datasets.md: reading, splitting, scoring
  const Dataset dataset = readCornell(root);
  const Splits splits =
      makeSplits(dataset, {.kind = SplitKind::kObject, .fractions = {{"train", 0.5}, {"test", 0.5}}, .seed = 1});
  writeSplits(root / "splits.json", splits);
  const Dataset test = dataset.subset(readSplits(root / "splits.json").ids.at("test"));

  registerBuiltinDetectors();
  auto analytic = DetectorRegistry::instance().create("analytic", {});
  Predictions predictions;
  for (std::size_t i = 0; i < test.size(); ++i) {
    const RgbdImage frame = test.loadImage(i, CameraIntrinsics{});  // axial depth: Cornell TIFFs hold range
    predictions[test.samples[i].id] = analytic->detect(frame);
  }
  writePredictions(root / "predictions.jsonl", predictions);
  const EvaluationResult exact = evaluate(test, readPredictions(root / "predictions.jsonl"));
  const EvaluationResult published = evaluate(test, predictions, {.mode = IouMode::kRasterised});
  // exact.accuracy == 1 and published.accuracy == 1: the analytic grasp matches `good` on every image.
  EXPECT_EQ(dataset.size(), 10u);
  EXPECT_EQ(test.size(), 5u);
  EXPECT_DOUBLE_EQ(exact.accuracy, 1.0);
  EXPECT_DOUBLE_EQ(published.accuracy, 1.0);
}
