#include "graspbench/render/camera.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace graspbench::sim {
namespace {

// Shortest text that reads back as the same double ("570.3", not "570.29999999999995").
std::string shortest(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

[[noreturn]] void fail(const std::string& field, const std::string& expected, double got) {
  throw std::invalid_argument("camera: " + field + ": expected " + expected + ", got " + shortest(got));
}

}  // namespace

void PinholeCamera::validate() const {
  if (width <= 0) fail("width", "> 0", width);
  if (height <= 0) fail("height", "> 0", height);
  if (!std::isfinite(fx) || fx <= 0) fail("fx", "finite and > 0", fx);
  if (!std::isfinite(fy) || fy <= 0) fail("fy", "finite and > 0", fy);
  if (!std::isfinite(cx) || cx < -0.5 || cx > width - 0.5)
    fail("cx", "within the image [-0.5, " + std::to_string(width) + " - 0.5]", cx);
  if (!std::isfinite(cy) || cy < -0.5 || cy > height - 0.5)
    fail("cy", "within the image [-0.5, " + std::to_string(height) + " - 0.5]", cy);
  if (!std::isfinite(near_m) || near_m <= 0) fail("near_m", "finite and > 0", near_m);
  if (!std::isfinite(far_m) || far_m <= near_m) fail("far_m", "finite and > near_m (" + shortest(near_m) + ")", far_m);
  const Eigen::Matrix4d& m = world_from_camera.matrix();
  if (!m.allFinite()) fail("world_from_camera", "finite entries", std::nan(""));
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double ortho_error = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  if (ortho_error > 1e-6) fail("world_from_camera", "a rotation (|R^T R - I| <= 1e-6)", ortho_error);
  if (r.determinant() < 0) fail("world_from_camera", "a proper rotation (det R = +1)", r.determinant());
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-12)
    fail("world_from_camera", "last row (0, 0, 0, 1)", m.row(3).norm());
}

Eigen::Isometry3d PinholeCamera::lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                        const Eigen::Vector3d& up_hint) {
  const Eigen::Vector3d forward = target - eye;
  if (forward.norm() < 1e-12) {
    std::ostringstream s;
    s << "camera lookAt: eye and target coincide at (" << eye.transpose() << ")";
    throw std::invalid_argument(s.str());
  }
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x_raw = z.cross(up_hint);  // right = forward × up for a y-down camera
  if (up_hint.norm() < 1e-12 || x_raw.norm() < 1e-9 * up_hint.norm()) {
    std::ostringstream s;
    s << "camera lookAt: up_hint (" << up_hint.transpose() << ") is zero or parallel to the view direction ("
      << z.transpose() << ")";
    throw std::invalid_argument(s.str());
  }
  const Eigen::Vector3d x = x_raw.normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& p_world) const {
  const Eigen::Vector3d p = world_from_camera.inverse(Eigen::Isometry) * p_world;
  if (!(p.z() > 0)) return std::nullopt;
  return Eigen::Vector2d(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy);
}

Eigen::Vector3d PinholeCamera::deprojectCamera(double u, double v, double depth_m) const {
  return {(u - cx) / fx * depth_m, (v - cy) / fy * depth_m, depth_m};
}

Eigen::Vector3d PinholeCamera::deproject(double u, double v, double depth_m) const {
  return world_from_camera * deprojectCamera(u, v, depth_m);
}

Eigen::Matrix4f PinholeCamera::glProjection() const {
  const double w = width, h = height, n = near_m, f = far_m;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  // x_ndc = 2 (u + 0.5) / W - 1 with u = fx X/Z + cx, and likewise for y with v (rows kept top-down).
  p(0, 0) = 2.0 * fx / w;
  p(0, 2) = (2.0 * cx + 1.0 - w) / w;
  p(1, 1) = 2.0 * fy / h;
  p(1, 2) = (2.0 * cy + 1.0 - h) / h;
  // z_ndc = A + B / Z: -1 at Z = n, +1 at Z = f.
  p(2, 2) = (f + n) / (f - n);
  p(2, 3) = -2.0 * f * n / (f - n);
  p(3, 2) = 1.0;
  return p.cast<float>();
}

double PinholeCamera::depthFromWindow(double d) const {
  if (!(d < 1.0)) return 0.0;
  // Inverse of d = (z_ndc + 1) / 2 with z_ndc = A + B / Z.
  return near_m * far_m / (far_m - d * (far_m - near_m));
}

}  // namespace graspbench::sim
