#pragma once
/// \file robot_model.hpp
/// A robot described by a URDF file, read with urdfdom into plain structs (no physics engine types).
///
/// Conventions: lengths in metres, angles in radians, masses in kilograms, inertias in kg·m².
/// Supported joint types are fixed, revolute and prismatic; continuous, floating and planar joints are
/// rejected. Geometry may be a box, cylinder, sphere or mesh. Mesh paths: plain relative paths (relative to
/// the URDF file's folder), absolute paths, `file://` URIs and `package://NAME/...` URIs. A package NAME is
/// found the way ROS 1's rospack finds it: a folder holding a `package.xml` whose `<name>` is NAME, searched
/// for below every folder of UrdfLoadOptions::package_paths, then of `ROS_PACKAGE_PATH` (colon-separated), in
/// that order (docs/robots.md). A package found nowhere is resolved as pybullet does: `package://` is dropped
/// and the rest is tried relative to the URDF's folder and then each of its parents; that fallback is noted
/// once per package (RobotModel::warnings, and one line on stderr when loadUrdf() reads a file).
///
/// Massless links on fixed joints (no `<inertial>`, or mass 0) that carry shapes or other links are merged
/// into their parent, as Bullet's URDF importer and Drake do: their shapes move to the parent with composed
/// origins, their child joints are re-attached to the parent, and their names stay findable as frames
/// (RobotModel::frame()). A massless leaf without shapes (a tool-centre-point frame) stays a link of mass 0.

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace graspbench::sim {

/// The kinds of joint the harness supports.
enum class JointType { Fixed, Revolute, Prismatic };

/// One collision or visual shape of a link.
struct Geometry {
  enum class Type { Box, Cylinder, Sphere, Mesh } type = Type::Box;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();    ///< full extents, m (Box)
  double radius = 0;                                     ///< m (Cylinder, Sphere)
  double length = 0;                                     ///< m (Cylinder, along local z)
  std::string mesh_path;                                 ///< absolute path (Mesh); resolved relative to the URDF file
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  ///< per-axis scale of the mesh (Mesh), unitless
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();    ///< link frame -> geometry frame
  Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.7, 0.7, 1.0);  ///< visuals only, each channel in [0, 1]
};

/// Mass properties of a link. A link without an `<inertial>` element has mass 0 (allowed only for a
/// frame-only link attached by a fixed joint, such as a tool-centre-point frame).
struct Inertial {
  double mass = 0;                                           ///< kg
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< link frame -> centre-of-mass frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();         ///< about the COM, in the COM frame, kg·m²
};

/// A rigid body of the robot.
struct Link {
  std::string name;
  Inertial inertial;
  std::vector<Geometry> collisions, visuals;
};

/// A `<mimic>` element: this joint's position is multiplier × q(joint) + offset.
struct Mimic {
  int joint = -1;         ///< index into RobotModel::joints of the joint that is followed
  double multiplier = 1;  ///< unitless (m/m, rad/rad)
  double offset = 0;      ///< m or rad
};

/// The joint that attaches a link to its parent.
struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1, child_link = -1;                     ///< indices into RobotModel::links
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< parent link frame -> child link frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           ///< unit axis in the child (joint) frame
  double lower = 0, upper = 0;                               ///< rad or m (0 for fixed joints)
  double effort = 0;                                         ///< N·m or N (0 for fixed joints)
  double velocity = 0;                                       ///< rad/s or m/s (0 for fixed joints)
  double damping = 0, friction = 0;                          ///< from `<dynamics>`, N·m·s/rad (N·s/m) and N·m (N)
  std::optional<Mimic> mimic;                                ///< from `<mimic>` (movable joints only)
};

/// A named frame: a link, or a massless link that was merged into `link` at a fixed offset.
struct LinkFrame {
  std::string name;
  int link = -1;                                                      ///< index into RobotModel::links
  Eigen::Isometry3d link_from_frame = Eigen::Isometry3d::Identity();  ///< identity for a link itself
};

/// Where `package://` URIs are looked for.
struct UrdfLoadOptions {
  /// Folders searched for packages before `ROS_PACKAGE_PATH`, in order (a scene's robot.package_paths).
  std::vector<std::string> package_paths;
  /// Also search the folders of the `ROS_PACKAGE_PATH` environment variable.
  bool use_ros_package_path = true;
};

/// A tree-structured robot read from URDF. Immutable once loaded; cheap to copy.
///
/// Validation on load (each failure is a std::runtime_error whose message starts with the file path):
/// unreadable file; XML that urdfdom rejects (its diagnostics are included); a joint naming a missing
/// link; more than one root; a non-root link whose `<inertial>` has mass <= 0 or an inertia that is not
/// positive definite; a link on a movable joint without `<inertial>` or without `<collision>` (the physics
/// engine needs both); a revolute or prismatic joint with lower > upper, effort <= 0 or velocity <= 0; a
/// zero joint axis; a non-positive primitive size; a mesh file that does not exist (after the package search
/// and the fallback); continuous, floating or planar joints (unsupported); a `<mimic>` naming a missing or
/// fixed joint, with a zero or non-finite multiplier, or on a fixed joint. A massless link on a movable joint
/// is an error (only fixed joints can be merged).
struct RobotModel {
  std::string name;           ///< the `<robot name=...>` attribute
  std::string source_path;    ///< the file (or source name) it was read from
  std::vector<Link> links;    ///< links[0] is the root; topological order (every parent before its children)
  std::vector<Joint> joints;  ///< joints[k].child_link == k + 1 (one joint per non-root link)
  /// The massless links merged into their parents, in the URDF's tree order.
  std::vector<LinkFrame> merged_frames;
  /// Notes from loading (a `package://` URI resolved by the fallback), one per package.
  std::vector<std::string> warnings;

  /// Reads and validates the URDF file at `path`; prints each of `warnings` on one stderr line.
  /// Throws std::runtime_error("<path>: <problem>").
  static RobotModel loadUrdf(const std::string& path, const UrdfLoadOptions& options = {});
  /// Parses URDF text. `source_name` prefixes every error message and, when it names a file, its
  /// directory is where relative mesh paths are resolved (the current directory if it has none).
  static RobotModel parseUrdf(const std::string& xml, const std::string& source_name,
                              const UrdfLoadOptions& options = {});

  /// Index of the link called `name` in `links`; throws std::out_of_range naming the link (a merged frame
  /// is not a link: use frame()).
  int linkIndex(const std::string& name) const;
  /// The link or merged frame called `name`; throws std::out_of_range naming it.
  LinkFrame frame(const std::string& name) const;
  /// Index of the joint called `name` in `joints`; throws std::out_of_range naming the joint.
  int jointIndex(const std::string& name) const;
  /// Sum of all link masses, kg.
  double totalMass() const;
};

}  // namespace graspbench::sim
