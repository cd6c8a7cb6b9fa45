#pragma once
// The checks the arm's grasp execution (grasp_execution.cpp) and the free gripper (free_gripper.cpp) share:
// before closing, closing under the force limit, and keeping the object through the lift, the hold and the
// arm's optional shake. One implementation, so that a datagen label and a trial judge a grasp by the same rules.

#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "graspbench/sim/failure_reason.hpp"
#include "graspbench/sim/grasp_execution.hpp"
#include "graspbench/sim/world.hpp"

namespace graspbench::sim::detail {

struct GraspFailure {
  FailureReason reason;
  std::string detail;
};

/// Watches one grasp of object `target` in `world` by GripOptions; keeps the state the checks need (where
/// the object started, how long contact has been lost, where it sat relative to the TCP when the hold began).
class GraspWatch {
 public:
  GraspWatch(TrialWorld& world, int target, const GripOptions& options);

  /// Before closing: only the fingers may touch the target (else CollisionOnApproach, "the `hitter` hit the
  /// object"), and it may not move more than shove_tolerance from where it was when the watch was made.
  std::optional<GraspFailure> approach(const std::string& hitter) const;
  /// Closes the fingers at close_speed pushing with min(grip_force, the gripper's force limit) until they rest,
  /// then holds with that force. PhysicsUnstable if the world blew up, NoContact without force contact on both
  /// fingers (`after_close` is set either way once the fingers have closed).
  std::optional<GraspFailure> close(FingerContact& after_close);
  /// During the lift and the hold: finger contact lost for longer than contact_loss_grace fails with `reason`.
  std::optional<GraspFailure> contact(FailureReason reason);
  /// After the lift: whether the object is clear of the table by `clearance` and touches it no more; from here
  /// on hold() measures slip against the object's place relative to the TCP now.
  bool startHold();
  /// Each step of the hold: contact kept, the object not slid by more than hold_slip_tolerance relative to the
  /// TCP and not back down at the table.
  std::optional<GraspFailure> hold();
  /// Before the shake: from here on shake() measures slip against the object's place in the TCP's frame now
  /// (the shake turns the TCP, so the world-frame offset that hold() compares would turn with it).
  void startShake();
  /// Each step of the shake: contact kept (contact_loss_grace), the object not slid by more than
  /// hold_slip_tolerance in the TCP's frame and not down at the table; each failure is DroppedDuringShake.
  std::optional<GraspFailure> shake();

 private:
  TrialWorld& world_;
  int target_;
  const GripOptions& o_;
  Eigen::Vector3d object_start_;
  Eigen::Vector3d tcp_to_object_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d object_in_tcp_ = Eigen::Vector3d::Zero();  ///< object centre in the TCP frame at startShake()
  double lost_for_ = 0;
};

}  // namespace graspbench::sim::detail
