// GripperModel: the stroke, pads, hand and force limit read from a URDF, and the grippers the harness refuses.
#include "graspbench/sim/gripper_model.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "graspbench/sim/scene.hpp"

namespace gs = graspbench::sim;

namespace {

const std::string kSource = GRASPBENCH_SOURCE_DIR;
const std::string kArm7 = kSource + "/assets/robots/arm7/arm7.urdf";

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

gs::GripperModel gripperOf(const gs::RobotModel& m) { return gs::GripperModel::fromRobot(m, gs::RobotSettings{}); }

std::string errorOf(const std::string& urdf_text) {
  try {
    gripperOf(gs::RobotModel::parseUrdf(urdf_text, kArm7));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::runtime_error thrown";
  return {};
}

}  // namespace

// Every number cross-checked against the URDF's own elements.
TEST(GripperModel, Arm7NumbersComeFromItsUrdf) {
  const gs::RobotModel m = gs::RobotModel::loadUrdf(kArm7);
  const gs::GripperModel g = gripperOf(m);
  const gs::Joint& left = m.joints[m.jointIndex("finger_joint_left")];
  const gs::Joint& right = m.joints[m.jointIndex("finger_joint_right")];
  EXPECT_EQ(g.finger_joints[0], m.jointIndex("finger_joint_left"));
  EXPECT_EQ(g.mimic_follower, -1);
  // Stroke: the joints' upper limits added (the pads touch at q = 0).
  EXPECT_DOUBLE_EQ(g.closed_gap, 0.0);
  EXPECT_DOUBLE_EQ(g.min_opening, left.lower + right.lower);
  EXPECT_DOUBLE_EQ(g.max_opening, left.upper + right.upper);
  EXPECT_DOUBLE_EQ(g.max_opening, 0.08);
  EXPECT_DOUBLE_EQ(g.max_force, 70.0);
  EXPECT_DOUBLE_EQ(g.max_finger_speed, 0.2);
  // The pad is the fingertip box (the finger's last collision shape): 8 mm thick, not the finger body's 12.
  const gs::Geometry& pad = m.links[left.child_link].collisions.back();
  const gs::Geometry& body = m.links[left.child_link].collisions.front();
  ASSERT_EQ(pad.type, gs::Geometry::Type::Box);
  EXPECT_DOUBLE_EQ(g.pad_thickness, pad.box_size.y());
  EXPECT_DOUBLE_EQ(g.pad_thickness, 0.008);
  EXPECT_NE(g.pad_thickness, body.box_size.y());
  EXPECT_DOUBLE_EQ(g.pad_length, pad.box_size.x());
  EXPECT_DOUBLE_EQ(g.pad_height, pad.box_size.z());
  // The pad is centred on the TCP's plane, so it reaches half its height beyond it.
  EXPECT_DOUBLE_EQ(g.pad_reach, 0.5 * pad.box_size.z());
  // The hand: its box's underside 103.4 − 50 mm behind the TCP, 60 × 200 mm.
  const gs::Geometry& hand = m.links[m.linkIndex("hand")].collisions.front();
  const double tcp_z = m.joints[m.jointIndex("tcp_joint")].origin.translation().z();
  EXPECT_DOUBLE_EQ(g.hand_standoff,
                   std::round((tcp_z - (hand.origin.translation().z() + 0.5 * hand.box_size.z())) * 1e6) / 1e6);
  EXPECT_DOUBLE_EQ(g.hand_standoff, 0.0534);
  EXPECT_DOUBLE_EQ(g.hand_length, hand.box_size.x());
  EXPECT_DOUBLE_EQ(g.hand_width, hand.box_size.y());
}

// The published-style copy (mesh pads through package://, merged TCP frame, mimic) gives the same gripper.
TEST(GripperModel, PackageArmWithMimicHasTheSameGripper) {
  gs::UrdfLoadOptions o;
  o.package_paths = {kSource + "/tests/data/urdf/ros_ws"};
  const gs::GripperModel ros = gripperOf(
      gs::RobotModel::loadUrdf(kSource + "/tests/data/urdf/ros_ws/src/graspbench_test_arm/urdf/arm7_ros.urdf", o));
  const gs::GripperModel arm7 = gripperOf(gs::RobotModel::loadUrdf(kArm7));
  EXPECT_EQ(ros.mimic_follower, 1);
  EXPECT_DOUBLE_EQ(ros.mimic_multiplier, 1.0);
  for (auto field : {&gs::GripperModel::max_opening, &gs::GripperModel::min_opening, &gs::GripperModel::closed_gap,
                     &gs::GripperModel::pad_thickness, &gs::GripperModel::pad_length, &gs::GripperModel::pad_height,
                     &gs::GripperModel::pad_reach, &gs::GripperModel::hand_standoff, &gs::GripperModel::max_force})
    EXPECT_DOUBLE_EQ(ros.*field, arm7.*field);
}

TEST(GripperModel, WiderFingerLimitsWidenTheStroke) {
  const gs::Scene wide = gs::Scene::load(kSource + "/tests/data/scenes/wide_gripper_scene.yaml");
  EXPECT_DOUBLE_EQ(wide.gripper.max_opening, 0.12);
  EXPECT_DOUBLE_EQ(wide.gripper.pad_thickness, 0.008);
}

TEST(GripperModel, GrippersTheHarnessCannotDriveAreErrorsNamingTheJoints) {
  const std::string arm7 = readFile(kArm7);
  auto replaced = [&](const std::string& from, const std::string& to) {
    return std::regex_replace(arm7, std::regex(from), to);
  };
  // A revolute finger linkage.
  const std::string revolute = errorOf(replaced(R"re(<joint name="(finger_joint_\w+)" type="prismatic">)re",
                                                R"re(<joint name="$1" type="revolute">)re"));
  EXPECT_NE(revolute.find("joint 'finger_joint_left' is revolute and joint 'finger_joint_right' is revolute"),
            std::string::npos)
      << revolute;
  EXPECT_NE(revolute.find("cannot be driven"), std::string::npos) << revolute;
  EXPECT_EQ(revolute.rfind(kArm7 + ": gripper (robot.finger_joints 'finger_joint_left', 'finger_joint_right')", 0), 0u)
      << revolute;
  // Fingers that move the same way instead of toward each other.
  const std::string parallel = errorOf(replaced(R"(<axis xyz="0 -1 0"/>)", R"(<axis xyz="0 1 0"/>)"));
  EXPECT_NE(parallel.find("axes are not opposite"), std::string::npos) << parallel;
  // A finger mimicking an arm joint, and an arm joint mimicking a finger.
  const std::string finger_mimics_arm =
      errorOf(std::regex_replace(arm7, std::regex(R"re((<child link="finger_right"/>[\s\S]*?)</joint>)re"),
                                 R"re($1<mimic joint="joint7"/></joint>)re"));
  EXPECT_NE(finger_mimics_arm.find("joint 'finger_joint_right' mimics joint 'joint7'"), std::string::npos)
      << finger_mimics_arm;
  const std::string arm_mimics = errorOf(std::regex_replace(
      arm7, std::regex(R"re((<child link="link7"/>[\s\S]*?)</joint>)re"), R"re($1<mimic joint="joint6"/></joint>)re"));
  EXPECT_NE(arm_mimics.find("joint 'joint7' has a <mimic>"), std::string::npos) << arm_mimics;
  // A scene naming a joint that is not a finger reports it under robot.finger_joints.
  const gs::RobotModel m = gs::RobotModel::loadUrdf(kArm7);
  gs::RobotSettings s;
  s.finger_joints = {"joint6", "joint7"};
  try {
    gs::GripperModel::fromRobot(m, s);
    ADD_FAILURE() << "arm joints accepted as fingers";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'joint6' is revolute and joint 'joint7' is revolute"),
              std::string::npos)
        << e.what();
  }
}
