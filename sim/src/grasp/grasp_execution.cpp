#include "graspbench/sim/grasp_execution.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "grasp_watch.hpp"

namespace graspbench::sim {

namespace {

struct Failure {
  FailureReason reason;
  std::string detail;
};

/// Runs motions and watches for blow-ups; every helper returns a failure or nothing.
class Executor {
 public:
  Executor(TrialWorld& world, int target, const ExecutionOptions& options)
      : world_(world), robot_(world.robot()), target_(target), o_(options) {}

  /// Joint-space move with a cosine time scaling, as short as the joint bounds allow, then waits for the arm to arrive.
  std::optional<Failure> moveJoints(const Eigen::VectorXd& goal,
                                    const std::function<std::optional<Failure>()>& watch = {}) {
    const Eigen::VectorXd start = robot_.armPositions();
    return timeScaled(
        jointSpanDuration(goal - start), [&](double s) { return Eigen::VectorXd(start + s * (goal - start)); },
        [&](double) { return Eigen::VectorXd(goal - start); }, goal, watch);
  }

  /// Straight-line TCP move through pre-solved joint waypoints (piecewise linear in joint space), with a cosine
  /// time scaling bounded by the Cartesian speed and acceleration and by every joint's bounds on every segment.
  std::optional<Failure> followPath(const std::vector<Eigen::VectorXd>& path, double length,
                                    const std::function<std::optional<Failure>()>& watch = {}) {
    if (path.size() < 2) return std::nullopt;
    const int segments = static_cast<int>(path.size()) - 1;
    // dq/ds on each segment (s in [0, 1] along the path); the steepest bounds the time scaling like a joint span.
    Eigen::VectorXd steepest = Eigen::VectorXd::Zero(path[0].size());
    for (int w = 0; w < segments; ++w) steepest = steepest.cwiseMax(((path[w + 1] - path[w]) * segments).cwiseAbs());
    const double duration = std::max({jointSpanDuration(steepest), M_PI_2 * length / o_.cartesian_speed,
                                      M_PI * std::sqrt(length / (2 * o_.cartesian_acceleration))});
    auto segment = [&](double s) { return std::min(segments - 1, static_cast<int>(s * segments)); };
    return timeScaled(
        duration,
        [&](double s) {
          const int w = segment(s);
          return Eigen::VectorXd(path[w] + (s * segments - w) * (path[w + 1] - path[w]));
        },
        [&](double s) {
          const int w = segment(s);
          return Eigen::VectorXd((path[w + 1] - path[w]) * segments);
        },
        path.back(), watch);
  }

  /// Shortest duration of a cosine-scaled move over joint displacements `span` (or a path's dq/ds): its peak
  /// speed π/2·|Δq|/T and peak acceleration π²/2·|Δq|/T² stay within each joint's bounds.
  double jointSpanDuration(const Eigen::VectorXd& span) const {
    double duration = 0.05;
    for (Eigen::Index i = 0; i < span.size(); ++i) {
      const double d = std::abs(span[i]);
      const double v = o_.joint_velocity_scale * robot_.armVelocityLimits()[i];
      duration = std::max({duration, M_PI_2 * d / v, M_PI * std::sqrt(d / (2 * o_.joint_acceleration))});
    }
    return duration;
  }

  /// Tracks q(s(t)) with s(t) = ½ − ½cos(πt/T), feeding forward q'(s)·ṡ, then settles on `goal`.
  template <class Position, class Tangent>
  std::optional<Failure> timeScaled(double duration, Position position, Tangent tangent, const Eigen::VectorXd& goal,
                                    const std::function<std::optional<Failure>()>& watch) {
    const double dt = world_.scene().physics.timestep;
    const int steps = std::max(1, static_cast<int>(std::ceil(duration / dt)));
    for (int k = 1; k <= steps; ++k) {
      const double s = 0.5 - 0.5 * std::cos(M_PI * k / steps);
      const double ds = 0.5 * M_PI / (steps * dt) * std::sin(M_PI * k / steps);
      robot_.setArmTargets(position(s), tangent(s) * ds);
      if (auto f = stepAndCheck(watch)) return f;
    }
    return settle(goal, watch);
  }

