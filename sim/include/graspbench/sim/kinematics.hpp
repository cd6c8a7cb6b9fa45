#pragma once
/// \file kinematics.hpp
/// Forward kinematics, the geometric Jacobian and damped-least-squares inverse kinematics of a serial
/// chain cut out of a RobotModel. Eigen only; no physics engine.

#include "graspbench/sim/robot_model.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace graspbench::sim {

/// Settings of ArmKinematics::inverse.
struct IkOptions {
  int max_iterations = 300;             ///< iterations per attempt (the seed, then each restart)
  double position_tolerance = 1e-4;     ///< m; success needs the tip position within this of the target
  double orientation_tolerance = 1e-3;  ///< rad; success needs the tip rotation within this angle of the target
  double damping = 0.05;        ///< λ of the damped least squares (JJᵀ + λ²I)⁻¹, in m (rows mix m and rad)
  double nullspace_gain = 0.1;  ///< fraction of (home − q) pursued per iteration in the Jacobian's null space
  int restarts = 8;             ///< extra attempts from random postures when an attempt does not converge
  unsigned long long seed = 0;  ///< seeds the std::mt19937_64 that draws the restart postures
  std::optional<Eigen::VectorXd> home;  ///< null-space target posture (dof values); default: middle of the limits
};

/// Outcome of ArmKinematics::inverse.
struct IkResult {
  bool success = false;          ///< both tolerances met
  Eigen::VectorXd q;             ///< the best posture found (within the joint limits), dof values
  double position_error = 0;     ///< m, |p_target − p(q)|
  double orientation_error = 0;  ///< rad, angle of R_target · R(q)ᵀ
  int iterations = 0;            ///< iterations used over all attempts
};

/// The serial chain of a RobotModel between two links, with fixed joints folded into constant transforms.
///
/// Joint vectors `q` have dof() entries ordered from the base to the tip (radians for revolute joints, metres
/// for prismatic ones). Poses are expressed in the frame of `base_link`. Holds a copy of what it needs from the
/// model; the model may be destroyed afterwards. Thread-safe for concurrent const use.
class ArmKinematics {
 public:
  /// The serial chain from `base_link` to `tip_link` (e.g. "base" -> "tcp") of the model; fixed joints folded in.
  /// Either may be a merged frame (RobotModel::frame()): the chain then runs to its host link, and a merged tip
  /// adds one more entry (its host link's index again, posed at the frame). Throws std::out_of_range if a link
  /// is missing and std::invalid_argument if `base_link` is not an ancestor of `tip_link`.
  ArmKinematics(const RobotModel& model, const std::string& base_link, const std::string& tip_link);

  int dof() const;                               ///< movable joints in the chain (7 for arm7 base->tcp)
  const std::vector<int>& jointIndices() const;  ///< RobotModel joint index of each chain dof, in order
  /// RobotModel link index of every link on the chain, `base_link` first and `tip_link` last (the order of
  /// linkPoses()).
  const std::vector<int>& chainLinks() const;
  Eigen::VectorXd lowerLimits() const;  ///< per dof, rad or m
  Eigen::VectorXd upperLimits() const;  ///< per dof, rad or m

  /// Tip pose in the base-link frame. Throws std::invalid_argument if q has the wrong size or is not finite.
  Eigen::Isometry3d forward(const Eigen::VectorXd& q) const;
  /// Every chain link's frame in the base-link frame, base first (chainLinks() order).
  std::vector<Eigen::Isometry3d> linkPoses(const Eigen::VectorXd& q) const;
  /// Geometric Jacobian of the tip, 6 × dof, rows [v; ω] in the base frame: v is the velocity of the tip-frame
  /// origin (m/s per unit joint rate) and ω the angular velocity (rad/s per unit joint rate).
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const Eigen::VectorXd& q) const;

  /// Solves forward(q) = target (target in the base-link frame) by damped least squares on the 6-d pose error,
  /// starting from `seed` (clamped into the limits). Every iterate is kept within the joint limits; redundancy is
  /// spent moving toward `options.home`. If an attempt does not converge, up to `options.restarts` more start from
  /// postures drawn uniformly within the limits by a std::mt19937_64 seeded with `options.seed`. Returns the best
  /// posture found; `success` says whether it meets both tolerances. Deterministic for fixed inputs.
  /// Throws std::invalid_argument for a seed or home of the wrong size, non-finite values, or a target whose
  /// linear part is not a rotation.
  IkResult inverse(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed, const IkOptions& options = {}) const;

 private:
  struct Segment {
    Eigen::Isometry3d fixed;  ///< previous movable joint frame (or the base) -> this joint's frame at q = 0
    Eigen::Vector3d axis;     ///< unit axis in this joint's frame
    bool prismatic = false;
  };
  struct Anchor {
    int segment = -1;  ///< last movable joint at or before the link (-1: the base frame)
    Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();  ///< that joint's frame -> the link frame
  };
  void checkQ(const Eigen::VectorXd& q, const char* what) const;
  /// Frames of each movable joint (after its motion), in the base frame.
  std::vector<Eigen::Isometry3d> jointFrames(const Eigen::VectorXd& q) const;
  Eigen::Isometry3d tipFrom(const std::vector<Eigen::Isometry3d>& frames) const;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobianFrom(const std::vector<Eigen::Isometry3d>& frames,
                                                        const Eigen::Vector3d& tip) const;

  std::vector<Segment> segments_;
  std::vector<Anchor> anchors_;  ///< one per chain link, chainLinks() order; the last is the tip
  std::vector<int> joint_indices_;
  std::vector<int> chain_links_;
  Eigen::VectorXd lower_, upper_;
  std::string description_;  ///< "<source>: chain base -> tip", used in messages
};

}  // namespace graspbench::sim
