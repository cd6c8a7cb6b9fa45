#include "graspbench/sim/free_gripper.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "grasp_watch.hpp"

namespace graspbench::sim {

std::vector<ObjectState> objectStates(const TrialWorld& world) {
  std::vector<ObjectState> states;
  for (int i = 0; i < world.objectCount(); ++i) {
    if (world.object(i).removed) continue;
    states.push_back({world.object(i).asset_index, world.objectPose(i)});
  }
  return states;
}

namespace {

constexpr const char* kMountLink = "gripper_mount";
constexpr const char* kApproachJoint = "approach";
constexpr double kApproachTravel = 0.5;    // m either way of q = 0 (the start pose)
constexpr double kApproachEffort = 300.0;  // N: lifts the hand and a 1 kg object with a wide margin
constexpr double kApproachVelocity = 1.0;  // m/s

/// Ancestor links of `link`, from itself up to the root.
std::vector<int> ancestors(const RobotModel& m, int link) {
  std::vector<int> chain{link};
  while (link != 0) {
    link = m.joints[link - 1].parent_link;
    chain.push_back(link);
  }
  return chain;
}

/// The link that holds both finger joints (the lowest common ancestor of their parent links), -1 when none
/// does. Throws std::invalid_argument naming `where` for a finger joint the robot lacks.
int handLink(const Scene& scene, const std::string& where) {
  const RobotModel& arm = *scene.robot_model;
  int finger_parent[2];
  for (int f = 0; f < 2; ++f) {
    int joint = -1;
    try {
      joint = arm.jointIndex(scene.robot.finger_joints.at(f));
    } catch (const std::exception&) {
      throw std::invalid_argument(
          where + ": no finger joint '" +
          (f < static_cast<int>(scene.robot.finger_joints.size()) ? scene.robot.finger_joints[f] : "") + "'");
    }
    finger_parent[f] = arm.joints[joint].parent_link;
  }
  // Lowest common ancestor of the two fingers' parent links.
  const std::vector<int> left = ancestors(arm, finger_parent[0]), right = ancestors(arm, finger_parent[1]);
  int hand = -1;
  for (int l : left)
    if (std::find(right.begin(), right.end(), l) != right.end()) {
      hand = l;
      break;
    }
  return hand;
}

/// Hand link <- TCP frame at the joints' zero positions. Throws std::invalid_argument naming `where` when the
/// TCP link is missing or not below `hand`, when `hand` is the root, or when a joint between them moves.
Eigen::Isometry3d handFromTcp(const Scene& scene, int hand, const std::string& where) {
  const RobotModel& arm = *scene.robot_model;
  int tcp = -1;
  Eigen::Isometry3d tcp_link_from_frame = Eigen::Isometry3d::Identity();  // non-identity for a merged TCP frame
  try {
    const LinkFrame f = arm.frame(scene.robot.tcp_link);
    tcp = f.link;
    tcp_link_from_frame = f.link_from_frame;
  } catch (const std::exception&) {
    throw std::invalid_argument(where + ": no TCP link '" + scene.robot.tcp_link + "'");
  }
  const std::vector<int> tcp_chain = ancestors(arm, tcp);
  if (hand < 0 || std::find(tcp_chain.begin(), tcp_chain.end(), hand) == tcp_chain.end())
    throw std::invalid_argument(where + ": the TCP link '" + scene.robot.tcp_link +
                                "' is not below the link that holds both finger joints ('" +
                                (hand < 0 ? std::string("none") : arm.links[hand].name) + "')");
  if (hand == 0)
    throw std::invalid_argument(where + ": the finger joints hang from the root link; there is no hand to cut off");

  Eigen::Isometry3d hand_from_tcp = tcp_link_from_frame;
  for (int link = tcp; link != hand; link = arm.joints[link - 1].parent_link) {
    if (arm.joints[link - 1].type != JointType::Fixed)
      throw std::invalid_argument(where + ": joint '" + arm.joints[link - 1].name +
                                  "' between the hand and the TCP moves; the TCP must be fixed to the hand");
    hand_from_tcp = arm.joints[link - 1].origin * hand_from_tcp;
  }
  return hand_from_tcp;
}

/// The free hand's base: a fixed link whose frame is the TCP frame at q = 0.
Link mountLink() {
  Link mount;
  mount.name = kMountLink;
  mount.inertial.mass = 0.1;  // fixed base: its mass never moves anything
  mount.inertial.inertia = Eigen::Matrix3d::Identity() * 1e-5;
  return mount;
}

/// The prismatic joint from the mount to the hand, along the TCP's z axis.
Joint approachJoint(const Eigen::Isometry3d& hand_from_tcp) {
  Joint j;
  j.name = kApproachJoint;
  j.type = JointType::Prismatic;
  j.parent_link = 0;
  j.origin = hand_from_tcp.inverse();                   // mount (= TCP at q = 0) <- hand
  j.axis = hand_from_tcp.linear().col(2).normalized();  // the TCP's z axis in the hand frame: +q approaches
  j.lower = -kApproachTravel;
  j.upper = kApproachTravel;
  j.effort = kApproachEffort;
  j.velocity = kApproachVelocity;
  return j;
}

/// The mount link, the approach joint, then a copy of the subtree of `arm` rooted at `hand`, in the arm's
/// (topological) order, mimic joints and merged frames re-pointed at the copy. Throws std::invalid_argument
/// naming `where` when the hand already has a link or joint of the mount's or the approach joint's name.
RobotModel handSubtree(const RobotModel& arm, int hand, const Eigen::Isometry3d& hand_from_tcp,
                       const std::string& where) {
  std::vector<int> old_to_new(arm.links.size(), -1);
  RobotModel m;
  m.name = arm.name + "_free_hand";
  m.source_path = arm.source_path + " (free-floating hand)";
  m.links.push_back(mountLink());
  for (int l = hand; l < static_cast<int>(arm.links.size()); ++l) {
    if (l != hand) {
      const int parent = arm.joints[l - 1].parent_link;
      if (old_to_new[parent] < 0) continue;
    }
    if (arm.links[l].name == kMountLink)
      throw std::invalid_argument(where + ": the hand already has a link called '" + kMountLink + "'");
    old_to_new[l] = static_cast<int>(m.links.size());
    m.links.push_back(arm.links[l]);
    Joint j;
    if (l == hand) {
      j = approachJoint(hand_from_tcp);
    } else {
      j = arm.joints[l - 1];
      j.parent_link = old_to_new[j.parent_link];
      if (j.name == kApproachJoint)
        throw std::invalid_argument(where + ": the hand already has a joint called '" + kApproachJoint + "'");
    }
    j.child_link = old_to_new[l];
    if (j.mimic) j.mimic->joint = -1;  // re-pointed below, once every joint has its new index
    m.joints.push_back(j);
  }
  for (size_t k = 1; k < m.joints.size(); ++k)  // joints[0] is the approach joint
    if (const Joint& original = arm.joints[arm.jointIndex(m.joints[k].name)]; original.mimic)
      m.joints[k].mimic->joint = m.jointIndex(arm.joints[original.mimic->joint].name);
  // Frames merged into the hand's links stay findable (the TCP may be one).
  for (const LinkFrame& f : arm.merged_frames)
    if (old_to_new[f.link] >= 0) m.merged_frames.push_back(LinkFrame{f.name, old_to_new[f.link], f.link_from_frame});
  return m;
}

/// The hand alone: a fixed mount link, a prismatic joint along the TCP's z axis, then a copy of the subtree
/// rooted at the lowest common ancestor of the finger joints. The mount frame is the TCP frame at q = 0.
RobotModel handModel(const Scene& scene) {
  const RobotModel& arm = *scene.robot_model;
  const std::string where = scene.path + ": robot '" + arm.source_path + "'";
  const int hand = handLink(scene, where);
  const Eigen::Isometry3d hand_from_tcp = handFromTcp(scene, hand, where);
  return handSubtree(arm, hand, hand_from_tcp, where);
}

struct Failure {
  FailureReason reason;
  std::string detail;
};

/// Throws std::out_of_range for a bad target and std::invalid_argument for options out of range or an object
/// pose that is not finite, the message naming the option or the object and its value.
void validateTest(const std::vector<ObjectState>& objects, int target, const FreeGripperOptions& o) {
  const std::string where = "FreeGripper::test: ";
  if (target < 0 || target >= static_cast<int>(objects.size()))
    throw std::out_of_range(where + "target " + std::to_string(target) + " not in [0, " +
                            std::to_string(objects.size()) + ")");
  auto check = [&](const char* key, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
      throw std::invalid_argument(where + "options." + key + ": expected in [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "], got " + std::to_string(v));
  };
  check("start_distance", o.start_distance, 0.0, kApproachTravel);
  check("lift_height", o.lift_height, 0.0, 2 * kApproachTravel);
  if (o.start_distance - o.lift_height < -kApproachTravel)
    throw std::invalid_argument(where +
                                "options.lift_height - start_distance: expected <= " + std::to_string(kApproachTravel) +
                                " m, got " + std::to_string(o.lift_height - o.start_distance));
  check("approach_speed", o.approach_speed, 1e-3, kApproachVelocity);
  check("lift_speed", o.lift_speed, 1e-3, kApproachVelocity);
  check("grip_force", o.grip_force, 0.0, 1e4);
  check("close_speed", o.close_speed, 1e-4, 10.0);
  check("close_time", o.close_time, 0.0, 60.0);
  check("hold_time", o.hold_time, 0.0, 600.0);
  check("settle_time", o.settle_time, 0.0, 60.0);
  check("stall_tolerance", o.stall_tolerance, 1e-4, 1.0);
  for (size_t k = 0; k < objects.size(); ++k)
    if (!objects[k].pose.matrix().allFinite())
      throw std::invalid_argument(where + "objects[" + std::to_string(k) + "].pose is not finite");
}

/// The hand's motions in one test's world: steps watched for blow-ups, and moves of the approach joint.
class HandMotion {
 public:
  using Watch = std::function<std::optional<Failure>()>;