  std::optional<Failure> settle(const Eigen::VectorXd& goal, const std::function<std::optional<Failure>()>& watch) {
    robot_.setArmTargets(goal, Eigen::VectorXd::Zero(goal.size()));
    const double dt = world_.scene().physics.timestep;
    for (double t = 0; t < o_.settle_time; t += dt) {
      if ((robot_.armPositions() - goal).cwiseAbs().maxCoeff() < o_.tracking_tolerance &&
          robot_.armVelocities().cwiseAbs().maxCoeff() < 0.05)
        return std::nullopt;
      if (auto f = stepAndCheck(watch)) return f;
    }
    return Failure{FailureReason::Timeout,
                   "the arm did not reach its waypoint within " + std::to_string(o_.settle_time) + " s"};
  }

  std::optional<Failure> wait(double seconds, const std::function<std::optional<Failure>()>& watch = {}) {
    const double dt = world_.scene().physics.timestep;
    for (double t = 0; t < seconds - 1e-9; t += dt)
      if (auto f = stepAndCheck(watch)) return f;
    return std::nullopt;
  }

  std::optional<Failure> stepAndCheck(const std::function<std::optional<Failure>()>& watch) {
    world_.step();
    if (world_.unstable()) return Failure{FailureReason::PhysicsUnstable, "non-finite or absurd velocities"};
    if (watch) return watch();
    return std::nullopt;
  }

 private:
  TrialWorld& world_;
  Robot& robot_;
  int target_;
  const ExecutionOptions& o_;
};

/// IK waypoints along a straight TCP line (orientation fixed), each seeded by the previous.
bool solvePath(const ArmKinematics& kin, const Eigen::Isometry3d& base_from_world, const Eigen::Isometry3d& from,
               const Eigen::Isometry3d& to, const Eigen::VectorXd& seed, const ExecutionOptions& o,
               std::vector<Eigen::VectorXd>& path, double& worst_error) {
  const double length = (to.translation() - from.translation()).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(length / o.waypoint_spacing)));
  Eigen::VectorXd q = seed;
  path = {seed};
  IkOptions ik = o.ik;
  ik.restarts = 0;  // waypoints must stay on the seed's branch: a restart could flip the elbow mid-line
  for (int k = 1; k <= n; ++k) {
    Eigen::Isometry3d target = from;
    target.translation() = from.translation() + (to.translation() - from.translation()) * (double(k) / n);
    const IkResult r = kin.inverse(base_from_world * target, q, ik);
    if (!r.success) return false;
    worst_error = std::max(worst_error, r.position_error);
    q = r.q;
    path.push_back(q);
  }
  return true;
}

/// One segment of the shake, planned: joint postures at equal steps of the phase φ = 2πf·t over `cycles`
/// cycles, their derivatives by φ, and the frequency that keeps every joint within its bounds.
struct PlannedShake {
  ShakeSegment segment;
  Eigen::Vector3d axis;  ///< world direction of the translation, or of the rotation's axis
  bool rotation = false;
  double phase_step = 0;               ///< rad of φ between knots
  std::vector<Eigen::VectorXd> q, dq;  ///< postures and dq/dφ at the knots
  double omega = 0;                    ///< 2πf, rad/s
  int cycles = 0;

  /// The side of the excursion at phase φ: +1 on even cycles, −1 on odd ones.
  double side(double phi) const {
    const int cycle = std::min(static_cast<int>(phi / (2 * M_PI)), cycles - 1);
    return cycle % 2 == 0 ? 1.0 : -1.0;
  }
};

