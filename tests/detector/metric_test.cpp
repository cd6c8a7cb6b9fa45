#include "graspbench/detector/metric.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace graspbench {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

GraspRect rect(double x, double y, double w, double h, double angle_deg) {
  GraspRect r;
  r.x = x;
  r.y = y;
  r.width = w;
  r.height = h;
  r.angle = angle_deg * kDeg;
  return r;
}

// Moves a rectangle by `d` pixels along its own closing direction.
GraspRect shifted(GraspRect r, double d) {
  r.x += d * std::cos(r.angle);
  r.y += d * std::sin(r.angle);
  return r;
}

TEST(Metric, IdenticalRectanglesHaveIouOne) {
  const auto a = rect(320, 240, 80, 30, 37);
  EXPECT_NEAR(jaccardExact(a, a), 1.0, 1e-5);
  EXPECT_NEAR(jaccardRasterised(a, a), 1.0, 1e-12);
  EXPECT_TRUE(graspCorrect(a, {a}));
  EXPECT_TRUE(graspCorrect(a, {a}, {.mode = IouMode::kRasterised}));
}

TEST(Metric, CrossedRectanglesMatchHandComputedIou) {
  // 100x20 and the same rotated by 90 degrees about the same centre: intersection 20x20 = 400,
  // union 2000 + 2000 - 400 = 3600.
  const auto a = rect(200, 150, 100, 20, 12), b = rect(200, 150, 100, 20, 102);
  EXPECT_NEAR(jaccardExact(a, b), 400.0 / 3600.0, 1e-4);
}

TEST(Metric, AngleThresholdIsThirtyDegrees) {
  // A square keeps a large overlap under rotation, so only the angle test decides.
  const auto gt = rect(300, 200, 40, 40, 10);
  const auto at29 = rect(300, 200, 40, 40, 39), at31 = rect(300, 200, 40, 40, 41);
  ASSERT_GT(jaccardExact(at31, gt), 0.6);
  EXPECT_TRUE(graspCorrect(at29, {gt}));
  EXPECT_FALSE(graspCorrect(at31, {gt}));
  EXPECT_FALSE(bestIou(at31, {gt}).has_value());
  EXPECT_TRUE(graspCorrect(at29, {gt}, {.mode = IouMode::kRasterised}));
  EXPECT_FALSE(graspCorrect(at31, {gt}, {.mode = IouMode::kRasterised}));
}

TEST(Metric, IouThresholdWithShiftedRectangles) {
  // Two w x h rectangles shifted by d along their width: IoU = (w - d) / (w + d); 0.25 at d = 0.6 w.
  const auto gt = rect(320, 240, 100, 30, 37);
  const auto near = shifted(gt, 59.0), far = shifted(gt, 61.0);
  EXPECT_NEAR(jaccardExact(near, gt), 41.0 / 159.0, 1e-4);
  EXPECT_NEAR(jaccardExact(far, gt), 39.0 / 161.0, 1e-4);
  EXPECT_TRUE(graspCorrect(near, {gt}));
  EXPECT_FALSE(graspCorrect(far, {gt}));
  // Perpendicular shift: IoU = (h - d) / (h + d) with h = 30, d = 10 -> 0.5.
  auto side = gt;
  side.x -= 10 * std::sin(gt.angle);
  side.y += 10 * std::cos(gt.angle);
  EXPECT_NEAR(jaccardExact(side, gt), 0.5, 1e-4);
}

TEST(Metric, ZeroAreaRectangleNeverMatchesExactly) {
  const auto gt = rect(100, 100, 60, 20, 0);
  const auto flat = rect(100, 100, 60, 0, 0);
  EXPECT_DOUBLE_EQ(jaccardExact(flat, gt), 0.0);
  EXPECT_DOUBLE_EQ(jaccardExact(flat, flat), 0.0);
  EXPECT_FALSE(graspCorrect(flat, {gt}));
  // Under the skimage rule a horizontal segment crosses no ray, so only its two end vertices are
  // covered: 2 of the 61 x 21 pixels of the ground truth.
  EXPECT_NEAR(jaccardRasterised(flat, gt), 2.0 / 1281.0, 1e-12);
}

