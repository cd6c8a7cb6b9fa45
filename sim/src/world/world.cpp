#include "graspbench/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "world/bullet_world.hpp"

namespace graspbench::sim {

using detail::toBt;
using detail::toEigen;

namespace {

/// Principal axes of an inertia tensor: returns R (columns = axes, right-handed) and the diagonal.
std::pair<Eigen::Matrix3d, Eigen::Vector3d> principalAxes(const Eigen::Matrix3d& inertia) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(0.5 * (inertia + inertia.transpose()));
  Eigen::Matrix3d r = solver.eigenvectors();
  if (r.determinant() < 0) r.col(2) = -r.col(2);
  return {r, solver.eigenvalues().cwiseMax(1e-9)};
}

std::unique_ptr<btCollisionShape> geometryShape(const Geometry& g) {
  switch (g.type) {
    case Geometry::Type::Box:
      return std::make_unique<btBoxShape>(toBt(Eigen::Vector3d(0.5 * g.box_size)));
    case Geometry::Type::Cylinder:
      return std::make_unique<btCylinderShapeZ>(
          btVector3(btScalar(g.radius), btScalar(g.radius), btScalar(0.5 * g.length)));
    case Geometry::Type::Sphere:
      return std::make_unique<btSphereShape>(btScalar(g.radius));
    case Geometry::Type::Mesh: {
      TriangleMesh mesh = loadMesh(g.mesh_path, 1.0);
      auto hull = std::make_unique<btConvexHullShape>();
      hull->setMargin(0.001);
      for (const auto& v : convexHull(mesh)) hull->addPoint(toBt(Eigen::Vector3d(v.cwiseProduct(g.mesh_scale))), false);
      hull->recalcLocalAabb();
      return hull;
    }
  }
  return nullptr;
}

/// The robot's links as Bullet sees them: each link's Bullet frame is its centre of mass with principal axes.
struct LinkInertials {
  std::vector<Eigen::Isometry3d> link_from_com;  ///< per model link: link frame <- COM frame
  std::vector<Eigen::Isometry3d> com_from_link;  ///< per model link: COM frame <- link frame
  std::vector<Eigen::Vector3d> inertia_diag;     ///< per model link: principal moments, kg·m²
  std::vector<double> mass;                      ///< per model link, kg
};

LinkInertials linkInertials(const RobotModel& m) {
  const int n_links = static_cast<int>(m.links.size());
  LinkInertials out;
  out.link_from_com.resize(n_links);
  out.com_from_link.resize(n_links);
  out.inertia_diag.resize(n_links);
  out.mass.resize(n_links);
  for (int i = 0; i < n_links; ++i) {
    const Inertial& in = m.links[i].inertial;
    // Massless helper links (e.g. the TCP frame) get a token mass: Featherstone needs invertible links.
    out.mass[i] = in.mass > 0 ? in.mass : 1e-3;
    const Eigen::Matrix3d inertia = in.mass > 0 ? in.inertia : Eigen::Matrix3d::Identity() * 1e-7;
    auto [axes, diag] = principalAxes(inertia);
    Eigen::Isometry3d principal = Eigen::Isometry3d::Identity();
    principal.linear() = axes;
    out.link_from_com[i] = in.origin * principal;
    out.inertia_diag[i] = diag;
    out.com_from_link[i] = out.link_from_com[i].inverse();
  }
  return out;
}

/// Sets up multibody link k, the child of model joint `j` (= joints[k]), between the two links' COM frames.
void setUpJointLink(btMultiBody& body, int k, const Joint& j, const LinkInertials& inertials) {
  const int child = j.child_link, parent = j.parent_link;
  const Eigen::Isometry3d& pc = inertials.link_from_com[parent];  // parent link <- parent COM
  const Eigen::Isometry3d& cc = inertials.link_from_com[child];   // child link <- child COM
  // Rotation taking parent-COM coordinates to child-COM coordinates at q = 0.
  const Eigen::Matrix3d rot_parent_to_this = (cc.linear().transpose() * j.origin.linear().transpose() * pc.linear());
  const Eigen::Vector3d parent_com_to_pivot = pc.linear().transpose() * (j.origin.translation() - pc.translation());
  const Eigen::Vector3d pivot_to_com = cc.linear().transpose() * cc.translation();
  const Eigen::Vector3d axis = cc.linear().transpose() * j.axis;
  // btQuaternion built from the matrix maps parent to this frame (Bullet's rotParentToThis convention).
  const btQuaternion q = toBt(rot_parent_to_this);
  const int bt_parent = parent - 1;
  const btScalar mass = btScalar(inertials.mass[child]);
  const btVector3 inertia = toBt(inertials.inertia_diag[child]);
  switch (j.type) {
    case JointType::Revolute:
      body.setupRevolute(k, mass, inertia, bt_parent, q, toBt(axis), toBt(parent_com_to_pivot), toBt(pivot_to_com),
                         true);
      break;
    case JointType::Prismatic:
      body.setupPrismatic(k, mass, inertia, bt_parent, q, toBt(axis), toBt(parent_com_to_pivot), toBt(pivot_to_com),
                          true);
      break;
    case JointType::Fixed:
      body.setupFixed(k, mass, inertia, bt_parent, q, toBt(parent_com_to_pivot), toBt(pivot_to_com), true);
      break;
  }
  body.getLink(k).m_jointDamping = btScalar(j.damping);
  body.getLink(k).m_jointFriction = btScalar(j.friction);
}

/// The robot as a fixed-base multibody with its root link at `world_from_root`: one multibody link per model
/// joint, finalized, not yet in a world.
std::unique_ptr<btMultiBody> robotMultiBody(const RobotModel& m, const Eigen::Isometry3d& world_from_root,
                                            const LinkInertials& inertials) {
  const int n_links = static_cast<int>(m.links.size());
  auto body = std::make_unique<btMultiBody>(n_links - 1, btScalar(inertials.mass[0]), toBt(inertials.inertia_diag[0]),
                                            true, false);
  const Eigen::Isometry3d world_from_base_com = world_from_root * inertials.link_from_com[0];
  body->setBasePos(toBt(Eigen::Vector3d(world_from_base_com.translation())));
  body->setWorldToBaseRot(toBt(Eigen::Matrix3d(world_from_base_com.linear())).inverse());
  for (int k = 0; k < n_links - 1; ++k) setUpJointLink(*body, k, m.joints[k], inertials);
  body->finalizeMultiDof();
  body->setHasSelfCollision(false);
  body->setLinearDamping(0);
  body->setAngularDamping(0);
  body->setUseGyroTerm(true);
  body->setCanSleep(false);
  return body;
}

/// A link's collision shapes as one compound in its COM frame; the children go to `shapes`, which owns them.
std::unique_ptr<btCompoundShape> linkCompound(const Link& link, const Eigen::Isometry3d& com_from_link,
                                              std::vector<std::unique_ptr<btCollisionShape>>& shapes) {
  auto compound = std::make_unique<btCompoundShape>();
  for (const Geometry& g : link.collisions) {
    auto shape = geometryShape(g);
    shape->setMargin(std::min<btScalar>(shape->getMargin(), btScalar(0.001)));
    compound->addChildShape(toBt(com_from_link * g.origin), shape.get());
    shapes.push_back(std::move(shape));
  }
  return compound;
}

constexpr double kPadFriction = 1.0;            // fingers' rubber pads; Bullet multiplies it with the object's μ
constexpr double kPadSpinningFriction = 0.003;  // torsional friction (m) keeps a pinched object from pivoting
constexpr double kMaxSaneSpeed = 50.0;          // m/s; beyond this the simulation has blown up
constexpr double kFallenBelowTable = 0.5;       // m below the table top at which a falling object is taken out

}  // namespace