void validateShake(const ShakeOptions& s) {
  auto positive = [](const char* key, double v) {
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("ShakeOptions.") + key + ": expected > 0, got " + std::to_string(v));
  };
  positive("translation_amplitude", s.translation_amplitude);
  positive("translation_frequency", s.translation_frequency);
  positive("rotation_amplitude", s.rotation_amplitude);
  positive("rotation_frequency", s.rotation_frequency);
  if (s.cycles < 1) throw std::invalid_argument("ShakeOptions.cycles: expected > 0, got " + std::to_string(s.cycles));
  if (s.knots_per_cycle < 8)
    throw std::invalid_argument("ShakeOptions.knots_per_cycle: expected >= 8, got " +
                                std::to_string(s.knots_per_cycle));
}

/// Solves the shake's three segments about the TCP pose `hold` (posture `seed`) and lowers each segment's
/// frequency where its joint speeds or accelerations would exceed the motion profile's bounds. False when a
/// knot has no IK solution.
bool planShake(const ArmKinematics& kin, const Eigen::Isometry3d& base_from_world, const Eigen::Isometry3d& hold,
               const Eigen::VectorXd& seed, const Eigen::VectorXd& velocity_limits, const ExecutionOptions& o,
               std::vector<PlannedShake>& plan, double& worst_error) {
  const ShakeOptions& so = o.shake;
  // GraspPose::orientation(): x = along the pads (the jaw axis), y = closing direction, z = approach. No shake
  // along the closing direction: there the pads push the object instead of holding it by friction, and the
  // simulated fingers, each pushed with its own force, would float together within the stroke.
  const Eigen::Matrix3d tcp = hold.linear();
  struct Axis {
    const char* name;
    Eigen::Vector3d dir;
    bool rotation;
  };
  const Axis axes[] = {{"approach", tcp.col(2), false}, {"jaw", tcp.col(0), false}, {"rotation", tcp.col(1), true}};
  // Tighter than the waypoints' tolerances: the knots are differentiated twice, and a knot that stops anywhere
  // inside 0.1 mm would show as accelerations the arm is not asked for. Accepted within the usual tolerances.
  IkOptions ik = o.ik;
  ik.restarts = 0;  // stay on the hold posture's branch
  // No pull towards home in the null space: it moves the joints by however many iterations a knot took, which
  // the differences below would read as joint motion the shake does not need.
  ik.nullspace_gain = 0;
  ik.position_tolerance = std::min(ik.position_tolerance, 1e-6);
  ik.orientation_tolerance = std::min(ik.orientation_tolerance, 1e-5);
  const int per_cycle = so.knots_per_cycle;
  const int knots = so.cycles * per_cycle;
  plan.clear();
  // Each segment starts from the posture the one before ended in: the excursion returns to the hold pose, but
  // the redundant arm may come back with its elbow a little elsewhere, and a jump back would be a jolt.
  Eigen::VectorXd start = seed;
  for (const Axis& axis : axes) {
    PlannedShake p;
    p.segment.axis = axis.name;
    p.segment.amplitude = axis.rotation ? so.rotation_amplitude : so.translation_amplitude;
    p.axis = axis.dir;
    p.rotation = axis.rotation;
    p.phase_step = 2 * M_PI / per_cycle;
    p.cycles = so.cycles;
    p.q.push_back(start);
    Eigen::VectorXd q = start;
    for (int k = 1; k <= knots; ++k) {
      const double phi = k * p.phase_step;
      // The knot that ends a cycle belongs to it (φ/2π would already count the next one).
      const double d = p.side(phi - 0.5 * p.phase_step) * p.segment.amplitude * (1 - std::cos(phi));
      Eigen::Isometry3d target = hold;
      if (axis.rotation)
        target.linear() = Eigen::AngleAxisd(d, axis.dir).toRotationMatrix() * hold.linear();
      else
        target.translation() += d * axis.dir;
      const IkResult r = kin.inverse(base_from_world * target, q, ik);
      if (!(r.position_error <= o.ik.position_tolerance && r.orientation_error <= o.ik.orientation_tolerance))
        return false;
      worst_error = std::max(worst_error, r.position_error);
      q = r.q;
      p.q.push_back(q);
    }
    // dq/dφ and d²q/dφ² by differences; the joint bounds then give the highest ω the segment may run at
    // (speed |dq/dφ|·ω, acceleration |d²q/dφ²|·ω² on a path of fixed shape).
    const double h = p.phase_step;
    const double nominal = 2 * M_PI * (axis.rotation ? so.rotation_frequency : so.translation_frequency);
    double omega = nominal;
    p.dq.assign(p.q.size(), Eigen::VectorXd::Zero(seed.size()));
    for (int k = 1; k < knots; ++k) {
      p.dq[size_t(k)] = (p.q[size_t(k + 1)] - p.q[size_t(k - 1)]) / (2 * h);
      const Eigen::VectorXd ddq = (p.q[size_t(k + 1)] - 2 * p.q[size_t(k)] + p.q[size_t(k - 1)]) / (h * h);
      for (Eigen::Index i = 0; i < seed.size(); ++i) {
        const double v = o.joint_velocity_scale * velocity_limits[i];
        if (std::abs(p.dq[size_t(k)][i]) > 1e-12) omega = std::min(omega, v / std::abs(p.dq[size_t(k)][i]));
        if (std::abs(ddq[i]) > 1e-12) omega = std::min(omega, std::sqrt(o.joint_acceleration / std::abs(ddq[i])));
      }
    }
    p.omega = omega;
    p.segment.frequency = omega / (2 * M_PI);
    p.segment.peak_acceleration = omega * omega * p.segment.amplitude;
    start = p.q.back();
    plan.push_back(std::move(p));
  }
  return true;
}

