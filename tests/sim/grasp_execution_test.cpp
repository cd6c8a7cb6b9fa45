// Grasp execution: a geometric pick succeeds end to end, and the grip obeys Coulomb friction.
#include <gtest/gtest.h>

#include "support/ros_package_path.hpp"

#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "graspbench/sim/grasp_execution.hpp"
#include "graspbench/sim/grasp_planner.hpp"

#include "support/shipped_solver_iterations.hpp"
#include "support/test_scratch.hpp"
#include "support/cube_scenes.hpp"

using namespace graspbench::sim;

namespace {

using graspbench_test::cubeScene;
using graspbench_test::placeCube;

}  // namespace

TEST(GraspExecution, GeometricGraspClosesAcrossTheCube) {
  TrialWorld world(cubeScene());
  const int i = placeCube(world, 0.3);
  GraspPose grasp;
  ASSERT_TRUE(geometricGrasp(world, i, grasp));
  EXPECT_NEAR(grasp.opening, 0.05 + 0.02, 2e-3);                       // the cube's 50 mm side plus the margin
  const double off = std::fmod(grasp.yaw - 0.3 + 2 * M_PI, M_PI / 2);  // square: either face pair
  EXPECT_LT(std::min(off, M_PI / 2 - off), 0.03);
  EXPECT_NEAR(grasp.position.x(), 0.55, 2e-3);
}

TEST(GraspExecution, PickLiftsHoldsAndRemovesTheCube) {
  TrialWorld world(cubeScene());
  const int i = placeCube(world, 0.3);
  GraspPose grasp;
  ASSERT_TRUE(geometricGrasp(world, i, grasp));
  const ExecutionReport r = executeGrasp(world, i, grasp);
  EXPECT_TRUE(r.success) << toString(r.reason) << ": " << r.detail;
  EXPECT_TRUE(r.held);
  EXPECT_FALSE(cubeScene().workspace.contains(world.objectPose(i).translation()));
  // A force-limited grip presses with its limit (70 N) on each side, within solver noise.
  EXPECT_NEAR(r.after_hold.left_n, 70.0, 10.0);
  EXPECT_NEAR(r.after_hold.right_n, 70.0, 10.0);
}

// In clutter the pads and the hand must not come down on a neighbour: a second cube 12 mm beside the first leaves
// no room for a pad between them, so the neighbour-aware grasp closes across the other pair of faces and picks
// the cube, where the neighbour-blind one lands a pad on the neighbour.
TEST(GraspExecution, GraspsClearTheNeighbours) {
  auto twoCubes = [](TrialWorld& world) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.55, 0.0, world.scene().table.topZ() + 0.025);
    const int target = world.addObject(0, pose);
    pose.translation().y() += 0.05 + 0.012;
    world.addObject(0, pose);
    world.stepFor(0.3);
    return target;
  };
  GraspCandidateOptions blind;
  blind.clear_neighbours = false;
  blind.max_candidates = 1;
  GraspCandidateOptions aware = blind;
  aware.clear_neighbours = true;
  TrialWorld probe(cubeScene());
  const int t = twoCubes(probe);
  const auto b = geometricGraspCandidates(probe, t, blind), a = geometricGraspCandidates(probe, t, aware);
  ASSERT_EQ(b.size(), 1u);
  ASSERT_EQ(a.size(), 1u);
  // Blind, the best face pair is the one across y, which puts a pad in the gap; aware, the one across x.
  EXPECT_GT(std::abs(std::sin(b[0].yaw)), 0.99) << b[0].yaw;
  EXPECT_LT(std::abs(std::sin(a[0].yaw)), 0.1) << a[0].yaw;
  // Alone on the table the option changes nothing.
  TrialWorld alone(cubeScene());
  const int i = placeCube(alone, 0.0);
  const auto alone_blind = geometricGraspCandidates(alone, i, blind),
             alone_aware = geometricGraspCandidates(alone, i, aware);
  ASSERT_EQ(alone_blind.size(), 1u);
  ASSERT_EQ(alone_aware.size(), 1u);
  EXPECT_EQ(alone_blind[0].yaw, alone_aware[0].yaw);
  EXPECT_EQ(alone_blind[0].position, alone_aware[0].position);
  // Executed: the aware grasp picks the cube; the blind one does not.
  for (const bool clear : {true, false}) {
    TrialWorld world(cubeScene());
    const int target = twoCubes(world);
    const ExecutionReport r = executeGrasp(world, target, clear ? a[0] : b[0]);
    if (clear)
      EXPECT_TRUE(r.success) << toString(r.reason) << ": " << r.detail;
    else
      EXPECT_FALSE(r.success) << "a pad came down on the neighbour, yet: " << r.detail;
  }
}

