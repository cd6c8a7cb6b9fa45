#pragma once
// Scene files (scenes/*.yaml, docs/scenes.md): what a trial world is built from.
// A Scene is loaded once per process (meshes parsed, hulls computed, URDF read) and is immutable;
// each trial builds its own TrialWorld from it.

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspbench/render/camera.hpp"
#include "graspbench/sim/diagnostics.hpp"
#include "graspbench/sim/gripper_model.hpp"
#include "graspbench/sim/object_asset.hpp"
#include "graspbench/sim/robot_model.hpp"
#include "graspbench/render/sensor_noise.hpp"

namespace graspbench::sim {

struct PhysicsSettings {
  double timestep = 1.0 / 240.0;         ///< s
  int solver_iterations = 50;            ///< sequential-impulse iterations per step (docs/trials.md: why 50 suffice)
  Eigen::Vector3d gravity{0, 0, -9.81};  ///< m/s²
};

struct RobotSettings {
  std::string urdf;                                             ///< absolute path
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();  ///< world <- robot root link
  Eigen::VectorXd home;  ///< arm joint values (rad), one per arm joint; default: the URDF's mid-range
  std::string arm_base_link = "base";
  std::string tcp_link = "tcp";
  std::vector<std::string> finger_joints{"finger_joint_left", "finger_joint_right"};
  /// Folders searched for the URDF's `package://` packages before ROS_PACKAGE_PATH, absolute (the scene key
  /// lists them relative to the scene file).
  std::vector<std::string> package_paths;
};

struct TableSettings {
  Eigen::Vector3d size{0.8, 1.0, 0.05};        ///< box extents, m
  Eigen::Vector3d position{0.55, 0.0, 0.375};  ///< box centre, m (top at z = 0.4 by default)
  double friction = 0.8;
  Eigen::Vector3d color{0.55, 0.42, 0.30};
  double topZ() const { return position.z() + 0.5 * size.z(); }
};

/// Axis-aligned region in world coordinates; an object whose centre leaves it has been removed.
struct Workspace {
  Eigen::Vector3d min{0.25, -0.35, 0.35};
  Eigen::Vector3d max{0.85, 0.35, 1.0};
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

/// How the objects of a trial are put on the table (docs/scenes.md, docs/trials.md).
enum class PlacementMode {
  Scatter,  ///< "scatter": apart from each other at random positions and yaws in the region (min_separation)
  Packed,   ///< "packed" (VGN): standing upright as authored, side by side, each next to one already placed
  Pile,     ///< "pile" (VGN): dropped in random orientations into a box around the region, whose walls are then removed
};

struct PlacementSettings {
  PlacementMode mode = PlacementMode::Scatter;
  Eigen::Vector2d region_min{0.45, -0.12};  ///< xy of object centres (pile: the box's inner footprint), m
  Eigen::Vector2d region_max{0.65, 0.12};
  double yaw_min = -3.14159265358979;  ///< rad
  double yaw_max = 3.14159265358979;
  double drop_height = 0.02;  ///< gap between the object's lowest point and the table, m
  double settle_time = 1.0;   ///< s of simulation after dropping, at most
  /// Settling ends earlier, once every object has moved slower than rest_speed (its centre, and ω times 5 cm
  /// for its rotation) for rest_time; 0 always simulates the whole settle_time.
  double rest_speed = 0.005;       ///< m/s
  double rest_time = 0.1;          ///< s
  double min_separation = 0.02;    ///< m between objects' bounding circles (scatter, packed)
  double pile_wall_height = 0.25;  ///< pile: height of the box's walls above the table, m
};

struct Scene {
  std::string path;  ///< absolute path of the scene file
  std::string name;
  PhysicsSettings physics;
  RobotSettings robot;
  TableSettings table;
  Workspace workspace;
  PinholeCamera camera;
  DepthNoiseOptions noise;
  PlacementSettings placement;
  int object_count_min = 1, object_count_max = 1;
  unsigned long long seed = 1;  ///< default run seed
  std::vector<std::string>
      object_files;  ///< resolved object files (YAML or URDF) of the pool, sorted (after require_tags)
  /// Tags that pool entries of the form {urdf: ..., tags: [...]} add to those URDF files' own (sidecar) tags.
  std::map<std::string, std::vector<std::string>> pool_tags;
  std::vector<std::string> require_tags;  ///< pool objects must carry every one of these tags (empty: all kept)

  // Loaded, immutable assets.
  std::shared_ptr<const RobotModel> robot_model;
  GripperModel gripper;  ///< read from robot_model for robot.finger_joints and robot.tcp_link
  std::vector<std::shared_ptr<const ObjectAsset>> objects;  ///< one per object file, same order

  /// Parses and loads everything the scene refers to. Throws InputError with every problem found.
  static Scene load(const std::string& path);
  /// Every problem in the file and the files it refers to; empty when valid. Never throws for bad input.
  static std::vector<Diagnostic> validate(const std::string& path);
  /// Content hash of everything the scene loads, as 16 hex digits (FNV-1a 64 over loadedFiles(), each file's
  /// size then its bytes): a run resumed with `--resume` must see the same scene, objects, meshes and robot.
  /// Paths do not enter it, so a moved checkout keeps its hashes. Throws std::runtime_error naming a file that
  /// can no longer be read.
  std::string contentHash() const;
  /// The files the scene was built from, in a fixed order without repeats: the scene file, the robot URDF and
  /// its mesh files, then per pool object its YAML, its mesh (with an OBJ's material libraries and textures)
  /// and its collision-parts file, or, for a URDF object, the URDF, its tags sidecar and every mesh it names
  /// (with their material libraries and textures).
  std::vector<std::filesystem::path> loadedFiles() const;
};

}  // namespace graspbench::sim