/// Every waypoint of one grasp, solved with IK before anything is simulated.
struct GraspPlan {
  Eigen::VectorXd pregrasp;                    ///< the arm's posture at the pre-grasp pose
  std::vector<Eigen::VectorXd> descent, lift;  ///< straight-line paths into the grasp and up from it
  Eigen::VectorXd removal;                     ///< the arm's posture where the object is carried out
  std::vector<PlannedShake> shake;             ///< the shake's segments (empty without one)
};

/// Plans every waypoint of `grasp` (an unreachable grasp costs no simulation time): the failure, always
/// Unreachable, or nothing. `worst_error` becomes the planned waypoints' largest IK position error, m.
std::optional<Failure> planGrasp(TrialWorld& world, const GraspPose& grasp, const ExecutionOptions& o, GraspPlan& plan,
                                 double& worst_error) {
  Robot& robot = world.robot();
  const ArmKinematics& kin = robot.kinematics();
  const Scene& scene = world.scene();
  const Eigen::Isometry3d base_from_world = robot.armBasePose().inverse();
  const Eigen::Isometry3d at_grasp = grasp.tcpPose();
  Eigen::Isometry3d pregrasp = at_grasp;
  pregrasp.translation() -= o.pregrasp_distance * grasp.approach.normalized();
  Eigen::Isometry3d lifted = at_grasp;
  lifted.translation().z() += o.lift_height;
  Eigen::Isometry3d carried = lifted;
  carried.translation().y() = scene.workspace.max.y() + o.removal_margin;
  carried.translation().x() = 0.5 * (scene.workspace.min.x() + scene.workspace.max.x());

  IkOptions ik = o.ik;
  if (scene.robot.home.size()) ik.home = scene.robot.home;
  const IkResult pre = kin.inverse(base_from_world * pregrasp, robot.armPositions(), ik);
  if (!pre.success) return Failure{FailureReason::Unreachable, "no IK solution for the pre-grasp pose"};
  worst_error = pre.position_error;
  plan.pregrasp = pre.q;
  if (!solvePath(kin, base_from_world, pregrasp, at_grasp, pre.q, o, plan.descent, worst_error))
    return Failure{FailureReason::Unreachable, "no IK solution along the descent"};
  if (!solvePath(kin, base_from_world, at_grasp, lifted, plan.descent.back(), o, plan.lift, worst_error))
    return Failure{FailureReason::Unreachable, "no IK solution along the lift"};
  const IkResult carry = kin.inverse(base_from_world * carried, plan.lift.back(), ik);
  if (!carry.success) return Failure{FailureReason::Unreachable, "no IK solution for the removal pose"};
  plan.removal = carry.q;
  if (o.shake.enabled) {
    validateShake(o.shake);
    if (!planShake(kin, base_from_world, lifted, plan.lift.back(), robot.armVelocityLimits(), o, plan.shake,
                   worst_error))
      return Failure{FailureReason::Unreachable, "no IK solution along the shake"};
  }
  return std::nullopt;
}