// ---------------------------------------------------------------------------------------------- Robot

struct Robot::Impl {
  btMultiBody* body = nullptr;                        ///< owned by TrialWorld::Bullet
  std::vector<btMultiBodyJointMotor*> arm_motors;     ///< chain order
  std::vector<btMultiBodyJointMotor*> finger_motors;  ///< left, right
  std::vector<const btCollisionObject*> left_colliders, right_colliders, all_colliders;

  bool isCollider(const btCollisionObject* o) const {
    return std::find(all_colliders.begin(), all_colliders.end(), o) != all_colliders.end();
  }
  bool isLeftFinger(const btCollisionObject* o) const {
    return std::find(left_colliders.begin(), left_colliders.end(), o) != left_colliders.end();
  }
  bool isRightFinger(const btCollisionObject* o) const {
    return std::find(right_colliders.begin(), right_colliders.end(), o) != right_colliders.end();
  }
};

Robot::Robot() : impl_(std::make_unique<Impl>()) {}
Robot::~Robot() = default;

std::array<double, 2> Robot::fingerTargets(double opening_m) const {
  const GripperModel& g = gripper_;
  std::array<double, 2> q{0.5 * (opening_m - g.closed_gap), 0.5 * (opening_m - g.closed_gap)};
  if (g.mimic_follower >= 0) {
    // q_follower = m·q_driver + c and the two add up to the opening less the closed gap.
    const int fo = g.mimic_follower, dr = 1 - fo;
    q[dr] = (opening_m - g.closed_gap - g.mimic_offset) / (1 + g.mimic_multiplier);
    q[fo] = g.mimic_multiplier * q[dr] + g.mimic_offset;
  }
  for (int k = 0; k < 2; ++k) {
    const Joint& joint = model_->joints[finger_links_[k]];
    q[k] = std::clamp(q[k], joint.lower, joint.upper);
  }
  return q;
}

