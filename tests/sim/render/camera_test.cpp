#include "graspbench/render/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>

using graspbench::sim::PinholeCamera;

namespace {

PinholeCamera obliqueCamera() {
  PinholeCamera c;
  c.fx = 600.0;
  c.fy = 590.0;
  c.cx = 322.25;
  c.cy = 236.75;
  c.world_from_camera = PinholeCamera::lookAt({0.6, -0.4, 0.9}, {0.05, 0.02, 0.0}, {0, 0, 1});
  return c;
}

std::string messageOf(const PinholeCamera& c) {
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PinholeCamera, DeprojectProjectRoundTrip) {
  const PinholeCamera c = obliqueCamera();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.5, c.width - 0.5), v(-0.5, c.height - 0.5), z(0.1, 4.0);
  for (int i = 0; i < 1000; ++i) {
    const double pu = u(rng), pv = v(rng), pz = z(rng);
    const Eigen::Vector3d p = c.deproject(pu, pv, pz);
    const auto back = c.project(p);
    ASSERT_TRUE(back.has_value());
    EXPECT_NEAR(back->x(), pu, 1e-9);
    EXPECT_NEAR(back->y(), pv, 1e-9);
    // Depth is the distance along the optical axis.
    const Eigen::Vector3d axis = c.world_from_camera.linear().col(2);
    EXPECT_NEAR((p - c.world_from_camera.translation()).dot(axis), pz, 1e-9);
  }
}

TEST(PinholeCamera, PrincipalPointAndPointsBehind) {
  const PinholeCamera c = obliqueCamera();
  const Eigen::Vector3d centre = c.deproject(c.cx, c.cy, 2.0);
  const Eigen::Vector3d expected = c.world_from_camera.translation() + 2.0 * c.world_from_camera.linear().col(2);
  EXPECT_LT((centre - expected).norm(), 1e-12);
  const Eigen::Vector3d behind = c.world_from_camera * Eigen::Vector3d(0.1, 0.1, -1.0);
  EXPECT_FALSE(c.project(behind).has_value());
}

TEST(PinholeCamera, LookAtAxes) {
  // Looking straight down from 1 m with +x as the image's up direction.
  const Eigen::Isometry3d pose = PinholeCamera::lookAt({0, 0, 1}, {0, 0, 0}, {1, 0, 0});
  EXPECT_LT((pose.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);  // z forward = down
  EXPECT_LT((pose.linear().col(1) - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);  // y down the image = -up
  EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-12);
  // A point displaced along +up appears above the principal point (smaller v).
  PinholeCamera c;
  c.world_from_camera = pose;
  const auto p = c.project({0.1, 0, 0});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), c.cx, 1e-9);
  EXPECT_NEAR(p->y(), c.cy - c.fy * 0.1, 1e-9);
  EXPECT_THROW(PinholeCamera::lookAt({0, 0, 1}, {0, 0, 1}, {0, 0, 1}), std::invalid_argument);
  EXPECT_THROW(PinholeCamera::lookAt({0, 0, 1}, {0, 0, 0}, {0, 0, 2}), std::invalid_argument);
}

TEST(PinholeCamera, GlProjectionMatchesIntrinsics) {
  const PinholeCamera c = obliqueCamera();
  const Eigen::Matrix4d p = c.glProjection().cast<double>();
  for (const Eigen::Vector3d& cam : {Eigen::Vector3d(0.1, -0.2, 0.7), Eigen::Vector3d(-0.3, 0.25, 1.9)}) {
    const Eigen::Vector4d clip = p * cam.homogeneous();
    EXPECT_NEAR(clip.w(), cam.z(), 1e-6);
    const double u = c.fx * cam.x() / cam.z() + c.cx, v = c.fy * cam.y() / cam.z() + c.cy;
    // Window coordinates: x_w = (x_ndc + 1) W / 2 is u + 0.5, likewise y_w = v + 0.5 (rows top-down).
    EXPECT_NEAR((clip.x() / clip.w() + 1.0) * c.width / 2.0, u + 0.5, 1e-4);
    EXPECT_NEAR((clip.y() / clip.w() + 1.0) * c.height / 2.0, v + 0.5, 1e-4);
    const double d = (clip.z() / clip.w() + 1.0) / 2.0;
    EXPECT_NEAR(c.depthFromWindow(d), cam.z(), 1e-5);
  }
  EXPECT_NEAR((p * Eigen::Vector4d(0, 0, c.near_m, 1)).z() / c.near_m, -1.0, 1e-6);
  EXPECT_NEAR((p * Eigen::Vector4d(0, 0, c.far_m, 1)).z() / c.far_m, 1.0, 1e-6);
  EXPECT_EQ(c.depthFromWindow(1.0), 0.0);
}

TEST(PinholeCamera, RejectsBadSettingsWithValues) {
  PinholeCamera ok;
  EXPECT_NO_THROW(ok.validate());
  struct Case {
    std::function<void(PinholeCamera&)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](PinholeCamera& c) { c.fx = 0; }, "fx: expected finite and > 0, got 0"},
      {[](PinholeCamera& c) { c.fy = -570.3; }, "fy: expected finite and > 0, got -570.3"},
      {[](PinholeCamera& c) { c.cx = 700; }, "cx: expected within the image [-0.5, 640 - 0.5], got 700"},
      {[](PinholeCamera& c) { c.cy = -3; }, "cy: expected within the image [-0.5, 480 - 0.5], got -3"},
      {[](PinholeCamera& c) { c.width = 0; }, "width: expected > 0, got 0"},
      {[](PinholeCamera& c) { c.height = -2; }, "height: expected > 0, got -2"},
      {[](PinholeCamera& c) {
         c.near_m = 2.0;
         c.far_m = 2.0;
       },
       "far_m: expected finite and > near_m (2), got 2"},
      {[](PinholeCamera& c) { c.near_m = 0; }, "near_m: expected finite and > 0, got 0"},
      {[](PinholeCamera& c) { c.world_from_camera.matrix()(0, 0) = 2.0; }, "world_from_camera: expected a rotation"},
  };
  for (const Case& k : cases) {
    PinholeCamera c;
    k.edit(c);
    const std::string message = messageOf(c);
    EXPECT_NE(message.find(k.expected), std::string::npos) << "message: '" << message << "'";
    EXPECT_EQ(message.rfind("camera: ", 0), 0u) << message;
  }
}
