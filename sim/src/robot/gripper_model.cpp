#include "graspbench/sim/gripper_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "graspbench/sim/mesh.hpp"
#include "graspbench/sim/scene.hpp"

namespace graspbench::sim {
namespace {

/// Lengths to 1 µm: URDFs are written to that precision, and composed frames leave residues below it.
double micrometres(double metres) { return std::round(metres * 1e6) / 1e6; }

std::string jointKind(JointType t) {
  switch (t) {
    case JointType::Fixed:
      return "fixed";
    case JointType::Revolute:
      return "revolute";
    case JointType::Prismatic:
      return "prismatic";
  }
  return "?";
}

/// Every link's frame in the root frame with all joints at q = 0.
std::vector<Eigen::Isometry3d> zeroPoses(const RobotModel& m) {
  std::vector<Eigen::Isometry3d> poses(m.links.size(), Eigen::Isometry3d::Identity());
  for (const Joint& j : m.joints) poses[j.child_link] = poses[j.parent_link] * j.origin;
  return poses;
}

/// Points that bound a shape (a box's corners; a cylinder's or sphere's bounding box; a mesh's vertices), in
/// the frame `frame_from_link` maps link coordinates to.
std::vector<Eigen::Vector3d> boundingPoints(const Geometry& g, const Eigen::Isometry3d& frame_from_link) {
  std::vector<Eigen::Vector3d> local;
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  switch (g.type) {
    case Geometry::Type::Box:
      half = 0.5 * g.box_size;
      break;
    case Geometry::Type::Cylinder:
      half = Eigen::Vector3d(g.radius, g.radius, 0.5 * g.length);
      break;
    case Geometry::Type::Sphere:
      half = Eigen::Vector3d::Constant(g.radius);
      break;
    case Geometry::Type::Mesh:
      for (const auto& v : loadMesh(g.mesh_path, 1.0).vertices) local.push_back(v.cwiseProduct(g.mesh_scale));
      break;
  }
  if (g.type != Geometry::Type::Mesh)
    for (int c = 0; c < 8; ++c)
      local.emplace_back((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(), (c & 4 ? 1 : -1) * half.z());
  std::vector<Eigen::Vector3d> out;
  out.reserve(local.size());
  for (const auto& p : local) out.push_back(frame_from_link * (g.origin * p));
  return out;
}

/// Throws std::runtime_error("<where>: <what>"): each problem of one gripper, prefixed with its URDF and joints.
struct GripperError {
  std::string where;
  [[noreturn]] void operator()(const std::string& what) const { throw std::runtime_error(where + ": " + what); }
};

/// The two finger joints, left then right.
using FingerJoints = std::array<const Joint*, 2>;

/// The links' frames with all joints at q = 0, in the model's root frame and in the TCP frame.
struct ZeroPosture {
  std::vector<Eigen::Isometry3d> root_from;  ///< per link: root frame <- link frame
  Eigen::Isometry3d tcp_from_root = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d tcpFromLink(int link) const { return tcp_from_root * root_from[link]; }
};

/// The scene's finger joints in the model, checked: two distinct prismatic joints, and a `<mimic>` only from one
/// onto the other. Fills `g`'s finger joints and its mimic fields.
FingerJoints readFingerJoints(const RobotModel& m, const RobotSettings& rs, const GripperError& fail, GripperModel& g) {
  for (int f = 0; f < 2; ++f) {
    g.finger_joint_names[f] = rs.finger_joints[f];
    try {
      g.finger_joints[f] = m.jointIndex(rs.finger_joints[f]);
    } catch (const std::out_of_range&) {
      fail("no joint '" + rs.finger_joints[f] + "'");
    }
  }
  const FingerJoints finger = {&m.joints[g.finger_joints[0]], &m.joints[g.finger_joints[1]]};
  if (g.finger_joints[0] == g.finger_joints[1]) fail("the two finger joints are the same joint");
  if (finger[0]->type != JointType::Prismatic || finger[1]->type != JointType::Prismatic)
    fail("joint '" + finger[0]->name + "' is " + jointKind(finger[0]->type) + " and joint '" + finger[1]->name +
         "' is " + jointKind(finger[1]->type) +
         ": the harness drives a parallel-jaw gripper, two prismatic finger joints closing along one line; a "
         "revolute finger linkage cannot be driven (model its fingers as prismatic joints)");
  for (int f = 0; f < 2; ++f) {
    const Joint& j = *finger[f];
    if (!j.mimic) continue;
    if (j.mimic->joint != g.finger_joints[1 - f])
      fail("joint '" + j.name + "' mimics joint '" + m.joints[j.mimic->joint].name +
           "'; a finger may only mimic the other finger ('" + finger[1 - f]->name + "')");
    if (g.mimic_follower >= 0) fail("joints '" + finger[0]->name + "' and '" + finger[1]->name + "' mimic each other");
    g.mimic_follower = f;
    g.mimic_multiplier = j.mimic->multiplier;
    g.mimic_offset = j.mimic->offset;
    if (!(g.mimic_multiplier > 0))
      fail("joint '" + j.name + "': mimic multiplier: expected > 0 (both fingers open together)");
  }
  for (const Joint& j : m.joints)
    if (j.mimic && &j != finger[0] && &j != finger[1])
      fail("joint '" + j.name + "' has a <mimic>; only the finger joints may mimic (the other finger)");
  return finger;
}

/// The TCP frame at q = 0, and every link in it.
ZeroPosture zeroPosture(const RobotModel& m, const std::string& tcp_link, const GripperError& fail) {
  const LinkFrame tcp = [&] {
    try {
      return m.frame(tcp_link);
    } catch (const std::out_of_range&) {
      fail("no TCP link or frame '" + tcp_link + "'");
    }
    return LinkFrame{};
  }();
  ZeroPosture zero;
  zero.root_from = zeroPoses(m);
  zero.tcp_from_root = (zero.root_from[tcp.link] * tcp.link_from_frame).inverse();
  return zero;
}

/// Each finger's opening direction (its joint axis) in the TCP frame, checked: opposite, along the TCP's y axis.
std::array<Eigen::Vector3d, 2> fingerAxes(const FingerJoints& finger, const ZeroPosture& zero,
                                          const std::string& tcp_link, const GripperError& fail) {
  std::array<Eigen::Vector3d, 2> axis;
  for (int f = 0; f < 2; ++f)
    axis[f] =
        (zero.tcp_from_root.linear() * zero.root_from[finger[f]->child_link].linear() * finger[f]->axis).normalized();
  if (axis[0].dot(axis[1]) > -0.9999)
    fail("the finger joints' axes are not opposite (their directions in the TCP frame: " + [&] {
      std::ostringstream s;
      s << axis[0].transpose() << " and " << axis[1].transpose();
      return s.str();
    }() + "); the fingers of a parallel-jaw gripper close toward each other along one line");
  if (std::abs(axis[0].z()) > 1e-3 || std::abs(axis[0].y()) < 0.9999)
    fail("the fingers do not close along the TCP frame's y axis (tcp_link '" + tcp_link +
         "': z must point along the approach and y along the closing line)");
  return axis;
}

/// The bounding points, in the TCP frame, of a finger link's pad: its collision shape reaching farthest along the
/// approach (+z in the TCP frame); the first of shapes within 1 nm of each other.
std::vector<Eigen::Vector3d> padPoints(const Link& link, const Eigen::Isometry3d& tcp_from_link) {
  std::vector<Eigen::Vector3d> pad;
  double best = -std::numeric_limits<double>::infinity();
  for (const Geometry& shape : link.collisions) {
    auto points = boundingPoints(shape, tcp_from_link);
    double tip = -std::numeric_limits<double>::infinity();
    for (const auto& p : points) tip = std::max(tip, p.z());
    if (tip > best + 1e-9) {
      best = tip;
      pad = std::move(points);
    }
  }
  return pad;
}

/// The pads' gap at q = 0, thickness, length, height and reach, from each finger's pad.
void measurePads(const RobotModel& m, const FingerJoints& finger, const std::array<Eigen::Vector3d, 2>& axis,
                 const ZeroPosture& zero, const GripperError& fail, GripperModel& g) {
  double inner[2], outer[2], length_lo = 1e9, length_hi = -1e9, height_lo = 1e9, reach = -1e9;
  for (int f = 0; f < 2; ++f) {
    const Link& link = m.links[finger[f]->child_link];
    if (link.collisions.empty())
      fail("link '" + link.name + "' of joint '" + finger[f]->name + "' has no collision shape");
    const std::vector<Eigen::Vector3d> pad = padPoints(link, zero.tcpFromLink(finger[f]->child_link));
    inner[f] = 1e9;
    outer[f] = -1e9;
    double lo = 1e9, hi = -1e9, zlo = 1e9, zhi = -1e9;
    for (const auto& p : pad) {
      inner[f] = std::min(inner[f], p.dot(axis[f]));
      outer[f] = std::max(outer[f], p.dot(axis[f]));
      lo = std::min(lo, p.x());
      hi = std::max(hi, p.x());
      zlo = std::min(zlo, p.z());
      zhi = std::max(zhi, p.z());
    }
    length_lo = std::min(length_lo, lo);
    length_hi = std::max(length_hi, hi);
    height_lo = std::min(height_lo, zlo);
    reach = std::max(reach, zhi);
  }
  g.closed_gap = micrometres(inner[0] + inner[1]);
  if (g.closed_gap < 0)
    fail("the pads overlap by " + std::to_string(-g.closed_gap) + " m at q = 0 (their inner faces must not cross)");
  g.pad_thickness = micrometres(std::min(outer[0] - inner[0], outer[1] - inner[1]));
  g.pad_length = micrometres(length_hi - length_lo);
  g.pad_height = micrometres(reach - height_lo);
  g.pad_reach = micrometres(reach);
}

/// The stroke from the finger joints' limits (needs closed_gap and the mimic fields), their force and speed.
void measureStroke(const FingerJoints& finger, const GripperError& fail, GripperModel& g) {
  // The follower of a mimic pair goes where the driver takes it, within its own limits.
  double lower[2] = {finger[0]->lower, finger[1]->lower}, upper[2] = {finger[0]->upper, finger[1]->upper};
  if (g.mimic_follower >= 0) {
    const int fo = g.mimic_follower, dr = 1 - fo;
    lower[fo] = std::clamp(g.mimic_multiplier * lower[dr] + g.mimic_offset, finger[fo]->lower, finger[fo]->upper);
    upper[fo] = std::clamp(g.mimic_multiplier * upper[dr] + g.mimic_offset, finger[fo]->lower, finger[fo]->upper);
  }
  g.min_opening = micrometres(g.closed_gap + lower[0] + lower[1]);
  g.max_opening = micrometres(g.closed_gap + upper[0] + upper[1]);
  if (g.min_opening < 0)
    fail("the pads cross each other at the fingers' lower limits (opening " + std::to_string(g.min_opening) + " m)");
  if (!(g.max_opening > g.min_opening)) fail("the stroke is empty (the finger joints' limits allow no opening)");
  g.max_force = std::min(finger[0]->effort, finger[1]->effort);
  g.max_finger_speed = std::min(finger[0]->velocity, finger[1]->velocity);
}

/// The hand: the link both fingers hang from (their parents must be one link for the hand to be one body).
void measureHand(const RobotModel& m, const FingerJoints& finger, const ZeroPosture& zero, GripperModel& g) {
  if (finger[0]->parent_link != finger[1]->parent_link) return;
  const Link& hand = m.links[finger[0]->parent_link];
  const Eigen::Isometry3d tcp_from_hand = zero.tcpFromLink(finger[0]->parent_link);
  double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9, z_hi = -1e9;
  for (const Geometry& shape : hand.collisions)
    for (const auto& p : boundingPoints(shape, tcp_from_hand)) {
      x_lo = std::min(x_lo, p.x());
      x_hi = std::max(x_hi, p.x());
      y_lo = std::min(y_lo, p.y());
      y_hi = std::max(y_hi, p.y());
      z_hi = std::max(z_hi, p.z());
    }
  if (!hand.collisions.empty()) {
    g.hand_standoff = micrometres(-z_hi);
    g.hand_length = micrometres(x_hi - x_lo);
    g.hand_width = micrometres(y_hi - y_lo);
  }
}

}  // namespace

GripperModel GripperModel::fromRobot(const RobotModel& m, const RobotSettings& rs) {
  const GripperError fail{m.source_path + ": gripper (robot.finger_joints '" + rs.finger_joints.at(0) + "', '" +
                          rs.finger_joints.at(1) + "')"};
  GripperModel g;
  const FingerJoints finger = readFingerJoints(m, rs, fail, g);
  const ZeroPosture zero = zeroPosture(m, rs.tcp_link, fail);
  const std::array<Eigen::Vector3d, 2> axis = fingerAxes(finger, zero, rs.tcp_link, fail);
  measurePads(m, finger, axis, zero, fail, g);
  measureStroke(finger, fail, g);
  measureHand(m, finger, zero, g);
  return g;
}

}  // namespace graspbench::sim
