#include "graspbench/render/sensor_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

using namespace graspbench::sim;

namespace {

Frame planeFrame(float z) {
  Frame f;
  f.depth = cv::Mat(f.camera.height, f.camera.width, CV_32FC1, cv::Scalar(z));
  return f;
}

// Left half at z_near, right half (from column 320) at z_far.
Frame stepFrame(float z_near, float z_far) {
  Frame f = planeFrame(z_near);
  f.depth(cv::Rect(320, 0, 320, 480)).setTo(z_far);
  return f;
}

DepthNoiseOptions only(bool axial, bool lateral, bool quantise, bool holes, bool shadows = false) {
  DepthNoiseOptions o;
  o.enabled = true;
  o.projector_shadows = shadows;
  if (!axial) o.axial_base_m = o.axial_quadratic_per_m = 0.0;
  if (!lateral) o.lateral_sigma_px = 0.0;
  if (!quantise) o.disparity_step_px.reset();
  if (!holes) o.discontinuity_relative_jump.reset();
  o.min_range_m.reset();
  o.max_range_m.reset();
  return o;
}

}  // namespace

TEST(DepthNoise, DisabledLeavesFrameAndGeneratorUntouched) {
  Frame f = planeFrame(1.0f);
  const cv::Mat before = f.depth.clone();
  std::mt19937_64 rng(3), copy(3);
  applyDepthNoise(f, DepthNoiseOptions{}, rng);
  EXPECT_EQ(cv::norm(f.depth, before, cv::NORM_INF), 0.0);
  EXPECT_EQ(rng, copy);
}

TEST(DepthNoise, AxialSigmaFollowsTheQuadraticModel) {
  const DepthNoiseOptions o = only(true, false, false, false);
  EXPECT_NEAR(axialDepthSigma(o, 0.4), 0.0012, 1e-12);
  EXPECT_NEAR(axialDepthSigma(o, 2.0), 0.0012 + 0.0019 * 1.6 * 1.6, 1e-12);
  std::mt19937_64 rng(42);
  for (float z : {0.7f, 1.35f, 2.0f}) {
    Frame f = planeFrame(z);
    applyDepthNoise(f, o, rng);
    cv::Scalar mean, stddev;
    cv::meanStdDev(f.depth, mean, stddev);
    const double sigma = axialDepthSigma(o, z), n = static_cast<double>(f.depth.total());
    EXPECT_NEAR(mean[0], z, 4.0 * sigma / std::sqrt(n)) << z;
    EXPECT_NEAR(stddev[0], sigma, 0.02 * sigma) << z;  // the estimate's own spread is ~0.13 %
  }
}

TEST(DepthNoise, DisparityQuantisationGivesLevelsSpacedAsZSquared) {
  DepthNoiseOptions o = only(false, false, true, false);
  Frame f = planeFrame(1.0f);
  // A ramp from 0.9 m to 1.1 m across the columns.
  for (int v = 0; v < f.depth.rows; ++v)
    for (int u = 0; u < f.depth.cols; ++u) f.depth.at<float>(v, u) = 0.9f + 0.2f * u / (f.depth.cols - 1.f);
  std::mt19937_64 rng(1);
  applyDepthNoise(f, o, rng);
  const double fx_b = f.camera.fx * o.baseline_m, step = *o.disparity_step_px;
  std::set<float> levels;
  for (int u = 0; u < f.depth.cols; ++u) {
    const double z = f.depth.at<float>(0, u);
    const double disparity_steps = fx_b / z / step;
    EXPECT_NEAR(disparity_steps, std::round(disparity_steps), 1e-4) << "column " << u;
    EXPECT_NEAR(z, 0.9 + 0.2 * u / (f.depth.cols - 1.0), 0.5 * z * z * step / fx_b + 1e-6);
    levels.insert(static_cast<float>(z));
  }
  // Level spacing at 1 m is z²·step / (fx·baseline) ≈ 2.9 mm: about 0.2 m / 2.9 mm levels on the ramp.
  const double spacing = step / fx_b;
  EXPECT_NEAR(static_cast<double>(levels.size()), 0.2 / spacing, 3.0);
}

TEST(DepthNoise, LateralJitterMovesEdgesByTheGaussianTail) {
  const DepthNoiseOptions o = only(false, true, false, false);
  Frame f = stepFrame(1.0f, 2.0f);
  std::mt19937_64 rng(11);
  applyDepthNoise(f, o, rng);
  int flipped_left = 0, flipped_right = 0, flipped_far = 0;
  for (int v = 0; v < 480; ++v) {
    flipped_left += f.depth.at<float>(v, 319) != 1.0f;
    flipped_right += f.depth.at<float>(v, 320) != 2.0f;
    flipped_far += (f.depth.at<float>(v, 100) != 1.0f) + (f.depth.at<float>(v, 500) != 2.0f);
  }
  // A pixel next to the edge takes the other side's value when its offset rounds to >= 1 towards it:
  // P(N(0, 0.8) > 0.5) = 0.266; 480 samples give a standard error of 0.02.
  EXPECT_NEAR(flipped_left / 480.0, 0.266, 0.06);
  EXPECT_NEAR(flipped_right / 480.0, 0.266, 0.06);
  EXPECT_EQ(flipped_far, 0);  // 220 px from the edge nothing can move that far
}