Eigen::VectorXd Robot::armPositions() const {
  Eigen::VectorXd q(arm_links_.size());
  for (size_t i = 0; i < arm_links_.size(); ++i) q[i] = impl_->body->getJointPos(arm_links_[i]);
  return q;
}

Eigen::VectorXd Robot::armVelocities() const {
  Eigen::VectorXd v(arm_links_.size());
  for (size_t i = 0; i < arm_links_.size(); ++i) v[i] = impl_->body->getJointVel(arm_links_[i]);
  return v;
}

void Robot::setArmTargets(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  if (q.size() != static_cast<Eigen::Index>(arm_links_.size()) || qdot.size() != q.size())
    throw std::invalid_argument("Robot::setArmTargets: expected " + std::to_string(arm_links_.size()) +
                                " joint values, got " + std::to_string(q.size()));
  for (size_t i = 0; i < arm_links_.size(); ++i) {
    btMultiBodyJointMotor* motor = impl_->arm_motors[i];
    motor->setPositionTarget(btScalar(q[i]), btScalar(0.3));
    motor->setVelocityTarget(btScalar(qdot[i]), btScalar(1.0));
  }
}

void Robot::resetPosture(const Eigen::VectorXd& q, double opening_m) {
  if (q.size() != static_cast<Eigen::Index>(arm_links_.size()))
    throw std::invalid_argument("Robot::resetPosture: expected " + std::to_string(arm_links_.size()) +
                                " joint values, got " + std::to_string(q.size()));
  for (size_t i = 0; i < arm_links_.size(); ++i) {
    impl_->body->setJointPos(arm_links_[i], btScalar(q[i]));
    impl_->body->setJointVel(arm_links_[i], 0);
  }
  const std::array<double, 2> finger_q = fingerTargets(opening_m);
  for (int k = 0; k < 2; ++k) {
    impl_->body->setJointPos(finger_links_[k], btScalar(finger_q[k]));
    impl_->body->setJointVel(finger_links_[k], 0);
  }
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  impl_->body->forwardKinematics(scratch_q, scratch_m);
  impl_->body->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  setArmTargets(q, Eigen::VectorXd::Zero(q.size()));
  setFingerOpening(opening_m);
}

void Robot::setFingerOpening(double opening_m) {
  finger_hold_force_ = 0;
  const std::array<double, 2> targets = fingerTargets(opening_m);
  for (int k = 0; k < 2; ++k) {
    btMultiBodyJointMotor* motor = impl_->finger_motors[k];
    motor->setPositionTarget(btScalar(targets[k]), btScalar(0.2));
    motor->setVelocityTarget(0, btScalar(1.0));
    motor->setMaxAppliedImpulse(btScalar(finger_max_impulse_));
  }
}

void Robot::holdFingersWithForce(double force_n) {
  for (int k = 0; k < 2; ++k) impl_->finger_motors[k]->setMaxAppliedImpulse(0);
  finger_hold_force_ = force_n;
}

