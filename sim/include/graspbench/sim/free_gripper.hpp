#pragma once
// A free-floating copy of the scene robot's gripper, for testing grasp candidates physically without the
// arm (data generation): the hand is mounted on a single prismatic joint along the grasp's approach axis,
// so it can descend, close with its force-limited fingers, lift and hold exactly like the arm's hand does,
// but with no IK and no arm collisions: about 1400 steps at 240 Hz (5.7 simulated seconds, most of them the
// 3 s hold) for a grasp that holds, a few hundred for one that fails on the way down or on closing.

#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspbench/sim/grasp_execution.hpp"
#include "graspbench/sim/grasp_planner.hpp"
#include "graspbench/sim/scene.hpp"
#include "graspbench/sim/world.hpp"

namespace graspbench::sim {

/// An object as it lies on the table: which asset, and its mesh-COM frame in the world.
struct ObjectState {
  int asset_index = -1;                                    ///< index into Scene::objects
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< world <- mesh-COM frame (TrialWorld::objectPose)
};
/// The objects of a settled world that have not been removed (TrialWorld::removeObject), in world order;
/// an index into this list is not a world index once objects were removed.
std::vector<ObjectState> objectStates(const TrialWorld& world);

/// The free hand's test: GripOptions (as the arm's, so labels and trials agree; lift_height is along −approach)
/// and the hand's own motions.
struct FreeGripperOptions : GripOptions {
  double start_distance = 0.08;  ///< m behind the grasp along the approach where the hand starts, open
  double approach_speed =
      0.20;  ///< m/s while descending (cosine profile lasting 1.5 × distance / speed: peak ≈ 1.05 × speed)
  double lift_speed = 0.20;        ///< m/s (same profile as the descent: no jerk on the held object)
  double stall_tolerance = 0.005;  ///< m the hand may lag its commanded descent before it counts as blocked
  double settle_time = 0.5;        ///< s allowed for the hand to come to rest after each move
};

struct FreeGripperResult {
  bool success = false;
  FailureReason reason = FailureReason::None;  ///< CollisionOnApproach, NoContact, SlippedDuringHold, PhysicsUnstable
  std::string detail;                          ///< a sentence on what happened
  FingerContact after_close, after_hold;
  double sim_seconds = 0;  ///< simulated time of the whole test
  double object_rise = 0;  ///< m the target's centre rose (world z) by the end of the hold; 0 on failure
};

/// Built once per scene (finds the hand: the subtree of the robot that holds both finger joints and the
/// TCP link); test() is const and thread-safe, each call builds its own small world.
///
/// The hand model: a fixed root link "gripper_mount" whose frame is the TCP frame at the start, a prismatic
/// joint "approach" along the TCP's z axis (±0.5 m, 300 N, 1 m/s; q = 0 at the start, q = start_distance
/// at the grasp), then a copy of the robot's links below the lowest common ancestor of the finger joints
/// (arm7: "hand", its fingers and the "tcp" frame) with their inertials, collisions and joints. TrialWorld
/// builds it with the arm's finger friction, pads and motors. Failures mirror executeGrasp(): a non-finger
/// link touching the target or the target shoved more than shove_tolerance before closing, or the hand
/// stopped short of the grasp (on the object, the table or another object) is CollisionOnApproach.
class FreeGripper {
 public:
  /// Throws std::invalid_argument naming the scene file when the robot has no such hand subtree.
  explicit FreeGripper(const Scene& scene);
  ~FreeGripper();
  FreeGripper(FreeGripper&&) noexcept;
  /// Places `objects` as given (zero velocity) on the scene's table, puts the open hand `start_distance`
  /// behind `grasp`, then descends, closes, lifts and holds. Success needs force contact on both fingers
  /// with object `target` after closing, the object lifted clear of the table, and contact and a stable
  /// grip for the whole hold. Deterministic: the same arguments give the same result bit for bit.
  /// `target` indexes `objects`. Throws std::out_of_range for a bad target or asset index and
  /// std::invalid_argument for options out of range (the message names the option and its value); a grasp
  /// pose that is not finite is a CollisionOnApproach result, not an exception.
  FreeGripperResult test(const std::vector<ObjectState>& objects, int target, const GraspPose& grasp,
                         const FreeGripperOptions& options = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// GraspCandidateOptions and geometricGraspCandidates() are declared in grasp_planner.hpp (included above).

}  // namespace graspbench::sim