TEST(DepthNoise, HolesAlongDiscontinuitiesOnly) {
  DepthNoiseOptions o = only(false, false, false, true);
  Frame f = stepFrame(1.0f, 1.5f);
  f.depth(cv::Rect(0, 0, 40, 480)).setTo(1.01f);  // a 1 % step stays below the 2 % threshold
  std::mt19937_64 rng(5);
  applyDepthNoise(f, o, rng);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const bool near_edge = u >= 318 && u <= 321;  // the two edge columns, dilated by one pixel
      EXPECT_EQ(f.depth.at<float>(v, u) == 0.f, near_edge) << u << "," << v;
    }
  }
  o.discontinuity_drop_probability = 0.5;
  Frame g = stepFrame(1.0f, 1.5f);
  applyDepthNoise(g, o, rng);
  const double dropped = 480.0 * 640 - cv::countNonZero(g.depth);
  EXPECT_NEAR(dropped / (480.0 * 4), 0.5, 0.05);
}

TEST(DepthNoise, RangeLimitsAndMissingPixelsStayMissing) {
  DepthNoiseOptions o = only(true, true, true, true, true);
  o.min_range_m = 0.4;
  o.max_range_m = 4.5;
  std::mt19937_64 rng(9);
  Frame close = planeFrame(0.3f);
  applyDepthNoise(close, o, rng);
  EXPECT_EQ(cv::countNonZero(close.depth), 0);
  Frame far = planeFrame(4.8f);
  applyDepthNoise(far, o, rng);
  EXPECT_EQ(cv::countNonZero(far.depth), 0);
  Frame empty = planeFrame(0.f);
  applyDepthNoise(empty, o, rng);
  EXPECT_EQ(cv::countNonZero(empty.depth), 0);
}

TEST(DepthNoise, SameSeedSameFrameDifferentSeedDifferentFrame) {
  DepthNoiseOptions o;
  o.enabled = true;
  Frame a = stepFrame(0.8f, 1.2f), b = stepFrame(0.8f, 1.2f), c = stepFrame(0.8f, 1.2f);
  std::mt19937_64 ra(123), rb(123), rc(124);
  applyDepthNoise(a, o, ra);
  applyDepthNoise(b, o, rb);
  applyDepthNoise(c, o, rc);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.depth, c.depth, cv::NORM_INF), 0.0);
}

TEST(DepthNoise, RejectsBadOptionsWithValues) {
  DepthNoiseOptions o;
  o.enabled = true;
  o.lateral_sigma_px = -1;
  Frame f = planeFrame(1.f);
  std::mt19937_64 rng(1);
  try {
    applyDepthNoise(f, o, rng);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "depth noise: lateral_sigma_px: expected >= 0, got -1");
  }
  o = {};
  o.discontinuity_drop_probability = 1.5;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.min_range_m = 2.0;
  o.max_range_m = 1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.disparity_step_px = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.projector_side = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

namespace {

// A table at z_far with a 40-column strip (u in [300, 340)) of a box top at z_near in front of it.
Frame stripFrame(float z_near, float z_far) {
  Frame f = planeFrame(z_far);
  f.depth(cv::Rect(300, 0, 40, 480)).setTo(z_near);
  return f;
}

std::vector<int> missingColumns(const cv::Mat& depth, int row) {
  std::vector<int> out;
  for (int u = 0; u < depth.cols; ++u)
    if (depth.at<float>(row, u) == 0.f) out.push_back(u);
  return out;
}

}  // namespace

// The projector, 7.5 cm along +u, cannot light the table just left of the box: the shadow there is
// fx·b·(1/z_near − 1/z_far) wide (4.70 px for a 5 cm box seen from 0.7 m), less the half-column tolerance, and
// nothing on the side that faces the projector or on the box itself is lost.
TEST(DepthNoise, ProjectorShadowFallsOnTheFarSideOfANearerEdge) {
  const DepthNoiseOptions o = only(false, false, false, false, true);
  Frame f = stripFrame(0.65f, 0.70f);
  std::mt19937_64 rng(1);
  applyDepthNoise(f, o, rng);
  const double width = f.camera.fx * o.baseline_m * (1 / 0.65 - 1 / 0.70);
  EXPECT_NEAR(width, 4.70, 0.01);
  for (int row : {0, 240, 479}) EXPECT_EQ(missingColumns(f.depth, row), (std::vector<int>{296, 297, 298, 299})) << row;
  EXPECT_EQ(cv::countNonZero(f.depth == 0.f), 4 * 480);

  DepthNoiseOptions other_side = o;
  other_side.projector_side = -1;
  Frame g = stripFrame(0.65f, 0.70f);
  applyDepthNoise(g, other_side, rng);
  EXPECT_EQ(missingColumns(g.depth, 100), (std::vector<int>{340, 341, 342, 343}));
}

// The shadow grows with the height of the occluder (and the baseline): 20 cm above the table it is 24 px.
TEST(DepthNoise, ProjectorShadowWidthFollowsTheBaselineGeometry) {
  for (float z_near : {0.68f, 0.6f, 0.5f}) {
    const DepthNoiseOptions o = only(false, false, false, false, true);
    Frame f = stripFrame(z_near, 0.70f);
    std::mt19937_64 rng(1);
    applyDepthNoise(f, o, rng);
    const double width = f.camera.fx * o.baseline_m * (1 / double(z_near) - 1 / 0.70);
    const double missing = static_cast<double>(missingColumns(f.depth, 10).size());
    EXPECT_NEAR(missing, width - 0.5, 1.0) << z_near;
  }
  // No shadows without a nearer edge: a tilted plane (depth rising steadily along +u) keeps every pixel.
  Frame ramp = planeFrame(0.7f);
  for (int u = 0; u < ramp.depth.cols; ++u) ramp.depth.col(u).setTo(0.6f + 0.0005f * u);
  std::mt19937_64 rng(1);
  applyDepthNoise(ramp, only(false, false, false, false, true), rng);
  EXPECT_EQ(cv::countNonZero(ramp.depth == 0.f), 0);
}