void Robot::closeFingers(double max_force_n, double speed_mps) {
  finger_hold_force_ = 0;
  const GripperModel& g = gripper_;
  for (int k = 0; k < 2; ++k) {
    btMultiBodyJointMotor* motor = impl_->finger_motors[k];
    // A mimicking finger closes at its multiple of the driver's speed, so the motors agree with the gear.
    const double speed = std::abs(speed_mps) * (k == g.mimic_follower ? g.mimic_multiplier : 1.0);
    motor->setPositionTarget(0, 0);  // pure velocity control: push until the force limit balances contact
    motor->setVelocityTarget(btScalar(-speed), btScalar(1.0));
    motor->setMaxAppliedImpulse(btScalar(max_force_n * timestep_));
  }
}

double Robot::fingerSpeed() const {
  return std::max(std::abs(impl_->body->getJointVel(finger_links_[0])),
                  std::abs(impl_->body->getJointVel(finger_links_[1])));
}

std::array<double, 2> Robot::fingerPositions() const {
  return {double(impl_->body->getJointPos(finger_links_[0])), double(impl_->body->getJointPos(finger_links_[1]))};
}

double Robot::fingerOpening() const {
  return impl_->body->getJointPos(finger_links_[0]) + impl_->body->getJointPos(finger_links_[1]) + gripper_.closed_gap;
}

Eigen::Isometry3d Robot::linkPose(int link) const {
  if (link < 0 || link >= static_cast<int>(model_->links.size()))
    throw std::out_of_range("Robot::linkPose: no link " + std::to_string(link));
  const btTransform world_from_com =
      link == 0 ? impl_->body->getBaseWorldTransform() : impl_->body->getLink(link - 1).m_cachedWorldTransform;
  return toEigen(world_from_com) * com_from_link_[link];
}

Eigen::Isometry3d Robot::tcpPose() const {
  return tcp_offset_ ? linkPose(tcp_link_) * *tcp_offset_ : linkPose(tcp_link_);
}
Eigen::Isometry3d Robot::armBasePose() const {
  return arm_base_offset_ ? linkPose(arm_base_link_) * *arm_base_offset_ : linkPose(arm_base_link_);
}

void Robot::addJointEffort(int joint, double effort) {
  if (joint < 0 || joint >= impl_->body->getNumLinks())
    throw std::out_of_range("Robot::addJointEffort: no joint " + std::to_string(joint));
  impl_->body->addJointTorque(joint, btScalar(effort));
}

// ---------------------------------------------------------------------------------------------- World

TrialWorld::TrialWorld(const Scene& scene) : scene_(scene), bt_(std::make_unique<Bullet>()) {
  if (!scene.robot_model) throw std::invalid_argument("TrialWorld: scene '" + scene.path + "' has no loaded robot");
  btMultiBodyDynamicsWorld& w = *bt_->world;
  w.setGravity(toBt(scene.physics.gravity));
  w.getSolverInfo().m_numIterations = scene.physics.solver_iterations;
  w.getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;

  // Table: a static box.
  const TableSettings& t = scene.table;
  auto table_shape = std::make_unique<btBoxShape>(toBt(Eigen::Vector3d(0.5 * t.size)));
  btTransform table_pose(btQuaternion::getIdentity(), toBt(t.position));
  bt_->table_state = std::make_unique<btDefaultMotionState>(table_pose);
  btRigidBody::btRigidBodyConstructionInfo info(0, bt_->table_state.get(), table_shape.get());
  info.m_friction = btScalar(t.friction);
  auto table = std::make_unique<btRigidBody>(info);
  bt_->table = table.get();
  w.addRigidBody(table.get());
  bt_->shapes.push_back(std::move(table_shape));
  bt_->objects.push_back(std::move(table));

  buildRobot();
}

TrialWorld::~TrialWorld() = default;

void TrialWorld::buildRobot() {
  const RobotModel& m = *scene_.robot_model;
  const RobotSettings& rs = scene_.robot;
  Robot& r = robot_;
  setUpRobotModel();
  const LinkInertials inertials = linkInertials(m);
  r.com_from_link_ = inertials.com_from_link;
  auto body = robotMultiBody(m, rs.base_pose, inertials);
  bt_->world->addMultiBody(body.get());
  r.impl_->body = body.get();
  bt_->robot = std::move(body);  // the stages below find it there
  addRobotColliders();
  addRobotMotors();
  addFingerGear();

  Eigen::VectorXd home = rs.home.size() ? rs.home : 0.5 * (r.kinematics_->lowerLimits() + r.kinematics_->upperLimits());
  r.resetPosture(home, r.gripper_.max_opening);
}

