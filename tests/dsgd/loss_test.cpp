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
  EXPECT_EQ(dsgd_loss::angleBin(pi / 2, 50), 0);        // modulo π
  EXPECT_EQ(dsgd_loss::angleBin(0.3 + pi, 50), dsgd_loss::angleBin(0.3, 50));
  EXPECT_EQ(dsgd_loss::angleBin(0.3 - 3 * pi, 50), dsgd_loss::angleBin(0.3, 50));
  for (int b = 0; b < 50; ++b) {
    EXPECT_EQ(dsgd_loss::angleBin(dsgd_loss::binAngle(b, 50), 50), b);
    EXPECT_NEAR(dsgd_loss::binAngle(b, 50), -pi / 2 + (b + 0.5) * pi / 50, 1e-12);  // 3.6° bins
  }
}

}  // namespace
}  // namespace graspbench
