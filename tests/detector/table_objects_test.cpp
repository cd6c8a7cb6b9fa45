// Heights above the support plane, object masks and a grasp's place along its object, on synthetic depth.
#include "graspbench/detector/table_objects.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace graspbench {
namespace {

constexpr double kTable = 0.8;  // m from the camera, which looks straight down

RgbdImage tableImage() {
  RgbdImage img;
  img.intrinsics = {640, 480, 570.0, 570.0, 319.5, 239.5};
  img.depth = cv::Mat(480, 640, CV_32F, cv::Scalar(kTable));
  img.rgb = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  return img;
}

// A flat-topped object `top` metres high whose outline is the rectangle (centre, length × width, angle).
void addBar(RgbdImage& img, cv::Point2f centre, float length, float width, float angle_deg, double top) {
  cv::Point2f p[4];
  cv::RotatedRect(centre, {length, width}, angle_deg).points(p);
  std::vector<cv::Point> poly;
  for (const auto& q : p) poly.emplace_back(int(std::lround(q.x)), int(std::lround(q.y)));
  cv::fillConvexPoly(img.depth, poly, cv::Scalar(kTable - top));
}

TEST(TableObjects, HeightFromTableDepthIsTableMinusDepth) {
  RgbdImage img = tableImage();
  addBar(img, {320, 240}, 100, 30, 0, 0.05);
  img.depth.at<float>(10, 10) = 0;  // a dropout
  img.table_depth = kTable;
  const cv::Mat h = heightAboveSupport(img);
  EXPECT_NEAR(h.at<float>(240, 320), 0.05, 1e-6);
  EXPECT_NEAR(h.at<float>(100, 100), 0.0, 1e-6);
  EXPECT_TRUE(std::isnan(h.at<float>(10, 10)));
}

TEST(TableObjects, RansacFindsATiltedTable) {
  // A camera tilted by atan(0.07) ≈ 4° about its x axis sees the table plane at depth z(v) = z₀ / (1 − 0.07 y/z);
  // a 40 mm block stands on it.
  RgbdImage img = tableImage();
  for (int v = 0; v < img.depth.rows; ++v) img.depth.row(v).setTo(kTable / (1 - 0.07 * (v - 239.5) / 570.0));
  cv::Mat block = img.depth(cv::Rect(300, 220, 40, 40));
  block -= 0.04;
  const cv::Mat h = heightAboveSupport(img);
  EXPECT_NEAR(h.at<float>(20, 20), 0.0, 5e-4);
  EXPECT_NEAR(h.at<float>(460, 600), 0.0, 5e-4);
  // Heights are along the plane's normal: 40 mm of depth · cos 4°.
  EXPECT_NEAR(h.at<float>(240, 320), 0.04, 1e-3);
}

TEST(TableObjects, MaskDropsSpeckleAndKeepsObjectsWithTheirDropouts) {
  RgbdImage img = tableImage();
  img.table_depth = kTable;
  addBar(img, {200, 200}, 60, 60, 0, 0.03);
  img.depth.at<float>(200, 200) = 0;                     // a dropout inside the object
  img.depth.at<float>(400, 500) = float(kTable - 0.03);  // one noisy pixel on the table
  img.depth.at<float>(50, 50) = 0;                       // a dropout on the table
  const cv::Mat m = objectMask(heightAboveSupport(img), 0.005);
  EXPECT_EQ(m.at<uchar>(200, 200), 255);
  EXPECT_EQ(m.at<uchar>(185, 215), 255);
  EXPECT_EQ(m.at<uchar>(400, 500), 0);
  EXPECT_EQ(m.at<uchar>(50, 50), 0);
  EXPECT_EQ(m.at<uchar>(300, 300), 0);
}

TEST(TableObjects, PlacementAlongABarMeasuresTheOffsetFromItsMiddle) {
  // A 200 × 20 px bar at 30°: elongation = the ratio of its sides (uniform spreads scale with length), here
  // about 200 / 21, since the filled outline adds about a pixel across.
  RgbdImage img = tableImage();
  img.table_depth = kTable;
  const double a = 30 * std::numbers::pi / 180;
  addBar(img, {320, 240}, 200, 20, 30, 0.03);
  const ObjectRegions regions(objectMask(heightAboveSupport(img), 0.005));
  ASSERT_EQ(regions.count(), 1);
  const GraspPlacement middle = regions.placement(320, 240, 15);
  EXPECT_TRUE(middle.on_object);
  EXPECT_NEAR(middle.elongation, 200.0 / 21.0, 0.4);
  EXPECT_NEAR(middle.end_offset, 0.0, 0.02);
  // 80 px along the axis from the middle, of a reach of about 100 px, on either side.
  for (double sign : {1.0, -1.0}) {
    const GraspPlacement p = regions.placement(320 + sign * 80 * std::cos(a), 240 + sign * 80 * std::sin(a), 15);
    EXPECT_TRUE(p.on_object);
    EXPECT_NEAR(p.end_offset, 0.8, 0.03);
  }
  // Across the bar, the offset along the axis does not change.
  const GraspPlacement across = regions.placement(320 - 8 * std::sin(a), 240 + 8 * std::cos(a), 15);
  EXPECT_NEAR(across.end_offset, 0.0, 0.02);
  // Beside the bar within the search radius the bar is still found; beyond it there is nothing.
  EXPECT_TRUE(regions.placement(320 - 20 * std::sin(a), 240 + 20 * std::cos(a), 15).on_object);
  EXPECT_FALSE(regions.placement(320 - 40 * std::sin(a), 240 + 40 * std::cos(a), 15).on_object);
  EXPECT_FALSE(regions.placement(std::nan(""), 240, 15).on_object);
  EXPECT_FALSE(regions.placement(1e300, 240, 15).on_object);
}

TEST(TableObjects, ASquareIsNotElongatedAndTwoObjectsAreTwoRegions) {
  RgbdImage img = tableImage();
  img.table_depth = kTable;
  addBar(img, {150, 150}, 60, 60, 20, 0.04);
  addBar(img, {450, 300}, 120, 30, 0, 0.04);
  const ObjectRegions regions(objectMask(heightAboveSupport(img), 0.005));
  EXPECT_EQ(regions.count(), 2);
  EXPECT_NEAR(regions.placement(150, 150, 15).elongation, 1.0, 0.05);
  EXPECT_NEAR(regions.placement(450, 300, 15).elongation, 4.0, 0.2);
  // The second object's placement is its own: 45 px from its middle of a 60 px reach.
  EXPECT_NEAR(regions.placement(495, 300, 15).end_offset, 0.75, 0.03);
}

TEST(TableObjects, BadInputThrowsNamingIt) {
  RgbdImage img = tableImage();
  img.depth.convertTo(img.depth, CV_64F);
  try {
    heightAboveSupport(img, {}, "caller");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("caller: RgbdImage::depth must be CV_32FC1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ObjectRegions(cv::Mat(10, 10, CV_16U, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(objectMask(cv::Mat(10, 10, CV_8U, cv::Scalar(0)), 0.005), std::invalid_argument);
}

}  // namespace
}  // namespace graspbench
