#include "graspbench/detector/depth_fill.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace graspbench;

namespace {

int missing(const cv::Mat& d) {
  int n = 0;
  for (int v = 0; v < d.rows; ++v)
    for (int u = 0; u < d.cols; ++u)
      if (!(std::isfinite(d.at<float>(v, u)) && d.at<float>(v, u) > 0)) ++n;
  return n;
}

}  // namespace

// Holes in a tilted plane (as shadows and edge dropouts leave them) are filled with the plane's own depth, to
// within a millimetre, and the valid pixels keep their exact values.
TEST(DepthFill, FillsHolesInAPlaneWithThePlanesDepth) {
  cv::Mat plane(120, 160, CV_32FC1);
  for (int v = 0; v < plane.rows; ++v)
    for (int u = 0; u < plane.cols; ++u) plane.at<float>(v, u) = 0.70f + 0.0002f * u + 0.0001f * v;
  cv::Mat holey = plane.clone();
  holey(cv::Rect(40, 30, 4, 50)).setTo(0.0f);                                     // a shadow band
  holey(cv::Rect(100, 60, 3, 3)).setTo(std::numeric_limits<float>::quiet_NaN());  // NaNs count as missing
  holey(cv::Rect(0, 0, 2, 120)).setTo(0.0f);                                      // a hole along the border
  holey.at<float>(90, 120) = -1.0f;
  const cv::Mat filled = inpaintMissingDepth(holey);
  EXPECT_EQ(missing(filled), 0);
  EXPECT_LT(cv::norm(filled, plane, cv::NORM_INF), 0.001);
  const cv::Mat valid = holey > 0.0f;
  cv::Mat diff;
  cv::absdiff(filled, holey, diff);
  double worst_valid = 0;
  cv::minMaxLoc(diff, nullptr, &worst_valid, nullptr, nullptr, valid);
  EXPECT_EQ(worst_valid, 0.0);
}

// A hole band at a box edge is filled with depths between the box top and the table (to within 0.5 mm).
TEST(DepthFill, FillsAnEdgeBandBetweenTheTwoSurfaces) {
  cv::Mat d(100, 100, CV_32FC1, cv::Scalar(0.70f));
  d(cv::Rect(50, 0, 50, 100)).setTo(0.65f);
  d(cv::Rect(46, 0, 4, 100)).setTo(0.0f);
  const cv::Mat filled = inpaintMissingDepth(d);
  EXPECT_EQ(missing(filled), 0);
  double lo = 0, hi = 0;
  cv::minMaxLoc(filled, &lo, &hi);
  EXPECT_GE(lo, 0.65 - 0.0005);
  EXPECT_LE(hi, 0.70 + 0.0005);
}

TEST(DepthFill, LeavesDenseAndEmptyMapsAloneAndRejectsOtherTypes) {
  cv::Mat dense(10, 10, CV_32FC1, cv::Scalar(1.0f));
  EXPECT_EQ(cv::norm(inpaintMissingDepth(dense), dense, cv::NORM_INF), 0.0);
  cv::Mat empty(10, 10, CV_32FC1, cv::Scalar(0.0f));
  EXPECT_EQ(cv::countNonZero(inpaintMissingDepth(empty)), 0);
  try {
    inpaintMissingDepth(cv::Mat(4, 4, CV_16UC1, cv::Scalar(0)));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected a non-empty CV_32FC1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(inpaintMissingDepth(dense, {0.0}), std::invalid_argument);
}