TEST(Metric, AnglesWrapAtPi) {
  EXPECT_NEAR(angleDifference(2 * kDeg, 178 * kDeg), 4 * kDeg, 1e-12);
  EXPECT_NEAR(angleDifference(-89 * kDeg, 89 * kDeg), 2 * kDeg, 1e-12);
  EXPECT_NEAR(angleDifference(0, 360 * kDeg), 0.0, 1e-12);
  EXPECT_NEAR(normalizeAngle(-10 * kDeg), 170 * kDeg, 1e-12);
  const auto gt = rect(300, 200, 100, 30, 178);
  EXPECT_TRUE(graspCorrect(rect(300, 200, 100, 30, 2), {gt}));
  EXPECT_TRUE(graspCorrect(rect(300, 200, 100, 30, -178 + 360), {gt}));
  EXPECT_TRUE(graspCorrect(rect(300, 200, 100, 30, 2), {gt}, {.mode = IouMode::kRasterised}));
}

TEST(Metric, ExactAndRasterisedAgreeOnLargeRectangles) {
  const GraspRect pairs[][2] = {
      {rect(320, 240, 200, 80, 20), rect(330, 255, 200, 80, 35)},
      {rect(300, 200, 150, 60, 0), shifted(rect(300, 200, 150, 60, 0), 50)},
      {rect(250, 260, 120, 120, 45), rect(270, 250, 140, 100, 60)},
      {rect(400, 300, 180, 50, -70), rect(395, 310, 160, 60, -80)},
  };
  for (const auto& p : pairs) {
    const double exact = jaccardExact(p[0], p[1]), raster = jaccardRasterised(p[0], p[1]);
    EXPECT_GT(exact, 0.2);
    EXPECT_NEAR(raster, exact, 0.03 * exact) << "exact " << exact << " rasterised " << raster;
  }
}

TEST(Metric, RasterisationCountsBoundaryPixels) {
  // An axis-aligned 10 x 4 rectangle with integer corners covers an 11 x 5 block of pixel centres.
  const auto r = rect(20, 30, 10, 4, 0);
  EXPECT_EQ(rasterisePixels(r).size(), 55u);
  // Pixels left of column 0 are dropped, as skimage does without a shape.
  EXPECT_EQ(rasterisePixels(rect(0, 30, 10, 4, 0)).size(), 30u);
}

TEST(Metric, ImageIsJudgedByItsTopPrediction) {
  const auto gt = rect(300, 200, 80, 30, 0);
  auto good = gt, bad = rect(100, 100, 80, 30, 90);
  good.confidence = 0.4;
  bad.confidence = 0.9;
  EXPECT_FALSE(imageCorrect({good, bad}, {gt}));
  bad.confidence = 0.1;
  EXPECT_TRUE(imageCorrect({good, bad}, {gt}));
  EXPECT_FALSE(imageCorrect({}, {gt}));
}

TEST(Metric, CornellCornerOrderRoundTrips) {
  const auto r = rect(123.5, 77.25, 64, 22, 33);
  const auto c = r.cornellCorners();
  EXPECT_NEAR(std::hypot(c[1][0] - c[0][0], c[1][1] - c[0][1]), 64.0, 1e-9);  // opening first
  EXPECT_NEAR(std::hypot(c[2][0] - c[1][0], c[2][1] - c[1][1]), 22.0, 1e-9);
  const auto back = GraspRect::fromCornellCorners(c);
  EXPECT_NEAR(back.x, r.x, 1e-9);
  EXPECT_NEAR(back.y, r.y, 1e-9);
  EXPECT_NEAR(back.width, r.width, 1e-9);
  EXPECT_NEAR(back.height, r.height, 1e-9);
  EXPECT_NEAR(angleDifference(back.angle, r.angle), 0.0, 1e-9);
}

}  // namespace
}  // namespace graspbench