/// The held object's (or the TCP's) displacement from `from` to `to` along the shake segment's axis: a distance
/// for a translation (m), the rotation about the axis for a turn (rad).
double displacementAlong(const PlannedShake& p, const Eigen::Isometry3d& from, const Eigen::Isometry3d& to) {
  if (!p.rotation) return (to.translation() - from.translation()).dot(p.axis);
  const Eigen::AngleAxisd turn(to.linear() * from.linear().transpose());
  return turn.angle() * turn.axis().dot(p.axis);
}

/// The simulated stages of one planned grasp, run in order. Each returns false once the grasp has failed; the
/// report then says why, and how long each stage simulated (a failed stage's time counts too).
class GraspRun {
 public:
  using Watch = std::function<std::optional<Failure>()>;

  GraspRun(TrialWorld& world, int target, const ExecutionOptions& options, ExecutionReport& report)
      : world_(world),
        robot_(world.robot()),
        target_(target),
        o_(options),
        report_(report),
        ex_(world, target, options),
        watch_(world, target, options) {}

  /// Free move to the pre-grasp with the fingers open by `opening` (m), then the straight descent. Before
  /// closing only the fingers may touch the object, and it may not be shoved far.
  bool approach(double opening, const GraspPlan& plan) {
    t0_ = world_.time();
    robot_.setFingerOpening(std::clamp(opening, 0.0, robot_.gripper().max_opening));
    const Watch approach_watch = [this]() -> std::optional<Failure> {
      if (auto f = watch_.approach("hand or arm")) return Failure{f->reason, f->detail};
      return std::nullopt;
    };
    if (auto f = ex_.moveJoints(plan.pregrasp, approach_watch)) return approachFailure(*f);
    if (auto f = ex_.followPath(plan.descent, o_.pregrasp_distance, approach_watch)) return approachFailure(*f);
    report_.sim_approach = world_.time() - t0_;
    return true;
  }

  /// Closes the fingers under the force limit.
  bool close() {
    t0_ = world_.time();
    const auto closed = watch_.close(report_.after_close);
    report_.sim_close = world_.time() - t0_;
    report_.contact = !closed;
    if (closed) return fail(closed->reason, closed->detail);
    return true;
  }

  /// Lift and hold: contact must be kept (brief solver chatter allowed) and the object must stay up.
  bool liftAndHold(const GraspPlan& plan) {
    t0_ = world_.time();
    if (auto f = ex_.followPath(plan.lift, o_.lift_height, contactWatch(FailureReason::SlippedDuringHold)))
      return failAfter(report_.sim_hold, f->reason, f->detail + " (lift)");
    report_.lifted = watch_.startHold();
    if (!report_.lifted)
      return failAfter(report_.sim_hold, FailureReason::SlippedDuringHold, "the object did not leave the table");
    const Watch hold_watch = [this]() -> std::optional<Failure> {
      if (auto f = watch_.hold()) return Failure{f->reason, f->detail};
      return std::nullopt;
    };
    if (auto f = ex_.wait(o_.hold_time, hold_watch)) return failAfter(report_.sim_hold, f->reason, f->detail);
    report_.after_hold = world_.fingerContact(target_);
    report_.held = true;
    report_.sim_hold = world_.time() - t0_;
    return true;
  }

