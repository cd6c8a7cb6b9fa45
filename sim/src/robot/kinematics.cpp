#include "graspbench/sim/kinematics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "graspbench/common/random.hpp"

namespace graspbench::sim {
namespace {

/// Largest Cartesian correction asked of one iteration; larger errors are approached in steps this size so
/// that the linearisation stays valid far from the target.
constexpr double kMaxStepPosition = 0.1;     // m
constexpr double kMaxStepOrientation = 0.5;  // rad
/// An attempt whose error has not shrunk by kStallRatio within kStallIterations is stuck (typically a joint
/// pinned on a limit in a local minimum); it is abandoned early so the remaining restarts get the time.
constexpr int kStallIterations = 40;
constexpr double kStallRatio = 0.99;

Eigen::Isometry3d jointMotion(const Eigen::Vector3d& axis, bool prismatic, double q) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  if (prismatic)
    m.translation() = axis * q;
  else
    m.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
  return m;
}

/// Rotation vector (axis · angle) of `r`, angle in [0, π].
Eigen::Vector3d rotationVector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.axis() * aa.angle();
}

std::string vecText(const Eigen::VectorXd& v) {
  std::ostringstream s;
  s << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << "]";
  return s.str();
}

/// Throws std::invalid_argument (prefixed with `description`) for a target pose with non-finite entries or a linear
/// part that is not a rotation, and for options out of their ranges.
void checkIkRequest(const std::string& description, const Eigen::Isometry3d& target, const IkOptions& options) {
  if (!target.matrix().allFinite()) {
    std::ostringstream s;
    s << description << ": inverse: target pose has non-finite entries:\n" << target.matrix();
    throw std::invalid_argument(s.str());
  }
  const Eigen::Matrix3d r_target = target.linear();
  const double orth = (r_target.transpose() * r_target - Eigen::Matrix3d::Identity()).norm();
  if (orth > 1e-6 || r_target.determinant() < 0)
    throw std::invalid_argument(description + ": inverse: target rotation is not a rotation matrix (|RᵀR − I| = " +
                                std::to_string(orth) + ", det = " + std::to_string(r_target.determinant()) + ")");
  if (!(options.damping >= 0) || options.max_iterations < 1 || options.restarts < 0 ||
      !(options.position_tolerance > 0) || !(options.orientation_tolerance > 0))
    throw std::invalid_argument(description +
                                ": inverse: options need damping >= 0, max_iterations >= 1, restarts >= 0 and "
                                "positive tolerances");
}

/// The 6-d pose error of `tip` against `target` (whose rotation is `r_target`): position (m), then the rotation
/// vector (rad) taking the tip's orientation to the target's.
Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d& target, const Eigen::Matrix3d& r_target,
                                      const Eigen::Isometry3d& tip) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - tip.translation();
  e.tail<3>() = rotationVector(r_target * tip.linear().transpose());
  return e;
}

/// The best posture over all attempts: a success beats a failure, then the lower score decides.
struct BestPosture {
  IkResult result;
  double score = std::numeric_limits<double>::infinity();

  void offer(const Eigen::VectorXd& q, bool ok, double position_error, double orientation_error, double q_score) {
    if ((ok && !result.success) || (ok == result.success && q_score < score)) {
      result.success = ok;
      result.q = q;
      result.position_error = position_error;
      result.orientation_error = orientation_error;
      score = q_score;
    }
  }
};

/// The pull toward `home` in the exact null space of the active Jacobian `ja`, so that posture motion does not
/// disturb the tip; zero for the joints that are not `active`.
Eigen::VectorXd nullSpacePull(const Eigen::Matrix<double, 6, Eigen::Dynamic>& ja, const Eigen::VectorXd& q,
                              const Eigen::VectorXd& home, const std::vector<bool>& active, double gain) {
  const int n = static_cast<int>(q.size());
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(ja, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  Eigen::MatrixXd nproj = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < sv.size(); ++i)
    if (sv[i] > 1e-9) nproj -= svd.matrixV().col(i) * svd.matrixV().col(i).transpose();
  Eigen::VectorXd pull = gain * (home - q);
  for (int k = 0; k < n; ++k)
    if (!active[static_cast<size_t>(k)]) pull[k] = 0;
  Eigen::VectorXd null_dq = nproj * pull;
  for (int k = 0; k < n; ++k)
    if (!active[static_cast<size_t>(k)]) null_dq[k] = 0;
  return null_dq;
}

