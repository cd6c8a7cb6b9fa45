#include "grasp_watch.hpp"

#include <algorithm>

namespace graspbench::sim::detail {

GraspWatch::GraspWatch(TrialWorld& world, int target, const GripOptions& options)
    : world_(world), target_(target), o_(options), object_start_(world.objectPose(target).translation()) {}

std::optional<GraspFailure> GraspWatch::approach(const std::string& hitter) const {
  if (world_.robotTouches(target_, false))
    return GraspFailure{FailureReason::CollisionOnApproach, "the " + hitter + " hit the object"};
  if ((world_.objectPose(target_).translation() - object_start_).norm() > o_.shove_tolerance)
    return GraspFailure{FailureReason::CollisionOnApproach, "the object was pushed before the fingers closed"};
  return std::nullopt;
}

std::optional<GraspFailure> GraspWatch::close(FingerContact& after_close) {
  Robot& robot = world_.robot();
  // The URDF's finger effort is the hardware limit; the option may ask for less, never more.
  const double force = std::min(o_.grip_force, robot.gripper().max_force);
  robot.closeFingers(force, o_.close_speed);
  if (!stepWhileFingersClose(world_, o_.close_time, o_.close_rest_speed, o_.close_rest_time))
    return GraspFailure{FailureReason::PhysicsUnstable, "non-finite or absurd velocities"};
  robot.holdFingersWithForce(force);
  after_close = world_.fingerContact(target_);
  if (!after_close.both(o_.contact_force_threshold))
    return GraspFailure{FailureReason::NoContact, "after closing the fingers press with " +
                                                      std::to_string(after_close.left_n) + " N and " +
                                                      std::to_string(after_close.right_n) + " N"};
  return std::nullopt;
}

std::optional<GraspFailure> GraspWatch::contact(FailureReason reason) {
  if (world_.fingerContact(target_).both(o_.contact_force_threshold))
    lost_for_ = 0;
  else
    lost_for_ += world_.scene().physics.timestep;
  if (lost_for_ > o_.contact_loss_grace) return GraspFailure{reason, "finger contact lost"};
  return std::nullopt;
}

bool GraspWatch::startHold() {
  const double table_top = world_.scene().table.topZ();
  const bool lifted = world_.objectBottomZ(target_) > table_top + o_.clearance && !world_.onTable(target_);
  tcp_to_object_ = world_.objectPose(target_).translation() - world_.robot().tcpPose().translation();
  return lifted;
}

std::optional<GraspFailure> GraspWatch::hold() {
  if (auto f = contact(FailureReason::SlippedDuringHold)) return f;
  // Pivoting a little about the pads is still holding; sliding through them or touching down is not.
  const Eigen::Vector3d now = world_.objectPose(target_).translation() - world_.robot().tcpPose().translation();
  if ((now - tcp_to_object_).norm() > o_.hold_slip_tolerance)
    return GraspFailure{FailureReason::SlippedDuringHold, "the object slid in the gripper"};
  if (world_.objectBottomZ(target_) < world_.scene().table.topZ() + o_.clearance)
    return GraspFailure{FailureReason::SlippedDuringHold, "the object came back down to the table"};
  return std::nullopt;
}

void GraspWatch::startShake() {
  object_in_tcp_ = world_.robot().tcpPose().inverse() * world_.objectPose(target_).translation();
}

std::optional<GraspFailure> GraspWatch::shake() {
  if (auto f = contact(FailureReason::DroppedDuringShake))
    return GraspFailure{f->reason, f->detail + " during the shake"};
  const Eigen::Vector3d now = world_.robot().tcpPose().inverse() * world_.objectPose(target_).translation();
  if ((now - object_in_tcp_).norm() > o_.hold_slip_tolerance)
    return GraspFailure{
        FailureReason::DroppedDuringShake,
        "the object slid " + std::to_string((now - object_in_tcp_).norm()) + " m in the gripper during the shake"};
  if (world_.objectBottomZ(target_) < world_.scene().table.topZ() + o_.clearance)
    return GraspFailure{FailureReason::DroppedDuringShake, "the object came down to the table during the shake"};
  return std::nullopt;
}

}  // namespace graspbench::sim::detail
