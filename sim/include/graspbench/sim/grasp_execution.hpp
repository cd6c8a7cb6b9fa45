#pragma once
// Executing one parallel-jaw grasp with the arm: pre-grasp, descend, force-limited close, lift, hold, (an
// optional shake,) carry the object out of the workspace — and scoring it as the paper's robot experiment does.
// The grasp (GraspPose) and the geometric planner are in grasp_planner.hpp, included here.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspbench/sim/failure_reason.hpp"
#include "graspbench/sim/grasp_planner.hpp"
#include "graspbench/sim/world.hpp"

namespace graspbench::sim {

/// What the arm's execution (ExecutionOptions) and the free gripper of datagen (FreeGripperOptions) share: how
/// the fingers close and what counts as contact, a lift and a hold, so that both judge a grasp alike.
struct GripOptions {
  double grip_force = 70.0;   ///< N per finger while closing and holding (capped at GripperModel::max_force)
  double close_speed = 0.05;  ///< m/s per finger while closing
  /// s allowed for the fingers to close and settle; closing ends earlier, once both fingers have stood still
  /// (below close_rest_speed) for close_rest_time, since nothing changes after that.
  double close_time = 1.0;
  double close_rest_speed = 0.002;       ///< m/s per finger
  double close_rest_time = 0.05;         ///< s
  double contact_force_threshold = 1.0;  ///< N, per finger, for "force contact"
  double lift_height = 0.20;             ///< m lifted after closing
  double hold_time = 3.0;                ///< s held in the air with contact kept
  double clearance = 0.01;               ///< m between the object's lowest point and the table to count as lifted
  double hold_slip_tolerance = 0.05;     ///< m the object's centre may move relative to the TCP during the hold
  double contact_loss_grace = 0.1;       ///< s contact may drop (solver chatter) before it counts as lost
  double shove_tolerance = 0.02;         ///< m the object may be pushed before closing without failing the approach
};

/// The optional shake after the hold (off by default: the paper's protocol has none), a robustness check in
/// the spirit of the shaking and perturbation labels of GQ-CNN and ACRONYM: the arm moves the TCP, holding the
/// object, through a scripted sequence of three segments: a translation along the approach axis (vertical for a
/// top-down grasp), one along the jaw axis (along the pads, normal to the closing direction), and a rotation
/// about the closing axis through the TCP. Each is `cycles` raised-cosine excursions d(t) = ±A·(1 − cos 2πft),
/// alternately to the + and the − side, so each starts and ends at rest on the hold pose and goes 2A out; peak
/// speed 2πf·A, peak acceleration (2πf)²·A. The defaults: A = 4 cm at 1.25 Hz (0.31 m/s, 2.47 m/s²) and
/// 0.15 rad at 0.75 Hz (0.71 rad/s, 3.33 rad/s²). No segment runs along the closing direction: the pads push
/// the object there rather than hold it by friction. Every pose is solved with IK before anything is simulated;
/// where a segment would take a joint past ExecutionOptions' joint speed or acceleration bound, that segment's
/// frequency is lowered until it does not (ShakeSegment::frequency).
struct ShakeOptions {
  bool enabled = false;
  double translation_amplitude = 0.04;  ///< A of the approach and jaw segments, m
  double translation_frequency = 1.25;  ///< f of the approach and jaw segments, Hz
  double rotation_amplitude = 0.15;     ///< A of the rotation about the closing axis, rad
  double rotation_frequency = 0.75;     ///< its f, Hz
  int cycles = 2;                       ///< excursions per segment (> 0; even: as many to each side)
  int knots_per_cycle = 48;             ///< IK solutions per cycle; joint targets are interpolated between them
};

/// The arm's grasp: GripOptions and the arm's motions.
struct ExecutionOptions : GripOptions {
  double pregrasp_distance = 0.10;  ///< m behind the grasp along the approach
  /// Free moves and straight-line moves use a cosine (half-sine velocity) time scaling whose duration is the least
  /// that keeps every joint within these bounds (docs/trials.md compares them with a Panda's published limits).
  double joint_velocity_scale = 0.95;   ///< peak joint speed as a fraction of each joint's URDF velocity limit
  double joint_acceleration = 7.5;      ///< rad/s², peak joint acceleration of every arm joint (the Panda's least)
  double cartesian_speed = 0.25;        ///< m/s, peak TCP speed of the descent and the lift
  double cartesian_acceleration = 1.5;  ///< m/s², peak TCP acceleration of the descent and the lift
  double waypoint_spacing = 0.01;       ///< m between IK waypoints of straight-line moves
  double removal_margin = 0.10;         ///< m beyond the workspace's +y boundary where the object is carried
  double settle_time = 1.0;             ///< s allowed for the arm to converge on a waypoint
  double tracking_tolerance = 0.02;     ///< rad, joint error at which a free move counts as arrived
  IkOptions ik;                         ///< for every waypoint
  ShakeOptions shake;                   ///< off by default
};

/// One segment of the shake as commanded and as the held object followed it.
struct ShakeSegment {
  std::string axis;      ///< "approach", "jaw" (translations) or "rotation" (about the closing axis)
  double amplitude = 0;  ///< A commanded, m or rad
  double frequency = 0;  ///< Hz commanded (ShakeOptions' unless the joint bounds lowered it)
  /// (The axis is fixed at the hold pose, in the world: the approach and jaw axes and the closing axis then.)
  double peak_acceleration = 0;  ///< (2πf)²·A commanded, m/s² or rad/s²
  /// Measured on the TCP: its largest displacement from the hold pose along the axis (m) or rotation about it
  /// (rad); commanded: 2A. The arm's tracking error is the difference.
  double tcp_peak_displacement = 0;
  /// Measured on the held object: its largest displacement from where it was when the segment began, along
  /// the segment's axis (m) or as a rotation about it (rad); commanded: 2A.
  double object_peak_displacement = 0;
  /// Measured: the amplitude of the object's motion at the shake's frequency (its displacement projected on
  /// cos 2πft over the segment) times (2πf)², m/s² or rad/s²: the acceleration it was shaken with.
  double object_acceleration = 0;
};

struct ExecutionReport {
  bool success = false;
  FailureReason reason = FailureReason::None;
  std::string detail;         ///< a sentence on what happened
  FingerContact after_close;  ///< forces once the fingers settled
  FingerContact after_hold;   ///< forces at the end of the hold
  FingerContact after_removal;
  FingerContact after_shake;  ///< forces at the end of the shake (zero without one)
  bool contact = false, lifted = false, held = false, removed = false;
  bool shaken = false;  ///< held through the shake (ShakeOptions::enabled only)
  /// The shake's segments that ran to their end (empty without a shake; the one the object was lost in is
  /// named in `detail`).
  std::vector<ShakeSegment> shake;
  double max_ik_position_error = 0;  ///< m, over the planned waypoints
  /// Simulated seconds per stage: approach (to pre-grasp and descent), close, lift+hold, removal, shake.
  double sim_approach = 0, sim_close = 0, sim_hold = 0, sim_removal = 0, sim_shake = 0;
};

/// Steps `world` while the fingers close, for at most `max_seconds`, ending once both fingers have stood still
/// (slower than `rest_speed`, m/s) for `rest_time` after they first moved: after that nothing changes but the
/// clock. Returns false as soon as the world is unstable.
bool stepWhileFingersClose(TrialWorld& world, double max_seconds, double rest_speed, double rest_time);

/// Plans the waypoints with IK (fails fast with Unreachable) and executes the grasp on object `target`.
/// Checks world.unstable() throughout; never throws for physics trouble. With options.shake.enabled the shake
/// runs between the hold and the removal; losing the object there is DroppedDuringShake. Throws
/// std::invalid_argument for shake options out of range (non-positive amplitudes, frequencies, cycles, knots).
ExecutionReport executeGrasp(TrialWorld& world, int target, const GraspPose& grasp,
                             const ExecutionOptions& options = {});

}  // namespace graspbench::sim
