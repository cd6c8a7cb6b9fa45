// docs/bring-your-own.md, "Your own robot and gripper": the worked example's commands, run as the page shows
// them (from the repository root), with what they print checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli_run.hpp"
#include "support/test_scratch.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSource = GRASPBENCH_SOURCE_DIR;
const std::string kProgram = std::string(GRASPBENCH_BINARY_DIR) + "/graspbench";

struct Result {
  int code = -1;
  std::string output;  ///< stdout and stderr
};

/// Runs `command` in the repository root with build/graspbench standing for the program; ROS_PACKAGE_PATH
/// is cleared unless the command sets it.
Result shell(std::string command) {
  const std::string placeholder = "build/graspbench";
  for (size_t at = command.find(placeholder); at != std::string::npos;
       at = command.find(placeholder, at + kProgram.size()))
    command.replace(at, placeholder.size(), kProgram);
  const graspbench_test::CliResult run =
      graspbench_test::runCommand("cd '" + kSource + "' && unset ROS_PACKAGE_PATH && " + command + " 2>&1");
  return Result{run.code, run.output};
}

bool has(const Result& r, const std::string& text) { return r.output.find(text) != std::string::npos; }

}  // namespace

TEST(BringYourOwnRobot, PackageArmPicksThroughEachPackageSearch) {
  Result r = shell("build/graspbench scene validate tests/data/scenes/ros_arm_scene.yaml");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r, "tests/data/scenes/ros_arm_scene.yaml: valid")) << r.output;
  EXPECT_FALSE(has(r, "warning")) << r.output;
  r = shell("build/graspbench pick --scene tests/data/scenes/ros_arm_scene.yaml --count 3");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r, "held 3 of 3 (100.0%)")) << r.output;

  r = shell(
      "ROS_PACKAGE_PATH=$PWD/tests/data/urdf/ros_ws build/graspbench pick --scene "
      "tests/data/scenes/ros_arm_scene_no_paths.yaml --count 1");
  EXPECT_TRUE(has(r, "held 1 of 1 (100.0%)")) << r.output;
  EXPECT_FALSE(has(r, "warning")) << r.output;

  r = shell("build/graspbench pick --scene tests/data/scenes/ros_arm_scene_no_paths.yaml --count 1");
  EXPECT_TRUE(has(r, "held 1 of 1 (100.0%)")) << r.output;
  EXPECT_TRUE(has(r, "package 'graspbench_test_arm' not found")) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 3) << r.output;  // the warning, a placement, the total
}

TEST(BringYourOwnRobot, WiderStrokeLiftsTheBoxArm7CannotGrasp) {
  Result r = shell("build/graspbench pick --scene tests/data/scenes/wide_box_scene.yaml --count 2");
  EXPECT_TRUE(has(r, "object box_90mm: no geometric grasp fits the gripper")) << r.output;
  EXPECT_TRUE(has(r, "held 0 of 2 (0.0%)")) << r.output;
  r = shell("build/graspbench pick --scene tests/data/scenes/wide_gripper_scene.yaml --count 2");
  EXPECT_TRUE(has(r, "held 2 of 2 (100.0%)")) << r.output;
}

TEST(BringYourOwnRobot, RevoluteFingersExitTwoNamingTheJoints) {
  const graspbench_test::ScratchDir dir;
  const std::string urdf = (dir / "arm7_revolute.urdf").string(), scene = (dir / "revolute_scene.yaml").string();
  // The page's commands, with the scratch folder for /tmp.
  Result r = shell("sed 's/type=\"prismatic\"/type=\"revolute\"/' assets/robots/arm7/arm7.urdf > '" + urdf + "' && " +
                   "sed -e 's|urdf: .*|urdf: " + urdf + "|' -e \"s|\\.\\./objects/|$PWD/tests/data/objects/|\" " +
                   "tests/data/scenes/cube_scene.yaml > '" + scene + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  r = shell("build/graspbench scene validate '" + scene + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(has(
      r, "robot.finger_joints: " + urdf + ": gripper (robot.finger_joints 'finger_joint_left', 'finger_joint_right')"))
      << r.output;
  EXPECT_TRUE(has(r, "joint 'finger_joint_left' is revolute and joint 'finger_joint_right' is revolute")) << r.output;
  EXPECT_TRUE(has(r, "a revolute finger linkage cannot be driven")) << r.output;
}
