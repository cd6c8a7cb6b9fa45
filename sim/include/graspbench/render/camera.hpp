#pragma once
/// \file camera.hpp
/// The pinhole camera model shared by rendering, frame files and grasp deprojection.
///
/// Conventions (used everywhere in graspbench):
///  - Pixels follow OpenCV: pixel (u, v) has its centre at integer coordinates, u grows to the right,
///    v grows downwards, the image spans [-0.5, width - 0.5] × [-0.5, height - 0.5].
///  - The camera frame has x to the right, y down and z forward (along the optical axis).
///  - Depth is the z coordinate in the camera frame (metres along the optical axis), not the ray length.

#include <Eigen/Geometry>
#include <optional>

namespace graspbench::sim {

/// An ideal pinhole camera (no lens distortion) with its pose in the world.
struct PinholeCamera {
  int width = 640;       ///< image width, pixels (> 0)
  int height = 480;      ///< image height, pixels (> 0)
  double fx = 570.3;     ///< focal length along u, pixels (> 0)
  double fy = 570.3;     ///< focal length along v, pixels (> 0)
  double cx = 319.5;     ///< principal point u, pixels, within [-0.5, width - 0.5]
  double cy = 239.5;     ///< principal point v, pixels, within [-0.5, height - 0.5]
  double near_m = 0.05;  ///< near clipping plane, metres along the optical axis (> 0)
  double far_m = 5.0;    ///< far clipping plane, metres (> near_m); nothing beyond it is drawn
  /// Pose of the camera frame (x right, y down, z forward) in the world frame. Must be rigid.
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();

  /// Checks every field; throws std::invalid_argument naming the field and its value, e.g.
  /// "camera: fx: expected > 0, got -1".
  void validate() const;

  /// A pose that puts the camera at `eye` looking at `target`, with the image's up direction (−y) as close to
  /// `up_hint` as possible. Throws std::invalid_argument when eye == target or up_hint is parallel to the view.
  static Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                  const Eigen::Vector3d& up_hint);

  /// Pixel (u, v) of a world point; std::nullopt when the point is not in front of the camera (z <= 0).
  /// The pixel may lie outside the image.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_world) const;

  /// The world point seen at pixel (u, v) with depth `depth_m` (metres along the optical axis).
  Eigen::Vector3d deproject(double u, double v, double depth_m) const;

  /// The same, in the camera frame.
  Eigen::Vector3d deprojectCamera(double u, double v, double depth_m) const;

  /// OpenGL clip coordinates from camera-frame coordinates (x right, y down, z forward), for these intrinsics
  /// and clipping planes. Clip w equals the camera z. Window x = u + 0.5 and window y = v + 0.5, i.e. OpenGL's
  /// window row r holds image row v = r: the image is drawn upside down in OpenGL's bottom-left convention so
  /// that glReadPixels yields rows in top-left image order. This is the only place where the two origins meet.
  /// NDC z is −1 at near_m and +1 at far_m.
  Eigen::Matrix4f glProjection() const;

  /// Metric depth (metres along the optical axis) from a window depth value in [0, 1] written with
  /// glProjection() and the default glDepthRange(0, 1); 0 for d >= 1 (nothing drawn).
  double depthFromWindow(double d) const;
};

}  // namespace graspbench::sim
