// DSGD's loss primitives against values computed by hand.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "graspbench/detector/dsgd.hpp"

namespace graspbench {
namespace {

TEST(DsgdLoss, RegressionIsRelativeEuclideanError) {
  // R* = (3, 4) has norm 5; R − R* = (1, −1) has norm √2.
  EXPECT_NEAR(dsgd_loss::regression({4, 3}, {3, 4}), std::sqrt(2.0) / 5.0, 1e-6);
  EXPECT_NEAR(dsgd_loss::regression({0.5f, 0.5f, 0.2f, 0.1f}, {0.5f, 0.5f, 0.2f, 0.1f}), 0.0, 1e-7);
  // Scale invariance: both scaled by 10.
  EXPECT_NEAR(dsgd_loss::regression({40, 30}, {30, 40}), std::sqrt(2.0) / 5.0, 1e-6);
  EXPECT_THROW(dsgd_loss::regression({1, 2}, {1}), std::invalid_argument);
}

TEST(DsgdLoss, ClassificationIsCrossEntropy) {
  // Logits (0, ln 3): p = (1/4, 3/4).
  EXPECT_NEAR(dsgd_loss::classification({0.0f, float(std::log(3.0))}, 1), -std::log(0.75), 1e-6);
  EXPECT_NEAR(dsgd_loss::classification({0.0f, float(std::log(3.0))}, 0), -std::log(0.25), 1e-6);
  // Uniform over 50 angle bins: ln 50.
  EXPECT_NEAR(dsgd_loss::classification(std::vector<float>(50, 0.3f), 17), std::log(50.0), 1e-5);
  EXPECT_THROW(dsgd_loss::classification({0, 0}, 2), std::invalid_argument);
}

TEST(DsgdLoss, SegmentationIsMeanBinaryCrossEntropy) {
  // Logits 0 and ln 4 -> probabilities 0.5 and 0.8; targets 1 and 0.
  const double expected = -(std::log(0.5) + std::log(1 - 0.8)) / 2;
  EXPECT_NEAR(dsgd_loss::segmentation({0.0f, float(std::log(4.0))}, {1.0f, 0.0f}), expected, 1e-6);
}

TEST(DsgdLoss, GgpnCombinesRegressionAndAngleClassification) {
  std::vector<float> theta(50, 0.0f);
  theta[10] = float(std::log(49.0));  // p(10) = 49 / (49 + 49) = 0.5
  const double reg = std::sqrt(2.0) / 5.0, cls = -std::log(0.5);
  EXPECT_NEAR(dsgd_loss::ggpn({4, 3}, {3, 4}, theta, 10, 0.4), 0.6 * reg + 0.4 * cls, 1e-6);
  EXPECT_NEAR(dsgd_loss::ggpn({4, 3}, {3, 4}, theta, 10, 0.0), reg, 1e-6);
}

TEST(DsgdLoss, AngleBinsCoverHalfTurn) {
  const double pi = std::numbers::pi;
  EXPECT_EQ(dsgd_loss::angleBin(-pi / 2, 50), 0);
  EXPECT_EQ(dsgd_loss::angleBin(0.0, 50), 25);
  EXPECT_EQ(dsgd_loss::angleBin(pi / 2 - 1e-9, 50), 49);
  EXPECT_EQ(dsgd_loss::angleBin(pi / 2, 50), 0);  // modulo π
  EXPECT_EQ(dsgd_loss::angleBin(0.3 + pi, 50), dsgd_loss::angleBin(0.3, 50));
  EXPECT_EQ(dsgd_loss::angleBin(0.3 - 3 * pi, 50), dsgd_loss::angleBin(0.3, 50));
  for (int b = 0; b < 50; ++b) {
    EXPECT_EQ(dsgd_loss::angleBin(dsgd_loss::binAngle(b, 50), 50), b);
    EXPECT_NEAR(dsgd_loss::binAngle(b, 50), -pi / 2 + (b + 0.5) * pi / 50, 1e-12);  // 3.6° bins
  }
}

TEST(DsgdLoss, AngleDistributionIsCircularGaussianOverBins) {
  const double pi = std::numbers::pi;
  // Bin 25 (0 rad), σ = 2 bins: neighbours at ±1 bin carry exp(−1/8) of the peak, ±2 bins exp(−1/2).
  const auto p = dsgd_loss::angleDistribution(0.0, 50, 2.0);
  double sum = 0;
  for (float v : p) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-6);
  EXPECT_NEAR(p[24] / p[25], std::exp(-1.0 / 8), 1e-6);
  EXPECT_NEAR(p[27] / p[25], std::exp(-0.5), 1e-6);
  EXPECT_FLOAT_EQ(p[24], p[26]);
  // Bin 0 (just above −90°): its neighbour below is bin 49 (just below +90°, the same direction).
  const auto q = dsgd_loss::angleDistribution(-pi / 2 + 0.01, 50, 2.0);
  EXPECT_FLOAT_EQ(q[49], q[1]);
  EXPECT_NEAR(q[48] / q[0], std::exp(-0.5), 1e-6);
  EXPECT_LT(q[25], 1e-20);  // the perpendicular direction: 25 bins = 12.5 σ away
  // σ = 0: one-hot, and the soft cross-entropy is then the hard one.
  const auto h = dsgd_loss::angleDistribution(0.3, 50, 0.0);
  EXPECT_EQ(h[size_t(dsgd_loss::angleBin(0.3, 50))], 1.0f);
  std::vector<float> logits(50, 0.0f);
  logits[7] = 2.0f;
  EXPECT_NEAR(dsgd_loss::softClassification(logits, dsgd_loss::angleDistribution(dsgd_loss::binAngle(7, 50), 50, 0.0)),
              dsgd_loss::classification(logits, 7), 1e-6);
  EXPECT_THROW(dsgd_loss::angleDistribution(0.0, 1, 2.0), std::invalid_argument);
  EXPECT_THROW(dsgd_loss::angleDistribution(0.0, 50, -1.0), std::invalid_argument);
}

TEST(DsgdLoss, GraspConfidenceLabelsMarkTheRegionsWhoseGraspIsRight) {
  // One positive, 40 x 20 px at 30 degrees. A region's grasp is right when it is within 30 degrees of it and
  // overlaps it with Jaccard > 0.25; only regions over a grasp's box can be positive at all.
  const GraspRect positive{.x = 50, .y = 40, .width = 40, .height = 20, .angle = std::numbers::pi / 6};
  GraspRect same = positive, shifted = positive, turned = positive, small = positive;
  shifted.x += 6;                        // Jaccard 0.74
  turned.angle += std::numbers::pi / 4;  // 45 degrees off
  small.width = 8, small.height = 4;     // Jaccard 0.04
  const auto labels = dsgd_loss::graspConfidenceLabels({same, shifted, turned, small, same},
                                                       {true, true, true, true, false}, {positive});
  EXPECT_EQ(labels, (std::vector<int>{1, 1, 0, 0, 0}));
  EXPECT_EQ(dsgd_loss::graspConfidenceLabels({same}, {true}, {}), (std::vector<int>{0}));  // nothing to match
  EXPECT_THROW(dsgd_loss::graspConfidenceLabels({same}, {true, false}, {positive}), std::invalid_argument);
}

TEST(DsgdLoss, SoftClassificationIsCrossEntropyAgainstADistribution) {
  // Logits (0, ln 3): p = (1/4, 3/4); target (1/2, 1/2): −(ln ¼ + ln ¾)/2.
  EXPECT_NEAR(dsgd_loss::softClassification({0.0f, float(std::log(3.0))}, {0.5f, 0.5f}),
              -(std::log(0.25) + std::log(0.75)) / 2, 1e-6);
  // It is smallest when the prediction equals the target (Gibbs' inequality): then it is the target's entropy.
  EXPECT_NEAR(dsgd_loss::softClassification({float(std::log(0.25)), float(std::log(0.75))}, {0.25f, 0.75f}),
              -(0.25 * std::log(0.25) + 0.75 * std::log(0.75)), 1e-6);
  EXPECT_THROW(dsgd_loss::softClassification({0, 0}, {1}), std::invalid_argument);
}

}  // namespace
}  // namespace graspbench