  /// The shake: the arm moves the TCP through the planned excursions; the object must stay put in the gripper,
  /// as in the hold but measured in the TCP's frame. Each segment that runs to its end goes into the report.
  bool shake(std::vector<PlannedShake>& segments) {
    t0_ = world_.time();
    watch_.startShake();
    const Watch shake_watch = [this]() -> std::optional<Failure> {
      if (auto f = watch_.shake()) return Failure{f->reason, f->detail};
      return std::nullopt;
    };
    for (PlannedShake& p : segments) {
      if (auto f = shakeSegment(p, shake_watch))
        return failAfter(report_.sim_shake, f->reason, f->detail + " (shake " + p.segment.axis + ")");
      report_.shake.push_back(p.segment);
      if (auto f = ex_.settle(p.q.back(), shake_watch))
        return fail(f->reason, f->detail + " (shake " + p.segment.axis + ")");
    }
    report_.after_shake = world_.fingerContact(target_);
    report_.shaken = true;
    report_.sim_shake = world_.time() - t0_;
    return true;
  }

  /// Removal: carry the object out of the workspace; it must still be in the gripper there.
  bool remove(const GraspPlan& plan) {
    t0_ = world_.time();
    if (auto f = ex_.moveJoints(plan.removal, contactWatch(FailureReason::DroppedDuringRemoval)))
      return failAfter(report_.sim_removal, f->reason, f->detail);
    report_.after_removal = world_.fingerContact(target_);
    report_.sim_removal = world_.time() - t0_;
    const bool outside = !world_.scene().workspace.contains(world_.objectPose(target_).translation());
    report_.removed = outside && report_.after_removal.both(o_.contact_force_threshold);
    if (!report_.removed)
      return fail(FailureReason::DroppedDuringRemoval,
                  outside ? "contact lost at the removal point" : "the object is still inside the workspace");
    return true;
  }

 private:
  bool fail(FailureReason reason, const std::string& detail) {
    report_.success = false;
    report_.reason = reason;
    report_.detail = detail;
    return false;
  }

  /// A failed stage still simulated: its time counts in the report (the trial's execute_sim).
  bool failAfter(double& stage_seconds, FailureReason reason, const std::string& detail) {
    stage_seconds = world_.time() - t0_;
    return fail(reason, detail);
  }

  /// A descent that stalls with the fingers on something has collided, not timed out.
  bool approachFailure(const Failure& f) {
    report_.sim_approach = world_.time() - t0_;  // a failed stage still simulated this long
    if (f.reason == FailureReason::Timeout && world_.robotTouches(target_, true))
      return fail(FailureReason::CollisionOnApproach, "the fingers landed on the object");
    // In clutter the hand may come down on a neighbour instead: that stall is a collision too.
    if (f.reason == FailureReason::Timeout)
      for (int i = 0; i < world_.objectCount(); ++i)
        if (i != target_ && !world_.object(i).removed && world_.robotTouches(i, true))
          return fail(FailureReason::CollisionOnApproach,
                      "the hand landed on " + world_.objectAsset(i).spec.name + ", a neighbour of the target");
    return fail(f.reason, f.detail + " (approach)");
  }

  /// Finger contact kept; losing it for longer than the grace fails with `reason`.
  Watch contactWatch(FailureReason reason) {
    return [this, reason]() -> std::optional<Failure> {
      if (auto f = watch_.contact(reason)) return Failure{f->reason, f->detail};
      return std::nullopt;
    };
  }

