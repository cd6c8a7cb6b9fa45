#pragma once
// The tests' small scenes: one 50 mm, 1 kg cube (tests/data/scenes/cube_scene.yaml), the same with the default
// camera (cube_scene_camera.yaml), each loaded once per test process, and the cube set down on the table.
#include <string>

#include <Eigen/Geometry>

#include "graspbench/sim/scene.hpp"
#include "graspbench/sim/world.hpp"

namespace graspbench_test {

inline const std::string kCubeSceneFile = std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/cube_scene.yaml";
inline const std::string kCubeCameraSceneFile =
    std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/cube_scene_camera.yaml";

inline const graspbench::sim::Scene& cubeScene() {
  static const graspbench::sim::Scene scene = graspbench::sim::Scene::load(kCubeSceneFile);
  return scene;
}

inline const graspbench::sim::Scene& cubeCameraScene() {
  static const graspbench::sim::Scene scene = graspbench::sim::Scene::load(kCubeCameraSceneFile);
  return scene;
}

/// Adds the cube (object 0 of the scene) on the table at (0.55, 0) turned by `yaw` (rad) and lets it settle for
/// 0.3 s; returns its object index.
inline int placeCube(graspbench::sim::TrialWorld& world, double yaw = 0.0) {
  constexpr double kHalfSide = 0.025;  // m: the mesh-COM frame is half a side above the bottom face
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.55, 0.0, world.scene().table.topZ() + kHalfSide);
  const int i = world.addObject(0, pose);
  world.stepFor(0.3);
  return i;
}

}  // namespace graspbench_test