  HandMotion(TrialWorld& world, int target, const FreeGripperOptions& options)
      : w_(world), robot_(world.robot()), target_(target), o_(options), dt_(world.scene().physics.timestep) {}

  /// One step of the world, then `watch` (when given).
  std::optional<Failure> step(const Watch& watch) {
    w_.step();
    if (w_.unstable()) return Failure{FailureReason::PhysicsUnstable, "non-finite or absurd velocities"};
    if (watch) return watch();
    return std::nullopt;
  }

  /// A cosine-profile move of the approach joint to `goal` (m; smooth start and stop: no jerk on a held
  /// object), peak speed about `speed` (m/s), then a settle; `stall` fails the move when the hand lags its
  /// command (something blocks it) or does not settle at the goal.
  std::optional<Failure> move(double goal, double speed, const Watch& watch, bool stall) {
    const double from = q();
    const double duration = std::max(0.1, 1.5 * std::abs(goal - from) / speed);  // cosine peak = π/2 × mean speed
    const int steps = static_cast<int>(std::ceil(duration / dt_));
    for (int k = 1; k <= steps; ++k) {
      const double s = 0.5 - 0.5 * std::cos(M_PI * k / steps);
      const double ds = 0.5 * M_PI / steps * std::sin(M_PI * k / steps) / dt_;
      const double target_q = from + s * (goal - from);
      robot_.setArmTargets(Eigen::VectorXd::Constant(1, target_q), Eigen::VectorXd::Constant(1, ds * (goal - from)));
      if (auto f = step(watch)) return f;
      if (stall && std::abs(q() - target_q) > o_.stall_tolerance)
        return Failure{FailureReason::CollisionOnApproach,
                       w_.robotTouches(target_, true) ? "the hand was stopped on the object " +
                                                            std::to_string(goal - q()) + " m short of the grasp"
                                                      : "the hand was stopped (table or another object) " +
                                                            std::to_string(goal - q()) + " m short of the grasp"};
    }
    robot_.setArmTargets(Eigen::VectorXd::Constant(1, goal), Eigen::VectorXd::Zero(1));
    for (double t = 0; t < o_.settle_time - 1e-9; t += dt_) {
      if (std::abs(q() - goal) < 0.5 * o_.stall_tolerance && std::abs(robot_.armVelocities()[0]) < 0.01)
        return std::nullopt;
      if (auto f = step(watch)) return f;
    }
    if (stall)
      return Failure{FailureReason::CollisionOnApproach,
                     "the hand did not settle at the grasp (" + std::to_string(goal - q()) + " m short)"};
    return std::nullopt;
  }

