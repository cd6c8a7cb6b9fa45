#pragma once
/// \file gripper_model.hpp
/// The parallel-jaw gripper as the harness sees it, read from the robot's URDF when the scene loads: the
/// stroke from the finger joints' limits, the force limit from their effort, the pads from the fingers'
/// collision shapes and the hand's footprint from the collision shapes of the link the fingers hang from.
/// Every consumer (execution, the free gripper of datagen, the geometric planner, rectangle -> pose, the
/// baselines and the CLI's checks) takes its numbers from here (docs/bring-your-own.md).
///
/// Conventions: metres and newtons; "TCP frame" is the scene's tcp_link frame with z along the approach and
/// y along the closing line (GraspPose::orientation()). Lengths are rounded to 1 µm, the precision URDFs are
/// written in, so that composing frames does not leave 1e-17 m residues in the numbers.

#include <array>
#include <string>

#include "graspbench/sim/robot_model.hpp"

namespace graspbench::sim {

struct RobotSettings;

struct GripperModel {
  std::array<std::string, 2> finger_joint_names;  ///< as in the scene's robot.finger_joints (left, right)
  std::array<int, 2> finger_joints{-1, -1};       ///< indices into RobotModel::joints
  /// The finger whose joint has a `<mimic>` on the other (0 or 1); -1 when both are driven on their own.
  int mimic_follower = -1;
  double mimic_multiplier = 1;  ///< q(follower) = multiplier · q(driver) + offset
  double mimic_offset = 0;      ///< m

  double min_opening = 0;       ///< m between the pads' inner faces with both fingers at their lower limits
  double max_opening = 0;       ///< m between them at the upper limits: the stroke
  double closed_gap = 0;        ///< m between them at q = 0 (opening = closed_gap + q_left + q_right)
  double max_force = 0;         ///< N per finger: the smaller of the two joints' efforts
  double max_finger_speed = 0;  ///< m/s per finger: the smaller of the two joints' velocity limits

  /// The pad: each finger's collision shape that reaches farthest along the approach.
  double pad_thickness = 0;  ///< m, along the closing line, from its inner face outwards
  double pad_length = 0;     ///< m, across the closing line (the jaw's width; a grasp rectangle's height)
  double pad_height = 0;     ///< m, along the approach
  double pad_reach = 0;      ///< m the pad tips reach beyond the TCP along the approach

  /// The hand: the collision shapes of the link both finger joints hang from (all 0 when that link has none,
  /// or the fingers hang from different links; the hand checks are then skipped).
  double hand_standoff = 0;  ///< m from the TCP back to the hand's underside (against the approach)
  double hand_length = 0;    ///< m, the hand's extent across the closing line
  double hand_width = 0;     ///< m, its extent along the closing line

  /// Builds the model for `settings.finger_joints` and `settings.tcp_link` of `robot`. Throws
  /// std::runtime_error naming the URDF and the joints when the harness cannot drive the gripper: a finger
  /// joint that is not prismatic (a revolute finger linkage), the two not closing along one line through the
  /// TCP frame's y axis, a `<mimic>` that couples a finger to anything but the other finger, pads that
  /// overlap, or a finger without collision shapes.
  static GripperModel fromRobot(const RobotModel& robot, const RobotSettings& settings);
};

}  // namespace graspbench::sim