// Coulomb: a grip of F per finger with combined friction μ holds a mass m while 2μF > mg.
// Cube μ 0.5 × pad μ 1.0 = 0.5 combined; m = 1 kg. At every solver iteration count a shipped scene uses.
TEST(GraspExecution, FrictionLimitedHoldFollowsCoulomb) {
  const std::vector<Scene> scenes = atShippedSolverIterations(cubeScene());
  ASSERT_FALSE(scenes.empty());
  for (const Scene& scene : scenes) {
    SCOPED_TRACE("solver_iterations " + std::to_string(scene.physics.solver_iterations));
    const double mu = 0.5, mg = 1.0 * 9.81;
    auto hold = [&](double force) {
      TrialWorld world(scene);
      const int i = placeCube(world, 0.0);
      GraspPose grasp;
      EXPECT_TRUE(geometricGrasp(world, i, grasp));
      ExecutionOptions o;
      o.grip_force = force;
      o.cartesian_speed = 0.05;  // slow lift: inertial forces stay small against the margins
      return executeGrasp(world, i, grasp, o);
    };
    const double holding = 1.5 * mg / (2 * mu) * 1.02;   // 2μF = 1.53 mg
    const double slipping = 0.5 * mg / (2 * mu) * 0.98;  // 2μF = 0.49 mg
    const ExecutionReport strong = hold(holding);
    EXPECT_TRUE(strong.held) << "F = " << holding << " N: " << toString(strong.reason) << ": " << strong.detail;
    const ExecutionReport weak = hold(slipping);
    EXPECT_FALSE(weak.held) << "F = " << slipping << " N should slip";
    EXPECT_EQ(weak.reason, FailureReason::SlippedDuringHold) << toString(weak.reason) << ": " << weak.detail;
  }
}

// Objects with authored convex parts (collision: convex_parts): the planner closes on the outer ends of
// chords across a bowl's and a mug's cavity and a torus's hole, and the arm picks each of them.
TEST(GraspExecution, GeometricGraspsSpanCavitiesOfAuthoredParts) {
  const std::string src = GRASPBENCH_SOURCE_DIR;
  const std::vector<std::string> names{"bowl_01", "mug_01", "torus_01", "lshape_01"};
  std::string yaml =
      "name: parts_scene\nphysics: {timestep: 0.004166666666666667, solver_iterations: 50, gravity: [0, 0, -9.81]}\n"
      "robot:\n  urdf: " +
      src +
      "/assets/robots/arm7/arm7.urdf\n"
      "  base_pose: {position: [0.0, 0.0, 0.4], rpy: [0, 0, 0]}\n"
      "  home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]\n"
      "table: {size: [0.8, 1.0, 0.05], position: [0.55, 0.0, 0.375], friction: 0.8}\n"
      "workspace: {min: [0.25, -0.35, 0.35], max: [0.85, 0.35, 1.2]}\n"
      "objects:\n  pool:\n";
  for (const auto& n : names) yaml += "    - " + src + "/assets/objects/train/" + n + ".yaml\n";
  yaml +=
      "  count: 1\nplacement: {region: {min: [0.5, -0.05], max: [0.6, 0.05]}, yaw: [0, 0], drop_height: 0.0, "
      "settle_time: 0.5}\nseed: 1\n";
  const graspbench_test::ScratchDir scratch;
  const std::string file = (scratch / "parts_scene.yaml").string();
  std::ofstream(file) << yaml;
  const Scene scene = Scene::load(file);
  ASSERT_EQ(scene.object_files.size(), names.size());
  for (size_t k = 0; k < scene.object_files.size(); ++k) {
    TrialWorld world(scene);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.55, 0.0, scene.table.topZ() + 0.12);
    const int i = world.addObject(int(k), pose);
    world.stepFor(1.5);
    const ObjectAsset& asset = world.objectAsset(i);
    ASSERT_EQ(asset.spec.collision, CollisionModel::ConvexParts) << asset.spec.name;
    GraspCandidateOptions options;
    options.max_candidates = 5;
    const auto candidates = geometricGraspCandidates(world, i, options);
    ASSERT_FALSE(candidates.empty()) << asset.spec.name;
    if (asset.spec.name == "bowl_01") {
      // Ø 58-66 mm: the only grasps that fit the 80 mm stroke are across the whole bowl.
      EXPECT_GT(candidates.front().opening, 0.9 * std::min(asset.extent.x(), asset.extent.y())) << asset.spec.name;
    }
    const ExecutionReport r = executeGrasp(world, i, candidates.front());
    EXPECT_TRUE(r.success) << asset.spec.name << ": " << toString(r.reason) << ": " << r.detail;
  }
}

