#pragma once
/// \file robot_model.hpp
/// A robot described by a URDF file, read with urdfdom into plain structs (no physics engine types).
///
/// Conventions: lengths in metres, angles in radians, masses in kilograms, inertias in kg·m².
/// Supported joint types are fixed, revolute and prismatic; continuous, floating and planar joints are
/// rejected. Geometry may be a box, cylinder, sphere or mesh; mesh paths are resolved relative to the
/// directory of the URDF file (plain relative or absolute paths and `file://` URIs; `package://` URIs are
/// rejected because there is no package index to resolve them against).

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace graspbench::sim {

/// The kinds of joint the harness supports.
enum class JointType { Fixed, Revolute, Prismatic };

/// One collision or visual shape of a link.
struct Geometry {
  enum class Type { Box, Cylinder, Sphere, Mesh } type = Type::Box;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< full extents, m (Box)
  double radius = 0;                                   ///< m (Cylinder, Sphere)
  double length = 0;                                   ///< m (Cylinder, along local z)
  std::string mesh_path;                               ///< absolute path (Mesh); resolved relative to the URDF file
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  ///< per-axis scale of the mesh (Mesh), unitless
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();   ///< link frame -> geometry frame
  Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.7, 0.7, 1.0);  ///< visuals only, each channel in [0, 1]
};

/// Mass properties of a link. A link without an `<inertial>` element has mass 0 (allowed only for a
/// frame-only link attached by a fixed joint, such as a tool-centre-point frame).
struct Inertial {
  double mass = 0;                                            ///< kg
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();   ///< link frame -> centre-of-mass frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();          ///< about the COM, in the COM frame, kg·m²
};

/// A rigid body of the robot.
struct Link {
  std::string name;
  Inertial inertial;
  std::vector<Geometry> collisions, visuals;
};

/// The joint that attaches a link to its parent.
struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1, child_link = -1;                      ///< indices into RobotModel::links
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();   ///< parent link frame -> child link frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();            ///< unit axis in the child (joint) frame
  double lower = 0, upper = 0;                                ///< rad or m (0 for fixed joints)
  double effort = 0;                                          ///< N·m or N (0 for fixed joints)
  double velocity = 0;                                        ///< rad/s or m/s (0 for fixed joints)
  double damping = 0, friction = 0;                           ///< from `<dynamics>`, N·m·s/rad (N·s/m) and N·m (N)
};

/// A tree-structured robot read from URDF. Immutable once loaded; cheap to copy.
///
/// Validation on load (each failure is a std::runtime_error whose message starts with the file path):
/// unreadable file; XML that urdfdom rejects (its diagnostics are included); a joint naming a missing
/// link; more than one root; a non-root link whose `<inertial>` has mass <= 0 or an inertia that is not
/// positive definite; a link on a movable joint without `<inertial>` or without `<collision>` (the physics
/// engine needs both); a revolute or prismatic joint with lower > upper, effort <= 0 or velocity <= 0; a
/// zero joint axis; a non-positive primitive size; a mesh file that does not exist; continuous, floating or
/// planar joints (unsupported).
struct RobotModel {
  std::string name;         ///< the `<robot name=...>` attribute
  std::string source_path;  ///< the file (or source name) it was read from
  std::vector<Link> links;    ///< links[0] is the root; topological order (every parent before its children)
  std::vector<Joint> joints;  ///< joints[k].child_link == k + 1 (one joint per non-root link)

  /// Reads and validates the URDF file at `path`. Throws std::runtime_error("<path>: <problem>").
  static RobotModel loadUrdf(const std::string& path);
  /// Parses URDF text. `source_name` prefixes every error message and, when it names a file, its
  /// directory is where relative mesh paths are resolved (the current directory if it has none).
  static RobotModel parseUrdf(const std::string& xml, const std::string& source_name);

  /// Index of the link called `name` in `links`; throws std::out_of_range naming the link.
  int linkIndex(const std::string& name) const;
  /// Index of the joint called `name` in `joints`; throws std::out_of_range naming the joint.
  int jointIndex(const std::string& name) const;
  /// Sum of all link masses, kg.
  double totalMass() const;
};

}  // namespace graspbench::sim