void TrialWorld::setUpRobotModel() {
  const RobotModel& m = *scene_.robot_model;
  const RobotSettings& rs = scene_.robot;
  Robot& r = robot_;
  r.model_ = &m;
  // Scene::load fills Scene::gripper; a scene put together in code may leave it to be read here.
  r.gripper_ = scene_.gripper.finger_joints[0] >= 0 ? scene_.gripper : GripperModel::fromRobot(m, rs);
  r.timestep_ = scene_.physics.timestep;
  r.kinematics_ = std::make_unique<ArmKinematics>(m, rs.arm_base_link, rs.tcp_link);
  const LinkFrame tcp = m.frame(rs.tcp_link), arm_base = m.frame(rs.arm_base_link);
  r.tcp_link_ = tcp.link;
  r.arm_base_link_ = arm_base.link;
  if (m.links[tcp.link].name != rs.tcp_link) r.tcp_offset_ = tcp.link_from_frame;
  if (m.links[arm_base.link].name != rs.arm_base_link) r.arm_base_offset_ = arm_base.link_from_frame;
  for (const Joint& j : m.joints)
    if (j.mimic && j.name != rs.finger_joints[0] && j.name != rs.finger_joints[1])
      throw std::invalid_argument(m.source_path + ": joint '" + j.name +
                                  "' has a <mimic>; only a finger joint may mimic");
  for (int f = 0; f < 2; ++f) r.finger_links_[f] = m.jointIndex(rs.finger_joints[f]);
}