  double timestep() const { return dt_; }

 private:
  double q() { return robot_.armPositions()[0]; }

  TrialWorld& w_;
  Robot& robot_;
  int target_;
  const FreeGripperOptions& o_;
  double dt_;
};

/// Descends from the start, closes, lifts and holds in `w` (the open hand at its start, the objects placed).
FreeGripperResult descendCloseLiftHold(TrialWorld& w, int target, const FreeGripperOptions& o) {
  FreeGripperResult result;
  auto fail = [&](FailureReason reason, const std::string& detail) {
    result.success = false;
    result.reason = reason;
    result.detail = detail;
    result.sim_seconds = w.time();
    return result;
  };
  HandMotion motion(w, target, o);
  // ---- Approach: before closing only the fingers may touch the target, and it may not be shoved far.
  const Eigen::Vector3d object_start = w.objectPose(target).translation();
  detail::GraspWatch watch(w, target, o);
  auto approach_watch = [&]() -> std::optional<Failure> {
    if (auto f = watch.approach("hand")) return Failure{f->reason, f->detail};
    return std::nullopt;
  };
  if (auto f = motion.move(o.start_distance, o.approach_speed, approach_watch, true))
    return fail(f->reason, f->detail + " (approach)");

  // ---- Close under the force limit, the hand holding still.
  if (auto f = watch.close(result.after_close))
    return fail(f->reason, f->detail + (f->reason == FailureReason::PhysicsUnstable ? " (close)" : ""));

  // ---- Lift and hold: contact kept (brief solver chatter allowed), the object up and not sliding.
  auto contact_watch = [&]() -> std::optional<Failure> {
    if (auto f = watch.contact(FailureReason::SlippedDuringHold)) return Failure{f->reason, f->detail};
    return std::nullopt;
  };
  if (auto f = motion.move(o.start_distance - o.lift_height, o.lift_speed, contact_watch, false))
    return fail(f->reason, f->detail + " (lift)");
  if (!watch.startHold()) return fail(FailureReason::SlippedDuringHold, "the object did not leave the table");
  auto hold_watch = [&]() -> std::optional<Failure> {
    if (auto f = watch.hold()) return Failure{f->reason, f->detail};
    return std::nullopt;
  };
  for (double t = 0; t < o.hold_time - 1e-9; t += motion.timestep())
    if (auto f = motion.step(hold_watch)) return fail(f->reason, f->detail + " (hold)");
  result.after_hold = w.fingerContact(target);
  result.object_rise = w.objectPose(target).translation().z() - object_start.z();
  result.success = true;
  result.reason = FailureReason::None;
  result.detail = "grasped, lifted and held for " + std::to_string(o.hold_time) + " s";
  result.sim_seconds = w.time();
  return result;
}

}  // namespace

struct FreeGripper::Impl {
  Scene hand_scene;  ///< the scene with the hand model in place of the arm; base_pose set per test
};

FreeGripper::FreeGripper(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  if (!scene.robot_model) throw std::invalid_argument("FreeGripper: scene '" + scene.path + "' has no loaded robot");
  Scene s = scene;
  s.robot_model = std::make_shared<const RobotModel>(handModel(scene));
  s.robot.arm_base_link = kMountLink;
  s.robot.home = Eigen::VectorXd::Zero(1);
  s.robot.base_pose = Eigen::Isometry3d::Identity();
  s.gripper = GripperModel::fromRobot(*s.robot_model, s.robot);  // the same numbers, indices into the hand model
  impl_->hand_scene = std::move(s);
}

FreeGripper::~FreeGripper() = default;
FreeGripper::FreeGripper(FreeGripper&&) noexcept = default;

FreeGripperResult FreeGripper::test(const std::vector<ObjectState>& objects, int target, const GraspPose& grasp,
                                    const FreeGripperOptions& o) const {
  validateTest(objects, target, o);
  if (!grasp.position.allFinite() || !grasp.approach.allFinite() || grasp.approach.norm() < 1e-9 ||
      !std::isfinite(grasp.yaw) || !std::isfinite(grasp.opening)) {
    FreeGripperResult result;
    result.reason = FailureReason::CollisionOnApproach;
    result.detail = "grasp pose is not finite";
    return result;
  }
  // The world: this test's own copy of the hand scene, the mount where the TCP starts.
  const Eigen::Vector3d approach = grasp.approach.normalized();
  Eigen::Isometry3d start = grasp.tcpPose();
  start.translation() -= o.start_distance * approach;
  Scene scene = impl_->hand_scene;
  scene.robot.base_pose = start;
  TrialWorld w(scene);
  Robot& robot = w.robot();
  const GripperModel& gripper = robot.gripper();
  robot.resetPosture(Eigen::VectorXd::Zero(1), std::clamp(grasp.opening, 0.0, gripper.max_opening));
  for (const ObjectState& s : objects) w.addObject(s.asset_index, s.pose);
  return descendCloseLiftHold(w, target, o);
}

}  // namespace graspbench::sim