/// One damped-least-squares joint step at `q` for the Cartesian correction `step` ([m; rad]) through Jacobian `j`
/// (λ² = `lambda2`), plus `nullspace_gain` of the pull toward `home`. A joint that would leave [lower, upper] is
/// put on its limit, taken out of the solve, and the remaining joints are asked for what it can no longer give.
Eigen::VectorXd limitedStep(const Eigen::Matrix<double, 6, Eigen::Dynamic>& j, const Eigen::Matrix<double, 6, 1>& step,
                            const Eigen::VectorXd& q, const Eigen::VectorXd& home, const Eigen::VectorXd& lower,
                            const Eigen::VectorXd& upper, double lambda2, double nullspace_gain) {
  const int n = static_cast<int>(q.size());
  std::vector<bool> active(static_cast<size_t>(n), true);
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd fixed_dq = Eigen::VectorXd::Zero(n);
  for (int pass = 0; pass <= n; ++pass) {
    Eigen::Matrix<double, 6, Eigen::Dynamic> ja = j;
    for (int k = 0; k < n; ++k)
      if (!active[static_cast<size_t>(k)]) ja.col(k).setZero();
    const Eigen::Matrix<double, 6, 1> residual = step - j * fixed_dq;
    const Eigen::Matrix<double, 6, 6> a = ja * ja.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(a);
    dq = fixed_dq + ja.transpose() * ldlt.solve(residual);
    if (nullspace_gain > 0 && n > 0) dq += nullSpacePull(ja, q, home, active, nullspace_gain);
    bool clamped = false;
    for (int k = 0; k < n; ++k) {
      if (!active[static_cast<size_t>(k)]) continue;
      const double next = q[k] + dq[k];
      if (next > upper[k] || next < lower[k]) {
        active[static_cast<size_t>(k)] = false;
        fixed_dq[k] = std::clamp(next, lower[k], upper[k]) - q[k];
        clamped = true;
      }
    }
    if (!clamped) break;
  }
  return dq;
}

}  // namespace

ArmKinematics::ArmKinematics(const RobotModel& model, const std::string& base_link, const std::string& tip_link) {
  // Either end may be a massless link merged into its parent (RobotModel::frame()).
  const LinkFrame base_frame = model.frame(base_link), tip_frame = model.frame(tip_link);
  const int base = base_frame.link, tip = tip_frame.link;
  description_ = model.source_path + ": chain '" + base_link + "' -> '" + tip_link + "'";

  // Walk up from the tip; joints[k] attaches links[k + 1].
  std::vector<int> path;
  for (int link = tip; link != base;) {
    if (link == 0)
      throw std::invalid_argument(description_ + ": '" + base_link + "' is not an ancestor of '" + tip_link + "'");
    path.push_back(link - 1);
    link = model.joints[link - 1].parent_link;
  }
  std::reverse(path.begin(), path.end());

  chain_links_.push_back(base);
  Eigen::Isometry3d acc = base_frame.link_from_frame.inverse();  // base frame <- its host link
  anchors_.push_back(Anchor{-1, acc});
  int anchor = -1;
  std::vector<double> lo, hi;
  for (int j : path) {
    const Joint& joint = model.joints[j];
    if (joint.type == JointType::Fixed) {
      acc = acc * joint.origin;
    } else {
      segments_.push_back(Segment{acc * joint.origin, joint.axis.normalized(), joint.type == JointType::Prismatic});
      joint_indices_.push_back(j);
      lo.push_back(joint.lower);
      hi.push_back(joint.upper);
      anchor = static_cast<int>(segments_.size()) - 1;
      acc = Eigen::Isometry3d::Identity();
    }
    chain_links_.push_back(joint.child_link);
    anchors_.push_back(Anchor{anchor, acc});
  }
  if (model.links[tip].name != tip_link) {
    // A merged tip frame: its host link, then the frame itself at its fixed offset.
    chain_links_.push_back(tip);
    anchors_.push_back(Anchor{anchor, acc * tip_frame.link_from_frame});
  }
  lower_ = Eigen::Map<Eigen::VectorXd>(lo.data(), static_cast<Eigen::Index>(lo.size()));
  upper_ = Eigen::Map<Eigen::VectorXd>(hi.data(), static_cast<Eigen::Index>(hi.size()));
}

int ArmKinematics::dof() const { return static_cast<int>(segments_.size()); }
const std::vector<int>& ArmKinematics::jointIndices() const { return joint_indices_; }
const std::vector<int>& ArmKinematics::chainLinks() const { return chain_links_; }
Eigen::VectorXd ArmKinematics::lowerLimits() const { return lower_; }
Eigen::VectorXd ArmKinematics::upperLimits() const { return upper_; }

void ArmKinematics::checkQ(const Eigen::VectorXd& q, const char* what) const {
  if (q.size() != dof())
    throw std::invalid_argument(description_ + ": " + what + ": expected " + std::to_string(dof()) +
                                " joint values, got " + std::to_string(q.size()));
  if (!q.allFinite()) throw std::invalid_argument(description_ + ": " + what + ": non-finite value in " + vecText(q));
}