  /// Runs one planned segment of the shake, the arm tracking the knots' postures, and measures into
  /// p.segment how far the TCP and the object went along its axis and the acceleration the object was shaken
  /// with. The failure of a step, or nothing.
  std::optional<Failure> shakeSegment(PlannedShake& p, const Watch& shake_watch) {
    const double dt = world_.scene().physics.timestep;
    const Eigen::Isometry3d start = world_.objectPose(target_), tcp_start = robot_.tcpPose();
    const double duration = p.cycles * 2 * M_PI / p.omega;
    const int steps = std::max(1, static_cast<int>(std::ceil(duration / dt)));
    const int last_knot = static_cast<int>(p.q.size()) - 1;
    double fundamental = 0;  // ∫ displacement · side · cos φ dt
    for (int n = 1; n <= steps; ++n) {
      const double phi = std::min(n * dt * p.omega, p.cycles * 2 * M_PI);
      const int k = std::min(static_cast<int>(phi / p.phase_step), last_knot - 1);
      const double u = phi / p.phase_step - k;
      robot_.setArmTargets(p.q[size_t(k)] + u * (p.q[size_t(k + 1)] - p.q[size_t(k)]),
                           p.omega * (p.dq[size_t(k)] + u * (p.dq[size_t(k + 1)] - p.dq[size_t(k)])));
      if (auto f = ex_.stepAndCheck(shake_watch)) return f;
      const double d = displacementAlong(p, start, world_.objectPose(target_));
      p.segment.object_peak_displacement = std::max(p.segment.object_peak_displacement, std::abs(d));
      p.segment.tcp_peak_displacement =
          std::max(p.segment.tcp_peak_displacement, std::abs(displacementAlong(p, tcp_start, robot_.tcpPose())));
      fundamental += d * p.side(phi) * std::cos(phi) * dt;
    }
    // d = ±A(1 − cos φ) projects on ±cos φ as −A·duration/2.
    p.segment.object_acceleration = -2 * fundamental / duration * p.omega * p.omega;
    return std::nullopt;
  }

  TrialWorld& world_;
  Robot& robot_;
  int target_;
  const ExecutionOptions& o_;
  ExecutionReport& report_;
  Executor ex_;
  detail::GraspWatch watch_;
  double t0_ = 0;  ///< simulated time at the start of the current stage, s
};

}  // namespace

bool stepWhileFingersClose(TrialWorld& world, double max_seconds, double rest_speed, double rest_time) {
  const double dt = world.scene().physics.timestep;
  double still_for = 0;
  bool moved = false;  // the fingers start at rest: only a stop after they have moved ends the close
  for (double t = 0; t < max_seconds - 1e-9 && still_for < rest_time - 1e-9; t += dt) {
    world.step();
    if (world.unstable()) return false;
    const bool still = world.robot().fingerSpeed() < rest_speed;
    moved |= !still;
    still_for = moved && still ? still_for + dt : 0.0;
  }
  return true;
}

ExecutionReport executeGrasp(TrialWorld& world, int target, const GraspPose& grasp, const ExecutionOptions& o) {
  ExecutionReport report;
  auto fail = [&](const Failure& f) {
    report.success = false;
    report.reason = f.reason;
    report.detail = f.detail;
    return report;
  };
  if (!grasp.position.allFinite() || !grasp.approach.allFinite() || grasp.approach.norm() < 1e-9 ||
      !std::isfinite(grasp.yaw))
    return fail({FailureReason::Unreachable, "grasp pose is not finite"});
  GraspPlan plan;
  if (auto f = planGrasp(world, grasp, o, plan, report.max_ik_position_error)) return fail(*f);

  GraspRun run(world, target, o, report);
  if (!run.approach(grasp.opening, plan) || !run.close() || !run.liftAndHold(plan)) return report;
  if (o.shake.enabled && !run.shake(plan.shake)) return report;
  if (!run.remove(plan)) return report;
  report.success = true;
  report.reason = FailureReason::None;
  report.detail =
      "grasped, held for " + std::to_string(o.hold_time) + " s" + (o.shake.enabled ? ", shaken" : "") + " and removed";
  return report;
}

}  // namespace graspbench::sim
