#pragma once
// Why a grasp or a trial failed, and the reason codes that trials.jsonl, summaries and reports carry
// (docs/trials.md). Records hold the enum; the code string exists only in files.

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace graspbench::sim {

/// Why a grasp failed. Exactly one per failed trial; None for a success.
enum class FailureReason {
  None,
  NoGrasp,               ///< the detector returned no candidate (set by the trial runner)
  Unreachable,           ///< no IK solution for a waypoint, or outside the workspace
  CollisionOnApproach,   ///< the arm hit something, or shoved the object, before closing
  NoContact,             ///< after closing, not both fingers press on the object
  SlippedDuringHold,     ///< contact lost or object dropped while lifting or during the hold
  DroppedDuringRemoval,  ///< lost while carrying it out of the workspace
  PhysicsUnstable,       ///< the simulation blew up (non-finite or absurd velocities)
  Timeout,               ///< a motion did not converge in its time budget
  Error,                 ///< an exception inside the trial (set by the trial runner; its message is the detail)
  DetectorError,         ///< the detector failed on the frame: an external detector crashed, hung or replied
                         ///< garbage (set by the trial runner from DetectorFailure; its message is the detail)
  DroppedDuringShake,    ///< held through the hold but lost during the optional shake (ShakeOptions); last so that
                         ///< the reasons before it keep their values
};

/// The reason's code in files: "none", "no_grasp", ..., "timeout", "error", "detector_error",
/// "dropped_during_shake".
std::string toString(FailureReason reason);
/// The reason whose code is `code`; nullopt for any other text.
std::optional<FailureReason> parseFailureReason(std::string_view code);
/// All reasons, in declaration order (for reports).
const std::array<FailureReason, 12>& allFailureReasons();

}  // namespace graspbench::sim
