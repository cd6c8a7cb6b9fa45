#include "graspbench/sim/failure_reason.hpp"

namespace graspbench::sim {

std::string toString(FailureReason reason) {
  switch (reason) {
    case FailureReason::None:
      return "none";
    case FailureReason::NoGrasp:
      return "no_grasp";
    case FailureReason::Unreachable:
      return "unreachable";
    case FailureReason::CollisionOnApproach:
      return "collision_on_approach";
    case FailureReason::NoContact:
      return "no_contact";
    case FailureReason::SlippedDuringHold:
      return "slipped_during_hold";
    case FailureReason::DroppedDuringRemoval:
      return "dropped_during_removal";
    case FailureReason::PhysicsUnstable:
      return "physics_unstable";
    case FailureReason::Timeout:
      return "timeout";
    case FailureReason::Error:
      return "error";
    case FailureReason::DetectorError:
      return "detector_error";
    case FailureReason::DroppedDuringShake:
      return "dropped_during_shake";
  }
  return "unknown";
}

const std::array<FailureReason, 12>& allFailureReasons() {
  static const std::array<FailureReason, 12> all = {FailureReason::None,
                                                    FailureReason::NoGrasp,
                                                    FailureReason::Unreachable,
                                                    FailureReason::CollisionOnApproach,
                                                    FailureReason::NoContact,
                                                    FailureReason::SlippedDuringHold,
                                                    FailureReason::DroppedDuringRemoval,
                                                    FailureReason::PhysicsUnstable,
                                                    FailureReason::Timeout,
                                                    FailureReason::Error,
                                                    FailureReason::DetectorError,
                                                    FailureReason::DroppedDuringShake};
  return all;
}

std::optional<FailureReason> parseFailureReason(std::string_view code) {
  for (FailureReason r : allFailureReasons())
    if (toString(r) == code) return r;
  return std::nullopt;
}

}  // namespace graspbench::sim