// ---- A robot as published (package:// meshes, zero-mass frames, a mimic finger) and a second gripper geometry.

namespace {

using graspbench_test::RosPackagePath;

const std::string kScenes = std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/";

/// Geometric grasp and pick of the cube with the scene's robot.
ExecutionReport pickCube(const Scene& scene) {
  TrialWorld world(scene);
  const int i = placeCube(world, 0.3);
  GraspPose grasp;
  EXPECT_TRUE(geometricGrasp(world, i, grasp));
  return executeGrasp(world, i, grasp);
}

}  // namespace

// The same pick whichever way the package is found: robot.package_paths, ROS_PACKAGE_PATH, or the fallback.
TEST(GraspExecution, PackageArmPicksTheCubeHoweverItsPackageIsFound) {
  const std::string ws = std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/urdf/ros_ws";
  std::vector<std::pair<std::string, Scene>> scenes;
  {
    RosPackagePath env(nullptr);
    scenes.emplace_back("robot.package_paths", Scene::load(kScenes + "ros_arm_scene.yaml"));
    testing::internal::CaptureStderr();
    scenes.emplace_back("fallback", Scene::load(kScenes + "ros_arm_scene_no_paths.yaml"));
    EXPECT_NE(testing::internal::GetCapturedStderr().find("as pybullet does"), std::string::npos);
  }
  {
    RosPackagePath env(ws.c_str());
    scenes.emplace_back("ROS_PACKAGE_PATH", Scene::load(kScenes + "ros_arm_scene_no_paths.yaml"));
    EXPECT_TRUE(scenes.back().second.robot_model->warnings.empty());
  }
  for (const auto& [how, scene] : scenes) {
    ASSERT_EQ(scene.robot_model->merged_frames.size(), 2u) << how;  // flange and tcp
    EXPECT_EQ(scene.gripper.mimic_follower, 1) << how;
    const ExecutionReport r = pickCube(scene);
    EXPECT_TRUE(r.success) << how << ": " << toString(r.reason) << ": " << r.detail;
    EXPECT_TRUE(r.after_close.both(1.0)) << how << ": " << r.after_close.left_n << " N, " << r.after_close.right_n
                                         << " N";
    EXPECT_TRUE(r.lifted && r.held) << how;
    EXPECT_NEAR(r.after_hold.left_n, 70.0, 10.0) << how;
    EXPECT_NEAR(r.after_hold.right_n, 70.0, 10.0) << how;
  }
}

// A 90 mm box: wider than arm7's 80 mm stroke, inside the 120 mm of the wide copy. What is judged executable
// follows the URDF's finger limits, and the wide gripper then really lifts it with both fingers.
TEST(GraspExecution, WiderStrokeMakesATooWideBoxGraspable) {
  const Scene narrow = Scene::load(kScenes + "wide_box_scene.yaml");
  const Scene wide = Scene::load(kScenes + "wide_gripper_scene.yaml");
  ASSERT_DOUBLE_EQ(narrow.gripper.max_opening, 0.08);
  ASSERT_DOUBLE_EQ(wide.gripper.max_opening, 0.12);
  for (const Scene* s : {&narrow, &wide}) {
    TrialWorld world(*s);
    const int i = placeCube(world, 0.3);  // the box's bottom face centre where the cube's would be
    EXPECT_NEAR(world.robot().fingerOpening(), s->gripper.max_opening, 1e-3);  // home: fully open
    GraspPose grasp;
    const bool found = geometricGrasp(world, i, grasp);
    if (s == &narrow) {
      EXPECT_FALSE(found) << "a " << grasp.opening << " m grasp for arm7";
      EXPECT_TRUE(geometricGraspCandidates(world, i).empty());
      continue;
    }
    ASSERT_TRUE(found);
    EXPECT_GT(grasp.opening, 0.09);
    EXPECT_LE(grasp.opening, 0.12);
    const ExecutionReport r = executeGrasp(world, i, grasp);
    EXPECT_TRUE(r.success) << toString(r.reason) << ": " << r.detail;
    EXPECT_TRUE(r.after_close.both(1.0));
    EXPECT_TRUE(r.lifted);
    // Closed on the box and holding it: the pads wider apart than arm7's whole stroke, narrower than they opened
    // (92 mm here: the box pivots a little between the pads while it is carried).
    EXPECT_GT(world.robot().fingerOpening(), 0.088);
    EXPECT_LT(world.robot().fingerOpening(), grasp.opening);
  }
}
