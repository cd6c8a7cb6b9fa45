#pragma once
// The per-trial physical state: a Bullet multibody world holding the table, the robot and the objects.
// Built from an immutable Scene; one TrialWorld per trial (rebuilding, not rewinding, is what makes trials
// bitwise reproducible: Bullet keeps warm-starting caches that a rewind would not clear).

#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspbench/sim/kinematics.hpp"
#include "graspbench/sim/scene.hpp"

namespace graspbench::sim {

/// Normal force pressing each finger onto one object, summed over its contact points.
struct FingerContact {
  double left_n = 0;   ///< N
  double right_n = 0;  ///< N
  int left_points = 0;
  int right_points = 0;
  bool both(double threshold_n) const { return left_n > threshold_n && right_n > threshold_n; }
};

/// What the physics engine holds for one object's body (TrialWorld::objectBodyProperties).
struct BodyProperties {
  double mass = 0;  ///< kg
  /// kg·m², the moments about the body's principal axes (the diagonal of its inertia in the principal frame)
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();
  double friction = 0;           ///< Coulomb coefficient (ObjectSpec::friction)
  double rolling_friction = 0;   ///< ObjectSpec::rolling_friction
  double spinning_friction = 0;  ///< ObjectSpec::spinning_friction
  double restitution = 0;        ///< ObjectSpec::restitution
};

/// One object instance in a world.
struct PlacedObject {
  int asset_index = -1;                                                ///< index into Scene::objects
  Eigen::Isometry3d body_from_object = Eigen::Isometry3d::Identity();  ///< principal frame <- mesh-COM frame
  bool removed = false;  ///< taken out of the world (cleared in clutter rounds)
};

class TrialWorld;

/// The arm and gripper as a Bullet multibody with joint motors.
class Robot {
 public:
  ~Robot();
  const ArmKinematics& kinematics() const { return *kinematics_; }
  int armDof() const { return kinematics_->dof(); }
  Eigen::VectorXd armPositions() const;
  Eigen::VectorXd armVelocities() const;
  /// The URDF's velocity limit of each arm dof, in chain order, rad/s.
  const Eigen::VectorXd& armVelocityLimits() const { return arm_velocity_limits_; }
  /// Position targets for the arm motors (rad), with feed-forward velocities (rad/s).
  void setArmTargets(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot);
  /// Teleports the arm and fingers (no dynamics); motors target the new posture.
  void resetPosture(const Eigen::VectorXd& q, double opening_m);
  /// Fingers move to a total opening (m) under position control with their full force. A finger that mimics
  /// the other (GripperModel::mimic_follower) is also held to it by a gear constraint.
  void setFingerOpening(double opening_m);
  /// Fingers close at `speed` (m/s) pushing with at most `max_force` (N) each: a force-limited grip.
  void closeFingers(double max_force_n, double speed_mps);
  /// Fingers press with exactly `force_n` (N) each, as a joint force applied every step instead of a motor: the
  /// grip of a force-controlled gripper once it has closed, exact whatever the solver's iteration count.
  void holdFingersWithForce(double force_n);
  double fingerOpening() const;                   ///< m, distance between the pads' inner faces
  std::array<double, 2> fingerPositions() const;  ///< the finger joints' positions (left, right), m
  /// The faster of the two fingers' joint speeds, m/s.
  double fingerSpeed() const;
  /// TCP pose in the world (from Bullet's link state).
  Eigen::Isometry3d tcpPose() const;
  /// Link frame (URDF link frame, not the COM frame) of model link `link` in the world.
  Eigen::Isometry3d linkPose(int link) const;
  /// World <- arm base link (the frame kinematics() works in).
  Eigen::Isometry3d armBasePose() const;
  /// Adds `effort` (N for a prismatic joint, N·m for a revolute one) to joint `joint` (an index into
  /// RobotModel::joints) for the next step only: the engine clears applied forces after every step. Throws
  /// std::out_of_range for an index outside the model's joints.
  void addJointEffort(int joint, double effort);
  const RobotModel& model() const { return *model_; }
  /// The gripper read from the URDF (Scene::gripper; read from the model when a scene built in code has none).
  const GripperModel& gripper() const { return gripper_; }
  /// Each finger joint's position target for a total opening (m), left then right, within its limits.
  std::array<double, 2> fingerTargets(double opening_m) const;

