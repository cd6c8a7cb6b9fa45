// RobotModel: the shipped arm7 asset and URDF validation.
#include "graspbench/sim/robot_model.hpp"

#include <gtest/gtest.h>

#include "support/ros_package_path.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <string>

#include "support/test_scratch.hpp"

namespace gs = graspbench::sim;
namespace fs = std::filesystem;

namespace {

const std::string kArm7 = std::string(GRASPBENCH_SOURCE_DIR) + "/assets/robots/arm7/arm7.urdf";
const std::string kBadDir = std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/urdf";  // bad URDFs and an example

// Masses as written by assets/robots/arm7/make_arm7.py, kg.
const std::map<std::string, double> kMasses = {
    {"base", 2.5},  {"link1", 3.0}, {"link2", 3.0}, {"link3", 2.5},        {"link4", 2.5},         {"link5", 2.0},
    {"link6", 1.5}, {"link7", 0.8}, {"hand", 0.7},  {"finger_left", 0.05}, {"finger_right", 0.05}, {"tcp", 0.0}};

const gs::RobotModel& arm7() {
  static const gs::RobotModel model = gs::RobotModel::loadUrdf(kArm7);
  return model;
}

/// Throws-with-message helper: runs f, expects std::runtime_error, returns its message.
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::runtime_error thrown";
  return {};
}

/// Volume and inertia about its own centre, in its own frame, of a solid primitive of mass m.
double volumeOf(const gs::Geometry& g) {
  switch (g.type) {
    case gs::Geometry::Type::Box:
      return g.box_size.prod();
    case gs::Geometry::Type::Cylinder:
      return M_PI * g.radius * g.radius * g.length;
    case gs::Geometry::Type::Sphere:
      return 4.0 / 3.0 * M_PI * std::pow(g.radius, 3);
    default:
      return 0;
  }
}
Eigen::Matrix3d solidInertia(const gs::Geometry& g, double m) {
  Eigen::Vector3d d;
  switch (g.type) {
    case gs::Geometry::Type::Box: {
      const Eigen::Vector3d s = g.box_size.cwiseProduct(g.box_size);
      d = m / 12.0 * Eigen::Vector3d(s.y() + s.z(), s.x() + s.z(), s.x() + s.y());
      break;
    }
    case gs::Geometry::Type::Cylinder: {
      const double t = m * (3 * g.radius * g.radius + g.length * g.length) / 12.0;
      d = Eigen::Vector3d(t, t, m * g.radius * g.radius / 2);
      break;
    }
    default:
      d.setConstant(0.4 * m * g.radius * g.radius);
  }
  return d.asDiagonal();
}

std::string writeTemp(const std::string& name, const std::string& text) {
  static const graspbench_test::ScratchDir dir;  // one per process, removed at exit
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

/// A minimal valid two-link robot; `joint` and `child_inertial` are spliced in.
std::string twoLink(
    const std::string& joint,
    const std::string& child_inertial =
        R"(<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)",
    const std::string& child_extra = "") {
  return R"(<robot name="two"><link name="a"/><link name="b">)" + child_inertial + child_extra + "</link>" + joint +
         "</robot>";
}

const std::string kGoodJoint =
    R"(<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>)";

}  // namespace