std::vector<Eigen::Isometry3d> ArmKinematics::jointFrames(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Isometry3d> frames(segments_.size());
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (size_t k = 0; k < segments_.size(); ++k) {
    const Segment& s = segments_[k];
    t = t * s.fixed * jointMotion(s.axis, s.prismatic, q[static_cast<Eigen::Index>(k)]);
    frames[k] = t;
  }
  return frames;
}

Eigen::Isometry3d ArmKinematics::tipFrom(const std::vector<Eigen::Isometry3d>& frames) const {
  const Anchor& a = anchors_.back();
  return a.segment < 0 ? a.offset : frames[static_cast<size_t>(a.segment)] * a.offset;
}

Eigen::Isometry3d ArmKinematics::forward(const Eigen::VectorXd& q) const {
  checkQ(q, "forward: q");
  return tipFrom(jointFrames(q));
}

std::vector<Eigen::Isometry3d> ArmKinematics::linkPoses(const Eigen::VectorXd& q) const {
  checkQ(q, "linkPoses: q");
  const auto frames = jointFrames(q);
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(anchors_.size());
  for (const Anchor& a : anchors_)
    poses.push_back(a.segment < 0 ? a.offset : frames[static_cast<size_t>(a.segment)] * a.offset);
  return poses;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> ArmKinematics::jacobianFrom(const std::vector<Eigen::Isometry3d>& frames,
                                                                     const Eigen::Vector3d& tip) const {
  Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, dof());
  for (int k = 0; k < dof(); ++k) {
    const Eigen::Vector3d z = frames[static_cast<size_t>(k)].linear() * segments_[static_cast<size_t>(k)].axis;
    if (segments_[static_cast<size_t>(k)].prismatic) {
      j.col(k) << z, Eigen::Vector3d::Zero();
    } else {
      j.col(k) << z.cross(tip - frames[static_cast<size_t>(k)].translation()), z;
    }
  }
  return j;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> ArmKinematics::jacobian(const Eigen::VectorXd& q) const {
  checkQ(q, "jacobian: q");
  const auto frames = jointFrames(q);
  return jacobianFrom(frames, tipFrom(frames).translation());
}

IkResult ArmKinematics::inverse(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                                const IkOptions& options) const {
  checkQ(seed, "inverse: seed");
  checkIkRequest(description_, target, options);
  Eigen::VectorXd home = (lower_ + upper_) / 2;
  if (options.home) {
    checkQ(*options.home, "inverse: options.home");
    home = options.home->cwiseMax(lower_).cwiseMin(upper_);
  }

  const Eigen::Matrix3d r_target = target.linear();
  const int n = dof();
  const double lambda2 = options.damping * options.damping;
  BestPosture best;
  best.result.q = seed.cwiseMax(lower_).cwiseMin(upper_);
  int total_iterations = 0;
  std::mt19937_64 rng(options.seed);

  auto attempt = [&](Eigen::VectorXd q) {
    double attempt_best = std::numeric_limits<double>::infinity();
    int last_progress = 0;
    for (int it = 0;; ++it) {
      const auto frames = jointFrames(q);
      const Eigen::Isometry3d tip = tipFrom(frames);
      const Eigen::Matrix<double, 6, 1> e = poseError(target, r_target, tip);
      const double ep = e.head<3>().norm(), eo = e.tail<3>().norm();
      const bool ok = ep < options.position_tolerance && eo < options.orientation_tolerance;
      const double score = ep + 0.1 * eo;  // 0.1 m per rad: ranks failed attempts only
      best.offer(q, ok, ep, eo, score);
      if (ok || it == options.max_iterations) return ok;
      if (score < kStallRatio * attempt_best) {
        attempt_best = score;
        last_progress = it;
      } else if (it - last_progress >= kStallIterations) {
        return false;
      }
      ++total_iterations;

      // Bound the correction asked of this linearisation.
      Eigen::Matrix<double, 6, 1> step = e;
      if (ep > kMaxStepPosition) step.head<3>() *= kMaxStepPosition / ep;
      if (eo > kMaxStepOrientation) step.tail<3>() *= kMaxStepOrientation / eo;

      const Eigen::Matrix<double, 6, Eigen::Dynamic> j = jacobianFrom(frames, tip.translation());
      const Eigen::VectorXd dq = limitedStep(j, step, q, home, lower_, upper_, lambda2, options.nullspace_gain);
      if (!dq.allFinite()) return false;  // only with damping 0 at a singularity; keep the best so far
      q = (q + dq).cwiseMax(lower_).cwiseMin(upper_);
    }
  };

  bool done = attempt(best.result.q);
  for (int r = 0; r < options.restarts && !done; ++r) {
    Eigen::VectorXd q0(n);
    for (int k = 0; k < n; ++k) q0[k] = random::uniform(rng, lower_[k], upper_[k]);
    done = attempt(q0);
  }
  best.result.iterations = total_iterations;
  return best.result;
}

}  // namespace graspbench::sim