 private:
  friend class TrialWorld;
  struct Impl;  ///< the Bullet multibody, its colliders and motors (kept out of this header)
  Robot();
  std::unique_ptr<Impl> impl_;
  const RobotModel* model_ = nullptr;
  GripperModel gripper_;
  std::unique_ptr<ArmKinematics> kinematics_;
  std::vector<int> arm_links_;  ///< multibody link index of each arm dof
  Eigen::VectorXd arm_velocity_limits_;
  int finger_links_[2] = {-1, -1};
  std::vector<Eigen::Isometry3d> com_from_link_;  ///< per model link: COM frame <- link frame
  std::vector<double> arm_max_impulse_;
  double finger_max_impulse_ = 0;
  double finger_hold_force_ = 0;  ///< N per finger applied each step by holdFingersWithForce; 0 = motors
  double timestep_ = 1.0 / 240.0;
  int tcp_link_ = -1;
  int arm_base_link_ = 0;
  /// Set when the TCP or the arm base is a merged frame (RobotModel::frame()): host link <- frame.
  std::optional<Eigen::Isometry3d> tcp_offset_, arm_base_offset_;
};

class TrialWorld {
 public:
  explicit TrialWorld(const Scene& scene);
  ~TrialWorld();
  TrialWorld(const TrialWorld&) = delete;
  TrialWorld& operator=(const TrialWorld&) = delete;

  const Scene& scene() const { return scene_; }
  Robot& robot() { return robot_; }
  const Robot& robot() const { return robot_; }

  /// Adds an instance of Scene::objects[asset_index] with its mesh-COM frame at `world_from_object`.
  int addObject(int asset_index, const Eigen::Isometry3d& world_from_object);
  /// Draws the scene's object count and places them (random asset, position, yaw), then settles.
  /// Placement and asset choice consume `rng` only, in a fixed order.
  void placeObjects(std::mt19937_64& rng);
  /// Takes object i out of the simulation (kept in the list, marked removed).
  void removeObject(int i);
  int objectCount() const { return static_cast<int>(objects_.size()); }
  const PlacedObject& object(int i) const { return objects_.at(i); }
  const ObjectAsset& objectAsset(int i) const { return *scene_.objects.at(objects_.at(i).asset_index); }
  /// World pose of object i's mesh-COM frame (mesh axes, origin at the centre of mass).
  Eigen::Isometry3d objectPose(int i) const;
  Eigen::Vector3d objectLinearVelocity(int i) const;
  /// Mass, inertia and contact coefficients the engine holds for object i.
  BodyProperties objectBodyProperties(int i) const;
  /// Lowest point of object i's collision geometry in the world, m.
  double objectBottomZ(int i) const;
  /// Highest point of object i's collision shape (world z, m).
  double objectTopZ(int i) const;

  /// Advances the simulation by n steps of the scene's timestep.
  void step(int n = 1);
  void stepFor(double seconds) { step(static_cast<int>(std::ceil(seconds / scene_.physics.timestep - 1e-9))); }
  /// Steps for at most `max_seconds`, stopping once every present object has been slower than `rest_speed`
  /// (m/s; its angular speed counts as the speed of a point 5 cm from its centre) for `rest_time` seconds.
  /// rest_speed <= 0 steps the whole time. Returns the simulated seconds.
  double settle(double max_seconds, double rest_speed, double rest_time);
  double time() const { return time_; }
  /// True once any body has a non-finite or absurd (> 50 m/s) velocity.
  bool unstable() const;

  /// Normal forces of the fingers on object i (from this step's contact manifolds).
  FingerContact fingerContact(int i) const;
  /// True when object i touches any robot link other than the finger pads... or any robot link at all when
  /// `include_fingers` is set.
  bool robotTouches(int i, bool include_fingers) const;
  /// True when object i touches the table.
  bool onTable(int i) const;

 private:
  struct Bullet;
  /// Puts the scene's robot into the world, in its home posture, by stages: its model, gripper and frames; the
  /// multibody; one collider per link with collision geometry; every movable joint's limit and motor; the gear
  /// that holds a mimicking finger to the other.
  void buildRobot();
  void setUpRobotModel();
  void addRobotColliders();
  void addRobotMotors();
  void addFingerGear();
  /// Scatter and packed placement: `count` objects standing as authored, apart by min_separation; an object
  /// for which no free spot is found in 100 draws is left out rather than put into another one.
  void placeStanding(std::mt19937_64& rng, int count, bool packed);
  /// Pile placement: `count` objects in random orientations dropped one at a time into a walled box over the
  /// region, each settling before the next; then the walls go and the pile settles again. Objects that end up
  /// off the table or outside the workspace are removed (PlacedObject::removed).
  void placePile(std::mt19937_64& rng, int count);
  const Scene& scene_;
  std::unique_ptr<Bullet> bt_;
  Robot robot_;
  std::vector<PlacedObject> objects_;
  double time_ = 0;
};

}  // namespace graspbench::sim