TEST(RobotModel, Arm7HasTheExpectedTree) {
  const auto& m = arm7();
  EXPECT_EQ(m.name, "arm7");
  EXPECT_EQ(m.source_path, kArm7);
  ASSERT_EQ(m.links.size(), 12u);
  ASSERT_EQ(m.joints.size(), 11u);
  EXPECT_EQ(m.links[0].name, "base");
  int revolute = 0, prismatic = 0;
  for (size_t k = 0; k < m.joints.size(); ++k) {
    const auto& j = m.joints[k];
    EXPECT_EQ(j.child_link, static_cast<int>(k) + 1);
    EXPECT_LT(j.parent_link, j.child_link) << j.name << ": parent must come before its child";
    revolute += j.type == gs::JointType::Revolute;
    prismatic += j.type == gs::JointType::Prismatic;
  }
  EXPECT_EQ(revolute, 7);
  EXPECT_EQ(prismatic, 2);
  for (int i = 1; i <= 7; ++i) {
    const auto& j = m.joints[m.jointIndex("joint" + std::to_string(i))];
    EXPECT_EQ(j.type, gs::JointType::Revolute);
    EXPECT_EQ(m.links[j.child_link].name, "link" + std::to_string(i));
    EXPECT_EQ(m.links[j.parent_link].name, i == 1 ? "base" : "link" + std::to_string(i - 1));
    EXPECT_NEAR((j.axis - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
  }
  EXPECT_EQ(m.links[m.joints[m.jointIndex("tcp_joint")].parent_link].name, "hand");
  EXPECT_EQ(m.links[m.joints[m.jointIndex("hand_joint")].parent_link].name, "link7");
  EXPECT_THROW(m.linkIndex("no_such_link"), std::out_of_range);
  EXPECT_THROW(m.jointIndex("no_such_joint"), std::out_of_range);
}

TEST(RobotModel, Arm7JointLimitsMatchThePublishedFigures) {
  const auto& m = arm7();
  const double lower[7] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
  const double upper[7] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
  for (int i = 0; i < 7; ++i) {
    const auto& j = m.joints[m.jointIndex("joint" + std::to_string(i + 1))];
    EXPECT_DOUBLE_EQ(j.lower, lower[i]) << j.name;
    EXPECT_DOUBLE_EQ(j.upper, upper[i]) << j.name;
    EXPECT_DOUBLE_EQ(j.velocity, i < 4 ? 2.175 : 2.61) << j.name;
    EXPECT_DOUBLE_EQ(j.effort, i < 4 ? 87.0 : 12.0) << j.name;
  }
  for (const char* name : {"finger_joint_left", "finger_joint_right"}) {
    const auto& j = m.joints[m.jointIndex(name)];
    EXPECT_EQ(j.type, gs::JointType::Prismatic) << name;
    EXPECT_DOUBLE_EQ(j.lower, 0.0) << name;
    EXPECT_DOUBLE_EQ(j.upper, 0.04) << name;
    EXPECT_DOUBLE_EQ(j.effort, 70.0) << name;
    EXPECT_DOUBLE_EQ(j.velocity, 0.2) << name;
    EXPECT_EQ(m.links[j.parent_link].name, "hand");
  }
  // The fingers open along the hand's y axis in opposite directions.
  const auto& l = m.joints[m.jointIndex("finger_joint_left")];
  const auto& r = m.joints[m.jointIndex("finger_joint_right")];
  EXPECT_NEAR((l.axis - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
  EXPECT_NEAR((r.axis + Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
}

TEST(RobotModel, Arm7MassesAsWrittenAndMovingLinksHaveColliders) {
  const auto& m = arm7();
  double expected_total = 0;
  for (const auto& [name, mass] : kMasses) {
    EXPECT_DOUBLE_EQ(m.links[m.linkIndex(name)].inertial.mass, mass) << name;
    expected_total += mass;
  }
  EXPECT_NEAR(m.totalMass(), expected_total, 1e-12);
  EXPECT_NEAR(m.totalMass(), 18.6, 1e-9);
  for (size_t k = 0; k < m.joints.size(); ++k) {
    const auto& link = m.links[m.joints[k].child_link];
    if (m.joints[k].type == gs::JointType::Fixed && link.name == "tcp") {
      EXPECT_TRUE(link.collisions.empty());
      continue;
    }
    EXPECT_GT(link.inertial.mass, 0) << link.name;
    EXPECT_FALSE(link.collisions.empty()) << link.name;
    EXPECT_EQ(link.collisions.size(), link.visuals.size()) << link.name;
    for (const auto& g : link.collisions) EXPECT_NE(g.type, gs::Geometry::Type::Mesh) << link.name;
  }
  // Pads are dark, the arm's shells light: colours come through from the named materials.
  const auto& pad_visual = m.links[m.linkIndex("finger_left")].visuals.back();
  EXPECT_LT(pad_visual.rgba.head<3>().maxCoeff(), 0.1);
  EXPECT_GT(m.links[m.linkIndex("link3")].visuals[0].rgba.head<3>().minCoeff(), 0.9);
}

/// Checks that every link's written inertial equals that of its collision primitives as uniform-density
/// solids (overlaps counted twice), to relative tolerance `tol`.
void expectInertiasMatchGeometry(const gs::RobotModel& m, double tol) {
  for (const auto& link : m.links) {
    if (link.collisions.empty()) continue;
    double volume = 0;
    for (const auto& g : link.collisions) volume += volumeOf(g);
    const double mass = link.inertial.mass;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    for (const auto& g : link.collisions) com += mass * volumeOf(g) / volume * g.origin.translation();
    com /= mass;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for (const auto& g : link.collisions) {
      const double mi = mass * volumeOf(g) / volume;
      const Eigen::Matrix3d r = g.origin.linear();
      const Eigen::Vector3d d = g.origin.translation() - com;
      inertia += r * solidInertia(g, mi) * r.transpose() +
                 mi * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    EXPECT_NEAR((link.inertial.origin.translation() - com).norm(), 0, 1e-9) << m.name << ": " << link.name;
    EXPECT_TRUE(link.inertial.origin.linear().isIdentity(1e-12)) << m.name << ": " << link.name;
    EXPECT_LT((link.inertial.inertia - inertia).norm(), tol * inertia.norm()) << m.name << ": " << link.name << "\n"
                                                                              << link.inertial.inertia << "\nvs\n"
                                                                              << inertia;
  }
}

// arm7's inertias are written with 12 significant digits.
TEST(RobotModel, Arm7InertiasMatchTheCollisionGeometry) { expectInertiasMatchGeometry(arm7(), 1e-9); }

// The documented bring-your-own-robot example: loads, and its hand-written inertias (6 digits) are right.
TEST(RobotModel, GantryExampleLoadsWithConsistentInertias) {
  const auto m = gs::RobotModel::loadUrdf(kBadDir + "/gantry4.urdf");
  EXPECT_EQ(m.name, "gantry4");
  EXPECT_NEAR(m.totalMass(), 6.1, 1e-12);
  EXPECT_EQ(m.links[0].name, "base");
  EXPECT_EQ(m.links[0].inertial.mass, 0.0);  // a root without <inertial> is a fixed frame
  expectInertiasMatchGeometry(m, 1e-5);
}

// The pads' inner faces meet at the TCP plane when closed: the pad contact geometry the brief of the harness relies on.
TEST(RobotModel, Arm7PadsTouchWhenClosedAndSitAtTheTcpHeight) {
  const auto& m = arm7();
  const double tcp_z = m.joints[m.jointIndex("tcp_joint")].origin.translation().z();
  EXPECT_NEAR(tcp_z, 0.1034, 1e-12);
  for (const char* name : {"finger_left", "finger_right"}) {
    const auto& link = m.links[m.linkIndex(name)];
    const auto& pad = link.collisions.back();
    ASSERT_EQ(pad.type, gs::Geometry::Type::Box);
    const double sign = std::string(name) == "finger_left" ? 1.0 : -1.0;
    // Inner face (toward the other finger) at y = 0 at q = 0.
    const double inner = pad.origin.translation().y() - sign * pad.box_size.y() / 2;
    EXPECT_NEAR(inner, 0, 1e-12) << name;
    EXPECT_NEAR(pad.origin.translation().z(), tcp_z, 1e-12) << name;
    // The finger body stays behind the pad face so only the pad touches the object.
    const auto& body = link.collisions.front();
    EXPECT_GT(sign * body.origin.translation().y() - body.box_size.y() / 2, 0.0) << name;
  }
}

TEST(RobotModel, UnreadableFileNamesThePath) {
  const std::string missing = kBadDir + "/does_not_exist.urdf";
  const std::string msg = errorOf([&] { gs::RobotModel::loadUrdf(missing); });
  EXPECT_NE(msg.find(missing), std::string::npos) << msg;
}

TEST(RobotModel, RejectsXmlThatIsNotUrdf) {
  const std::string msg = errorOf([] { gs::RobotModel::parseUrdf("<robot name='x'><link name='a'>", "broken.urdf"); });
  EXPECT_EQ(msg.rfind("broken.urdf: not a valid URDF", 0), 0u) << msg;
}

TEST(RobotModel, RejectsTextThatIsNotUtf8WithItsLineAndColumn) {
  // TinyXML, under urdfdom, would read past the end of such text; each case must be refused before it parses.
  const std::pair<std::string, std::string> cases[] = {
      {"<robot name='x'>\n  <link name='a\xff'/>\n</robot>\n", "line 2, column 16: byte 0xFF"},
      {"<robot name='x'>\n<link name='\xc3'/></robot>", "line 2, column 13: byte 0xC3"},  // truncated sequence
      {"<robot name='\xc0\x80'/>", "line 1, column 14: byte 0xC0"},                       // overlong NUL
      {"<robot name='\xed\xa0\x80'/>", "line 1, column 14: byte 0xED"},                   // a UTF-16 surrogate
      {std::string("<robot name='x'>\0</robot>", 25), "line 1, column 17: a NUL byte"},
  };
  for (const auto& [xml, where] : cases) {
    const std::string msg = errorOf([&] { gs::RobotModel::parseUrdf(xml, "bytes.urdf"); });
    EXPECT_EQ(msg.rfind("bytes.urdf: malformed XML: " + where, 0), 0u) << msg;
  }
  // Well-formed multi-byte text is XML like any other: a name in Japanese and one with an emoji load.
  const std::string ok = "<robot name='\xe3\x83\xad\xe3\x83\x9c'><link name='\xf0\x9f\xa4\x96'/></robot>";
  EXPECT_EQ(gs::RobotModel::parseUrdf(ok, "ok.urdf").links.size(), 1u);
}

TEST(RobotModel, RejectsJointWithMissingParentLink) {
  const std::string path = kBadDir + "/missing_parent.urdf";
  const std::string msg = errorOf([&] { gs::RobotModel::loadUrdf(path); });
  EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;
  EXPECT_NE(msg.find("wrist_joint"), std::string::npos) << msg;
  EXPECT_NE(msg.find("forearm"), std::string::npos) << msg;
}

TEST(RobotModel, RejectsNegativeMass) {
  const std::string path = kBadDir + "/negative_mass.urdf";
  const std::string msg = errorOf([&] { gs::RobotModel::loadUrdf(path); });
  EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;
  EXPECT_NE(msg.find("'upper_arm'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-1.5"), std::string::npos) << msg;
}

TEST(RobotModel, RejectsMissingMeshFile) {
  const std::string path = kBadDir + "/missing_mesh.urdf";
  const std::string msg = errorOf([&] { gs::RobotModel::loadUrdf(path); });
  EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;
  EXPECT_NE(msg.find("meshes/no_such_shell.stl"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'shell'"), std::string::npos) << msg;
}

TEST(RobotModel, RejectsLowerAboveUpper) {
  const std::string path = kBadDir + "/lower_above_upper.urdf";
  const std::string msg = errorOf([&] { gs::RobotModel::loadUrdf(path); });
  EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;
  EXPECT_NE(msg.find("'elbow'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lower 1.2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("upper -0.3"), std::string::npos) << msg;
}

TEST(RobotModel, RejectsOtherBadInputWithNamedValues) {
  struct Case {
    std::string xml, expect;
  };
  const std::string inertial =
      R"(<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)";
  const Case cases[] = {
      {twoLink(
           R"(<joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1" effort="0" velocity="1"/></joint>)"),
       "joint 'j': limit effort: expected > 0, got 0"},
      {twoLink(
           R"(<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)"),
       "joint 'j': axis: expected non-zero"},
      {twoLink(R"(<joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>)"),
       "joint 'j': type 'continuous' is not supported"},
      {twoLink(R"(<joint name="j" type="floating"><parent link="a"/><child link="b"/></joint>)"),
       "joint 'j': type 'floating' is not supported"},
      {twoLink(R"(<joint name="j" type="planar"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>)"),
       "joint 'j': type 'planar' is not supported"},
      {twoLink(
           kGoodJoint,
           R"(<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="-0.01" iyz="0" izz="0.01"/></inertial>)"),
       "link 'b': inertia: expected positive definite"},
      {twoLink(kGoodJoint, ""), "link 'b': has no <inertial> but moves (joint 'j'"},
      {twoLink(kGoodJoint), "link 'b': has no <collision> but moves (joint 'j'"},
      {twoLink(kGoodJoint, inertial, R"(<collision><geometry><box size="0.1 0 0.1"/></geometry></collision>)"),
       "link 'b': collision[0]: box size: expected > 0 in every axis, got 0.1 0 0.1"},
      {twoLink(kGoodJoint, inertial,
               R"(<collision><geometry><mesh filename="package://some_pkg/m.stl"/></geometry></collision>)"),
       "package 'some_pkg' not found"},
      {R"(<robot name="r"><link name="a"/><link name="b"/></robot>)", "not a valid URDF"},
  };
  for (const auto& c : cases) {
    const std::string msg = errorOf([&] { gs::RobotModel::parseUrdf(c.xml, "inline.urdf"); });
    EXPECT_EQ(msg.rfind("inline.urdf: ", 0), 0u) << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << msg;
  }
  // Two roots: urdfdom's own diagnostic names both.
  const std::string two_roots = errorOf(
      [] { gs::RobotModel::parseUrdf(R"(<robot name="r"><link name="a"/><link name="b"/></robot>)", "inline.urdf"); });
  EXPECT_NE(two_roots.find("root"), std::string::npos) << two_roots;
}

TEST(RobotModel, ResolvesMeshPathsRelativeToTheUrdfAndReadsPrimitives) {
  const std::string mesh = writeTemp("meshes_shell.stl", "solid s\nendsolid s\n");
  const std::string xml = twoLink(
      R"(<joint name="j" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/><axis xyz="0 0 2"/><limit lower="0" upper="0.5" effort="20" velocity="0.3"/><dynamics damping="0.7" friction="0.2"/></joint>)",
      R"(<inertial><origin xyz="0 0 0.05"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>)",
      R"(<visual><origin xyz="0 0 0.5"/><geometry><mesh filename="meshes_shell.stl" scale="2 2 2"/></geometry><material name="red"><color rgba="1 0 0 1"/></material></visual><collision><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision><collision><geometry><sphere radius="0.02"/></geometry></collision>)");
  const std::string urdf = writeTemp("robot.urdf", xml);
  const auto m = gs::RobotModel::loadUrdf(urdf);
  ASSERT_EQ(m.links.size(), 2u);
  const auto& b = m.links[1];
  ASSERT_EQ(b.visuals.size(), 1u);
  EXPECT_EQ(b.visuals[0].type, gs::Geometry::Type::Mesh);
  EXPECT_EQ(fs::path(b.visuals[0].mesh_path), fs::absolute(fs::path(mesh)).lexically_normal());
  EXPECT_TRUE(b.visuals[0].mesh_scale.isApprox(Eigen::Vector3d(2, 2, 2)));
  EXPECT_TRUE(b.visuals[0].rgba.isApprox(Eigen::Vector4d(1, 0, 0, 1)));
  EXPECT_NEAR(b.visuals[0].origin.translation().z(), 0.5, 1e-12);
  ASSERT_EQ(b.collisions.size(), 2u);
  EXPECT_EQ(b.collisions[0].type, gs::Geometry::Type::Cylinder);
  EXPECT_DOUBLE_EQ(b.collisions[0].radius, 0.05);
  EXPECT_DOUBLE_EQ(b.collisions[0].length, 0.3);
  EXPECT_EQ(b.collisions[1].type, gs::Geometry::Type::Sphere);
  EXPECT_NEAR(b.inertial.origin.translation().z(), 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(b.inertial.inertia(2, 2), 0.03);
  const auto& j = m.joints[0];
  EXPECT_EQ(j.type, gs::JointType::Prismatic);
  EXPECT_NEAR((j.axis - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);  // normalised
  EXPECT_DOUBLE_EQ(j.damping, 0.7);
  EXPECT_DOUBLE_EQ(j.friction, 0.2);
  EXPECT_TRUE(j.origin.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  // rpy yaw of π/2 maps the child x axis onto the parent y axis.
  EXPECT_NEAR((j.origin.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
}

// ---- URDFs as published: package:// meshes, zero-mass frames, <mimic>.

namespace {

const std::string kRosWs = std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/urdf/ros_ws";
const std::string kRosPackage = kRosWs + "/src/graspbench_test_arm";
const std::string kRosArm = kRosPackage + "/urdf/arm7_ros.urdf";

using graspbench_test::RosPackagePath;

/// The mesh files the model's shapes refer to, without repeats.
std::set<fs::path> meshFiles(const gs::RobotModel& m) {
  std::set<fs::path> files;
  for (const auto& link : m.links)
    for (const auto* shapes : {&link.collisions, &link.visuals})
      for (const auto& g : *shapes)
        if (g.type == gs::Geometry::Type::Mesh) files.insert(fs::path(g.mesh_path).lexically_normal());
  return files;
}

const std::set<fs::path> kRosMeshes = {fs::path(kRosPackage + "/meshes/pad.obj").lexically_normal(),
                                       fs::path(kRosPackage + "/meshes/flange.obj").lexically_normal()};

}  // namespace

TEST(RobotModel, PackageUrisResolveThroughPackagePaths) {
  RosPackagePath env(nullptr);
  gs::UrdfLoadOptions o;
  o.package_paths = {kRosWs};
  const auto m = gs::RobotModel::loadUrdf(kRosArm, o);
  EXPECT_EQ(meshFiles(m), kRosMeshes);
  EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
}

TEST(RobotModel, PackageUrisResolveThroughRosPackagePath) {
  // Entries before the right one that hold no such package are passed over; empty entries are ignored.
  const std::string value = "/nonexistent/graspbench::" + kRosWs;
  RosPackagePath env(value.c_str());
  const auto m = gs::RobotModel::loadUrdf(kRosArm);
  EXPECT_EQ(meshFiles(m), kRosMeshes);
  EXPECT_TRUE(m.warnings.empty());
  // Switched off, the variable is not read: the fallback takes over and says so.
  gs::UrdfLoadOptions o;
  o.use_ros_package_path = false;
  EXPECT_EQ(gs::RobotModel::loadUrdf(kRosArm, o).warnings.size(), 1u);
}

TEST(RobotModel, UnknownPackageFallsBackToTheUrdfsFolderAndSaysSoOnce) {
  RosPackagePath env(nullptr);
  testing::internal::CaptureStderr();
  const auto m = gs::RobotModel::loadUrdf(kRosArm);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(meshFiles(m), kRosMeshes);  // package://graspbench_test_arm/... found two folders up, as pybullet finds it
  // Five package:// URIs of one package: one note, on one line.
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("package 'graspbench_test_arm' not found"), std::string::npos) << m.warnings[0];
  EXPECT_NE(m.warnings[0].find("pybullet"), std::string::npos) << m.warnings[0];
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find(m.warnings[0]), std::string::npos) << err;
}

// ROS's convention: a package is the folder holding a package.xml, named by its <name>, not by the folder.
TEST(RobotModel, PackagesAreNamedByTheirPackageXml) {
  RosPackagePath env(nullptr);
  graspbench_test::ScratchDir dir;
  const fs::path pkg = dir / "ws" / "nested" / "folder_name";
  fs::create_directories(pkg / "meshes");
  std::ofstream(pkg / "package.xml")
      << "<package format=\"2\"><!-- <name>not_this</name> -->\n  <name> real_name </name></package>\n";
  std::ofstream(pkg / "meshes" / "m.stl") << "solid m\nendsolid m\n";
  // A package of the same name that sorts first but lies below a CATKIN_IGNORE is not searched.
  fs::create_directories(dir / "ws" / "a_ignored" / "pkg" / "meshes");
  std::ofstream(dir / "ws" / "a_ignored" / "CATKIN_IGNORE") << "";
  std::ofstream(dir / "ws" / "a_ignored" / "pkg" / "package.xml") << "<package><name>real_name</name></package>\n";
  std::ofstream(dir / "ws" / "a_ignored" / "pkg" / "meshes" / "m.stl") << "solid ignored\nendsolid ignored\n";
  // A folder called like the package but without a package.xml is not the package.
  fs::create_directories(dir / "ws" / "real_name" / "meshes");
  std::ofstream(dir / "ws" / "real_name" / "meshes" / "m.stl") << "solid decoy\nendsolid decoy\n";
  auto urdf = [&](const std::string& package) {
    return twoLink(
        kGoodJoint,
        R"(<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)",
        R"(<collision><geometry><mesh filename="package://)" + package + R"(/meshes/m.stl"/></geometry></collision>)");
  };
  gs::UrdfLoadOptions o;
  o.package_paths = {(dir / "ws").string()};
  const auto m = gs::RobotModel::parseUrdf(urdf("real_name"), (dir / "robot.urdf").string(), o);
  EXPECT_EQ(fs::path(m.links[1].collisions[0].mesh_path), (pkg / "meshes" / "m.stl").lexically_normal());
  EXPECT_TRUE(m.warnings.empty());
  // The package's own files only: a missing one is an error naming the package folder, not a fallback.
  const std::string missing = errorOf([&] {
    gs::RobotModel::parseUrdf(
        twoLink(
            kGoodJoint,
            R"(<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)",
            R"(<collision><geometry><mesh filename="package://real_name/meshes/none.stl"/></geometry></collision>)"),
        (dir / "robot.urdf").string(), o);
  });
  EXPECT_NE(missing.find("package 'real_name' is " + pkg.lexically_normal().string()), std::string::npos) << missing;
  // Found nowhere, by neither search: the error lists what was searched and tried.
  const std::string nowhere =
      errorOf([&] { gs::RobotModel::parseUrdf(urdf("no_such_pkg"), (dir / "robot.urdf").string(), o); });
  EXPECT_NE(nowhere.find("package 'no_such_pkg' not found (searched " + (dir / "ws").string()), std::string::npos)
      << nowhere;
  EXPECT_NE(nowhere.find("tried " + (dir / "no_such_pkg/meshes/m.stl").string()), std::string::npos) << nowhere;
}

TEST(RobotModel, ZeroMassFrameLinksMergeIntoTheirParents) {
  gs::UrdfLoadOptions o;
  o.package_paths = {kRosWs};
  const auto m = gs::RobotModel::loadUrdf(kRosArm, o);
  // arm7's 12 links plus a flange, less the two merged frames (flange, tcp).
  EXPECT_EQ(m.links.size(), 11u);
  ASSERT_EQ(m.merged_frames.size(), 2u);
  EXPECT_THROW(m.linkIndex("flange"), std::out_of_range);
  const gs::LinkFrame flange = m.frame("flange"), tcp = m.frame("tcp");
  EXPECT_EQ(m.links[flange.link].name, "link7");
  EXPECT_NEAR((flange.link_from_frame.translation() - Eigen::Vector3d(0, 0, 0.107)).norm(), 0, 1e-12);
  EXPECT_EQ(m.links[tcp.link].name, "hand");
  EXPECT_NEAR((tcp.link_from_frame.translation() - Eigen::Vector3d(0, 0, 0.1034)).norm(), 0, 1e-12);
  EXPECT_THROW(m.frame("no_such_frame"), std::out_of_range);
  // A link's own frame is itself.
  EXPECT_EQ(m.frame("hand").link, m.linkIndex("hand"));
  EXPECT_TRUE(m.frame("hand").link_from_frame.isApprox(Eigen::Isometry3d::Identity()));
  // The merged links' shapes moved to their parents with composed origins: the flange plate 5 mm below the
  // flange frame, in link7; the TCP marker at the TCP, in the hand.
  const auto& link7 = m.links[m.linkIndex("link7")];
  ASSERT_EQ(link7.visuals.size(), 2u);
  EXPECT_NEAR((link7.visuals[1].origin.translation() - Eigen::Vector3d(0, 0, 0.102)).norm(), 0, 1e-12);
  const auto& hand = m.links[m.linkIndex("hand")];
  ASSERT_EQ(hand.visuals.size(), 2u);
  EXPECT_EQ(hand.visuals[1].type, gs::Geometry::Type::Sphere);
  EXPECT_NEAR((hand.visuals[1].origin.translation() - Eigen::Vector3d(0, 0, 0.1034)).norm(), 0, 1e-12);
  // The hand's joint now hangs from link7 with the flange's offset composed in: the same pose as arm7's.
  const auto& hand_joint = m.joints[m.jointIndex("hand_joint")];
  EXPECT_EQ(m.links[hand_joint.parent_link].name, "link7");
  EXPECT_TRUE(hand_joint.origin.isApprox(arm7().joints[arm7().jointIndex("hand_joint")].origin, 1e-12));
  EXPECT_NEAR(m.totalMass(), arm7().totalMass(), 1e-12);
}

TEST(RobotModel, MimicIsReadAndCheckedAndMasslessMovingLinksStayErrors) {
  gs::UrdfLoadOptions o;
  o.package_paths = {kRosWs};
  const auto m = gs::RobotModel::loadUrdf(kRosArm, o);
  const auto& right = m.joints[m.jointIndex("finger_joint_right")];
  ASSERT_TRUE(right.mimic.has_value());
  EXPECT_EQ(right.mimic->joint, m.jointIndex("finger_joint_left"));
  EXPECT_DOUBLE_EQ(right.mimic->multiplier, 1.0);
  EXPECT_DOUBLE_EQ(right.mimic->offset, 0.0);
  EXPECT_FALSE(m.joints[m.jointIndex("finger_joint_left")].mimic.has_value());

  const std::string three =
      R"(<robot name="three"><link name="a"/>
         <link name="b"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial><collision><geometry><sphere radius="0.01"/></geometry></collision></link>
         <link name="c"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial><collision><geometry><sphere radius="0.01"/></geometry></collision></link>
         <joint name="jb" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="10" velocity="1"/></joint>
         <joint name="jc" type="prismatic"><parent link="a"/><child link="c"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="10" velocity="1"/>MIMIC</joint></robot>)";
  auto with = [&](const std::string& mimic) { return std::regex_replace(three, std::regex("MIMIC"), mimic); };
  EXPECT_NE(errorOf([&] {
              gs::RobotModel::parseUrdf(with(R"(<mimic joint="nope"/>)"), "m.urdf");
            }).find("joint 'jc': mimic: joint 'nope' not found"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              gs::RobotModel::parseUrdf(with(R"(<mimic joint="jb" multiplier="0"/>)"), "m.urdf");
            }).find("expected a finite non-zero multiplier"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              gs::RobotModel::parseUrdf(with(R"(<mimic joint="jc"/>)"), "m.urdf");
            }).find("expected another movable joint"),
            std::string::npos);
  const auto ok = gs::RobotModel::parseUrdf(with(R"(<mimic joint="jb" multiplier="2" offset="0.001"/>)"), "m.urdf");
  EXPECT_DOUBLE_EQ(ok.joints[ok.jointIndex("jc")].mimic->multiplier, 2.0);
  EXPECT_DOUBLE_EQ(ok.joints[ok.jointIndex("jc")].mimic->offset, 0.001);

  // Only a fixed joint may carry a massless link: on a movable joint a zero mass stays an error.
  const std::string err = errorOf([&] {
    gs::RobotModel::parseUrdf(
        twoLink(kGoodJoint,
                R"(<inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>)",
                R"(<collision><geometry><sphere radius="0.01"/></geometry></collision>)"),
        "z.urdf");
  });
  EXPECT_NE(err.find("z.urdf: link 'b': inertial mass: expected > 0, got 0: joint 'j' moves it"), std::string::npos)
      << err;
}
