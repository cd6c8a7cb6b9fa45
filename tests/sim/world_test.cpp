// The Bullet world: resting contact, the robot multibody against the kinematic model, joint motors.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "graspbench/sim/rng.hpp"
#include "graspbench/sim/world.hpp"
#include "support/cube_scenes.hpp"

using namespace graspbench::sim;

namespace {

const std::string& kSceneFile = graspbench_test::kCubeSceneFile;
using graspbench_test::cubeScene;

Eigen::Isometry3d cubeOnTable(const Scene& scene, double x, double y) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  // The cube's mesh-COM frame is 25 mm above its bottom face.
  pose.translation() = Eigen::Vector3d(x, y, scene.table.topZ() + 0.025);
  return pose;
}

}  // namespace

TEST(World, CubeMassPropertiesFromMesh) {
  const ObjectAsset& cube = *cubeScene().objects.at(0);
  EXPECT_NEAR(cube.volume, 0.05 * 0.05 * 0.05, 1e-10);  // assimp stores vertices as float
  EXPECT_DOUBLE_EQ(cube.mass, 1.0);
  // Solid cube: I = m a² / 6 about every axis through the centre.
  const double expected = 1.0 * 0.05 * 0.05 / 6.0;
  EXPECT_NEAR(cube.inertia(0, 0), expected, 1e-9);
  EXPECT_NEAR(cube.inertia(2, 2), expected, 1e-9);
  EXPECT_NEAR(cube.inertia(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(cube.mesh_offset.z(), 0.025, 1e-7);
}

TEST(World, RestingBoxDriftsLessThanOneMillimetreInFiveSeconds) {
  TrialWorld world(cubeScene());
  const int i = world.addObject(0, cubeOnTable(cubeScene(), 0.55, 0.1));
  world.stepFor(0.2);  // let the contact form
  const Eigen::Vector3d start = world.objectPose(i).translation();
  world.stepFor(5.0);
  const Eigen::Vector3d end = world.objectPose(i).translation();
  EXPECT_LT((end - start).norm(), 1e-3) << "drift " << (end - start).transpose();
  EXPECT_NEAR(end.z(), cubeScene().table.topZ() + 0.025, 2e-3);
  EXPECT_TRUE(world.onTable(i));
  EXPECT_FALSE(world.unstable());
}

TEST(World, ForwardKinematicsAgreesWithBulletFor50Configurations) {
  TrialWorld world(cubeScene());
  Robot& robot = world.robot();
  const ArmKinematics& kin = robot.kinematics();
  std::mt19937_64 rng(12345);
  const Eigen::VectorXd lo = kin.lowerLimits(), hi = kin.upperLimits();
  double worst = 0, worst_rot = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(kin.dof());
    for (int k = 0; k < kin.dof(); ++k) q[k] = uniform(rng, lo[k], hi[k]);
    robot.resetPosture(q, 0.04);
    const Eigen::Isometry3d fk = robot.armBasePose() * kin.forward(q);
    const Eigen::Isometry3d bullet = robot.tcpPose();
    worst = std::max(worst, (fk.translation() - bullet.translation()).norm());
    worst_rot = std::max(worst_rot, Eigen::AngleAxisd(fk.linear().transpose() * bullet.linear()).angle());
  }
  EXPECT_LT(worst, 1e-6) << "worst TCP position difference " << worst << " m";
  EXPECT_LT(worst_rot, 1e-6) << "worst TCP orientation difference " << worst_rot << " rad";
}

TEST(World, ArmMotorsHoldHomePostureUnderGravity) {
  TrialWorld world(cubeScene());
  Robot& robot = world.robot();
  const Eigen::VectorXd home = cubeScene().robot.home;
  const Eigen::Vector3d tcp0 = robot.tcpPose().translation();
  world.stepFor(2.0);
  EXPECT_LT((robot.armPositions() - home).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT((robot.tcpPose().translation() - tcp0).norm(), 5e-3);
  EXPECT_NEAR(robot.fingerOpening(), 0.08, 2e-3);
}

TEST(World, PlacementIsBitwiseDeterministic) {
  auto settle = [] {
    TrialWorld world(cubeScene());
    auto rng = trialRng(cubeScene().seed, 7, "placement");
    world.placeObjects(rng);
    return world.objectPose(0).matrix().eval();
  };
  const Eigen::Matrix4d a = settle(), b = settle();
  for (int k = 0; k < 16; ++k) EXPECT_EQ(a.data()[k], b.data()[k]);
}

// <mimic>: the follower finger is held to the driven one by the world, not by its own motor. With both
// fingers let go (no motor force) and the left one pushed open, the mimicking right finger opens with it;
// arm7's independent right finger stays where it was.
TEST(World, MimicFingerFollowsTheDrivenFinger) {
  const std::string dir = std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/";
  const Scene mimic = Scene::load(dir + "ros_arm_scene.yaml");
  ASSERT_EQ(mimic.gripper.mimic_follower, 1);
  for (const Scene* scene : {&mimic, &cubeScene()}) {
    TrialWorld world(*scene);
    Robot& robot = world.robot();
    robot.resetPosture(scene->robot.home, 0.02);
    world.stepFor(0.2);
    const std::array<double, 2> before = robot.fingerPositions();
    EXPECT_NEAR(before[0], 0.01, 1e-3);
    EXPECT_NEAR(before[1], 0.01, 1e-3);
    robot.holdFingersWithForce(1e-9);  // motors off; a negligible closing force
    const int left = scene->gripper.finger_joints[0];
    for (int k = 0; k < 60; ++k) {  // 0.25 s of 5 N opening the left finger only
      robot.addJointEffort(left, 5.0);
      world.step();
    }
    const std::array<double, 2> after = robot.fingerPositions();
    EXPECT_GT(after[0] - before[0], 0.01) << scene->name;  // the pushed finger opened
    if (scene == &mimic) {
      EXPECT_NEAR(after[1], after[0], 1e-3);  // q_right = 1 · q_left + 0
    } else {
      EXPECT_NEAR(after[1], before[1], 1e-3);
    }
  }
}