void TrialWorld::addRobotColliders() {
  const RobotModel& m = *scene_.robot_model;
  Robot& r = robot_;
  btMultiBody* body = bt_->robot.get();
  btMultiBodyDynamicsWorld& w = *bt_->world;
  const int* finger_joint = r.finger_links_;
  // Colliders: one compound per link with collision geometry. They live in the default group (a link whose
  // colliders are all in the static group drops out of the simulation island and its motor is skipped).
  for (int i = 0; i < static_cast<int>(m.links.size()); ++i) {
    const Link& link = m.links[i];
    if (link.collisions.empty()) continue;
    auto compound = linkCompound(link, r.com_from_link_[i], bt_->shapes);
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body, i - 1);
    collider->setCollisionShape(compound.get());
    const bool is_finger = (i - 1 == finger_joint[0]) || (i - 1 == finger_joint[1]);
    collider->setFriction(btScalar(is_finger ? kPadFriction : 0.5));
    if (is_finger) {
      collider->setSpinningFriction(btScalar(kPadSpinningFriction));
      collider->setCollisionFlags(collider->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    }
    if (i == 0)
      body->setBaseCollider(collider.get());
    else
      body->getLink(i - 1).m_collider = collider.get();
    if (i == 0) {
      // The base is fixed: contacts between it and the static table could never move anything, yet the bolted-down
      // base plate touches the table top every step and its contact rows cost solver iterations. Objects still hit it.
      w.addCollisionObject(collider.get(), btBroadphaseProxy::DefaultFilter,
                           btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    } else {
      w.addCollisionObject(collider.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    }
    r.impl_->all_colliders.push_back(collider.get());
    if (i - 1 == finger_joint[0]) r.impl_->left_colliders.push_back(collider.get());
    if (i - 1 == finger_joint[1]) r.impl_->right_colliders.push_back(collider.get());
    bt_->shapes.push_back(std::move(compound));
    bt_->objects.push_back(std::move(collider));
  }
}

void TrialWorld::addRobotMotors() {
  const RobotModel& m = *scene_.robot_model;
  Robot& r = robot_;
  btMultiBody* body = bt_->robot.get();
  btMultiBodyDynamicsWorld& w = *bt_->world;
  // Limits and motors for every movable joint.
  const auto& chain = r.kinematics_->jointIndices();
  for (int k = 0; k < static_cast<int>(m.links.size()) - 1; ++k) {
    const Joint& j = m.joints[k];
    if (j.type == JointType::Fixed) continue;
    auto limit = std::make_unique<btMultiBodyJointLimitConstraint>(body, k, btScalar(j.lower), btScalar(j.upper));
    w.addMultiBodyConstraint(limit.get());
    bt_->constraints.push_back(std::move(limit));
    const double max_impulse = j.effort * scene_.physics.timestep;
    auto motor = std::make_unique<btMultiBodyJointMotor>(body, k, 0, btScalar(max_impulse));
    w.addMultiBodyConstraint(motor.get());
    const bool in_arm = std::find(chain.begin(), chain.end(), k) != chain.end();
    if (in_arm) {
      r.arm_links_.push_back(k);
      r.impl_->arm_motors.push_back(motor.get());
      r.arm_max_impulse_.push_back(max_impulse);
    }
    bt_->constraints.push_back(std::move(motor));
  }
  // Arm motors were pushed in model order; order them like the kinematic chain.
  std::vector<int> order(chain.size());
  for (size_t c = 0; c < chain.size(); ++c)
    order[c] = static_cast<int>(std::find(r.arm_links_.begin(), r.arm_links_.end(), chain[c]) - r.arm_links_.begin());
  std::vector<int> links;
  std::vector<btMultiBodyJointMotor*> motors;
  for (int o : order) {
    links.push_back(r.arm_links_[o]);
    motors.push_back(r.impl_->arm_motors[o]);
  }
  r.arm_links_ = links;
  r.impl_->arm_motors = motors;
  r.arm_velocity_limits_.resize(static_cast<Eigen::Index>(links.size()));
  for (size_t i = 0; i < links.size(); ++i) r.arm_velocity_limits_[Eigen::Index(i)] = m.joints[links[i]].velocity;
  for (int f = 0; f < 2; ++f) {
    for (auto& c : bt_->constraints)
      if (auto* motor = dynamic_cast<btMultiBodyJointMotor*>(c.get()); motor && motor->getLinkA() == r.finger_links_[f])
        r.impl_->finger_motors.push_back(motor);
    r.finger_max_impulse_ = m.joints[r.finger_links_[f]].effort * scene_.physics.timestep;
  }
}

void TrialWorld::addFingerGear() {
  const RobotModel& m = *scene_.robot_model;
  const Robot& r = robot_;
  const int fo = r.gripper_.mimic_follower;
  if (fo < 0) return;
  btMultiBody* body = bt_->robot.get();
  // <mimic>: a gear constraint holds q_follower = multiplier · q_driver + offset (Bullet's row reads
  // q_A·1 + q_B·ratio = target, with A the follower and B the driver).
  const int follower = r.finger_links_[fo], driver = r.finger_links_[1 - fo];
  auto gear =
      std::make_unique<btMultiBodyGearConstraint>(body, follower, body, driver, btVector3(0, 0, 0), btVector3(0, 0, 0),
                                                  btMatrix3x3::getIdentity(), btMatrix3x3::getIdentity());
  gear->setGearRatio(btScalar(-r.gripper_.mimic_multiplier));
  gear->setRelativePositionTarget(btScalar(r.gripper_.mimic_offset));
  gear->setErp(btScalar(0.2));
  gear->setMaxAppliedImpulse(btScalar(10 * m.joints[follower].effort * scene_.physics.timestep));
  bt_->world->addMultiBodyConstraint(gear.get());
  bt_->constraints.push_back(std::move(gear));
}

int TrialWorld::addObject(int asset_index, const Eigen::Isometry3d& world_from_object) {
  if (asset_index < 0 || asset_index >= static_cast<int>(scene_.objects.size()))
    throw std::out_of_range("TrialWorld::addObject: asset index " + std::to_string(asset_index) + " not in [0, " +
                            std::to_string(scene_.objects.size()) + ")");
  const ObjectAsset& asset = *scene_.objects[asset_index];
  auto [axes, diag] = principalAxes(asset.inertia);
  Eigen::Isometry3d object_from_body = Eigen::Isometry3d::Identity();
  object_from_body.linear() = axes;
  auto compound = std::make_unique<btCompoundShape>();
  const Eigen::Isometry3d body_from_object = object_from_body.inverse();
  for (const auto& piece : asset.collision_hulls.empty() ? asset.collision_pieces : asset.collision_hulls) {
    auto hull = std::make_unique<btConvexHullShape>();
    hull->setMargin(
        btScalar(kObjectCollisionMargin));  // before the AABB is cached: Bullet's default 4 cm would inflate it
    for (const auto& v : piece) hull->addPoint(toBt(Eigen::Vector3d(body_from_object * v)), false);
    hull->recalcLocalAabb();
    compound->addChildShape(btTransform::getIdentity(), hull.get());
    bt_->shapes.push_back(std::move(hull));
  }
  // One piece needs no compound around it: Bullet then pairs the hull by its convex algorithms directly, without
  // a compound's tree walk on every pair.
  btCollisionShape* shape = compound.get();
  if (compound->getNumChildShapes() == 1) shape = compound->getChildShape(0);
  btRigidBody::btRigidBodyConstructionInfo info(btScalar(asset.mass), nullptr, shape, toBt(diag));
  info.m_startWorldTransform = toBt(Eigen::Isometry3d(world_from_object * object_from_body));
  info.m_friction = btScalar(asset.spec.friction);
  info.m_rollingFriction = btScalar(asset.spec.rolling_friction);
  info.m_spinningFriction = btScalar(asset.spec.spinning_friction);
  info.m_restitution = btScalar(asset.spec.restitution);
  auto rb = std::make_unique<btRigidBody>(info);
  rb->setActivationState(DISABLE_DEACTIVATION);
  bt_->world->addRigidBody(rb.get());
  PlacedObject placed;
  placed.asset_index = asset_index;
  placed.body_from_object = body_from_object;
  objects_.push_back(placed);
  bt_->object_bodies.push_back(rb.get());
  bt_->shapes.push_back(std::move(compound));
  bt_->objects.push_back(std::move(rb));
  return static_cast<int>(objects_.size()) - 1;
}

double TrialWorld::settle(double max_seconds, double rest_speed, double rest_time) {
  const double start = time_, dt = scene_.physics.timestep;
  const int steps = static_cast<int>(std::ceil(max_seconds / dt - 1e-9));
  double resting_for = 0;
  for (int k = 0; k < steps; ++k) {
    step();
    if (!(rest_speed > 0)) continue;
    bool resting = true;
    for (size_t i = 0; i < objects_.size(); ++i) {
      if (objects_[i].removed) continue;
      const btRigidBody* body = bt_->object_bodies[i];
      const double v = body->getLinearVelocity().length(), w = body->getAngularVelocity().length();
      resting = resting && v < rest_speed && 0.05 * w < rest_speed;
    }
    resting_for = resting ? resting_for + dt : 0.0;
    if (resting_for >= rest_time - 1e-9) break;
  }
  return time_ - start;
}

void TrialWorld::removeObject(int i) {
  PlacedObject& o = objects_.at(i);
  if (o.removed) return;
  bt_->world->removeRigidBody(bt_->object_bodies[size_t(i)]);
  o.removed = true;
}

Eigen::Isometry3d TrialWorld::objectPose(int i) const {
  const PlacedObject& o = objects_.at(i);
  return toEigen(bt_->object_bodies[size_t(i)]->getWorldTransform()) * o.body_from_object;
}

Eigen::Vector3d TrialWorld::objectLinearVelocity(int i) const {
  return toEigen(bt_->object_bodies.at(i)->getLinearVelocity());
}

BodyProperties TrialWorld::objectBodyProperties(int i) const {
  const btRigidBody& body = *bt_->object_bodies.at(i);
  BodyProperties out;
  out.mass = body.getMass();
  out.principal_inertia = toEigen(body.getLocalInertia());
  out.friction = body.getFriction();
  out.rolling_friction = body.getRollingFriction();
  out.spinning_friction = body.getSpinningFriction();
  out.restitution = body.getRestitution();
  return out;
}

double TrialWorld::objectTopZ(int i) const {
  const Eigen::Isometry3d pose = objectPose(i);
  double highest = -1e9;
  for (const auto& piece : objectAsset(i).collision_pieces)
    for (const auto& v : piece) highest = std::max(highest, (pose * v).z());
  return highest;
}

double TrialWorld::objectBottomZ(int i) const {
  const Eigen::Isometry3d pose = objectPose(i);
  double bottom = 1e9;
  for (const auto& piece : objectAsset(i).collision_pieces)
    for (const auto& v : piece) bottom = std::min(bottom, (pose * v).z());
  return bottom;
}

void TrialWorld::step(int n) {
  const btScalar dt = btScalar(scene_.physics.timestep);
  for (int k = 0; k < n; ++k) {
    if (robot_.finger_hold_force_ > 0)  // forces are cleared after every step: apply it before each one
      for (int f : robot_.finger_links_) robot_.impl_->body->addJointTorque(f, btScalar(-robot_.finger_hold_force_));
    bt_->world->stepSimulation(dt, 0, dt);
    time_ += scene_.physics.timestep;
    // There is no floor: an object that fell off the table would fall for ever and, at 50 m/s, look like a
    // solver blow-up. Half a metre below the table top it is out of the experiment.
    for (int i = 0; i < objectCount(); ++i)
      if (!objects_[i].removed &&
          bt_->object_bodies[size_t(i)]->getWorldTransform().getOrigin().z() < scene_.table.topZ() - kFallenBelowTable)
        removeObject(i);
  }
}

bool TrialWorld::unstable() const {
  for (size_t i = 0; i < objects_.size(); ++i) {
    if (objects_[i].removed) continue;
    const btRigidBody* body = bt_->object_bodies[i];
    const btVector3 v = body->getLinearVelocity(), w = body->getAngularVelocity();
    const btVector3 p = body->getWorldTransform().getOrigin();
    if (!std::isfinite(v.length()) || !std::isfinite(p.length()) || v.length() > kMaxSaneSpeed || w.length() > 500)
      return true;
  }
  for (int k = 0; k < robot_.impl_->body->getNumLinks(); ++k)
    if (!std::isfinite(robot_.impl_->body->getJointVel(k)) || std::abs(robot_.impl_->body->getJointVel(k)) > 100)
      return true;
  return false;
}

FingerContact TrialWorld::fingerContact(int i) const {
  FingerContact out;
  const btCollisionObject* target = bt_->object_bodies.at(i);
  const double dt = scene_.physics.timestep;
  const int n = bt_->dispatcher.getNumManifolds();
  for (int k = 0; k < n; ++k) {
    const btPersistentManifold* m = bt_->dispatcher.getManifoldByIndexInternal(k);
    const btCollisionObject* a = m->getBody0();
    const btCollisionObject* b = m->getBody1();
    const btCollisionObject* other = a == target ? b : (b == target ? a : nullptr);
    if (!other) continue;
    const bool is_left = robot_.impl_->isLeftFinger(other);
    const bool is_right = robot_.impl_->isRightFinger(other);
    if (!is_left && !is_right) continue;
    for (int c = 0; c < m->getNumContacts(); ++c) {
      const btManifoldPoint& pt = m->getContactPoint(c);
      if (pt.getDistance() > 0.002) continue;
      const double force = pt.getAppliedImpulse() / dt;
      if (is_left) {
        out.left_n += force;
        ++out.left_points;
      } else {
        out.right_n += force;
        ++out.right_points;
      }
    }
  }
  return out;
}

bool TrialWorld::robotTouches(int i, bool include_fingers) const {
  const btCollisionObject* target = bt_->object_bodies.at(i);
  const int n = bt_->dispatcher.getNumManifolds();
  for (int k = 0; k < n; ++k) {
    const btPersistentManifold* m = bt_->dispatcher.getManifoldByIndexInternal(k);
    const btCollisionObject* other =
        m->getBody0() == target ? m->getBody1() : (m->getBody1() == target ? m->getBody0() : nullptr);
    if (!other || !robot_.impl_->isCollider(other)) continue;
    const bool finger = robot_.impl_->isLeftFinger(other) || robot_.impl_->isRightFinger(other);
    if (finger && !include_fingers) continue;
    for (int c = 0; c < m->getNumContacts(); ++c)
      if (m->getContactPoint(c).getDistance() < 0.001) return true;
  }
  return false;
}

bool TrialWorld::onTable(int i) const {
  const btCollisionObject* target = bt_->object_bodies.at(i);
  const int n = bt_->dispatcher.getNumManifolds();
  for (int k = 0; k < n; ++k) {
    const btPersistentManifold* m = bt_->dispatcher.getManifoldByIndexInternal(k);
    const bool pair = (m->getBody0() == target && m->getBody1() == bt_->table) ||
                      (m->getBody1() == target && m->getBody0() == bt_->table);
    if (!pair) continue;
    for (int c = 0; c < m->getNumContacts(); ++c)
      if (m->getContactPoint(c).getDistance() < 0.001) return true;
  }
  return false;
}

}  // namespace graspbench::sim
