#pragma once
// TrialWorld's Bullet state, shared by the world's files (world.cpp builds it and steps it, placement.cpp puts the
// objects in): the dynamics world, the shapes, bodies and constraints it holds, and the Eigen <-> Bullet
// conversions. Private to sim/src/world; no public header names a Bullet type.

#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include "graspbench/sim/world.hpp"

namespace graspbench::sim {
namespace detail {

inline btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }
inline Eigen::Vector3d toEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
inline btQuaternion toBt(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  return btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w()));
}
inline btTransform toBt(const Eigen::Isometry3d& t) {
  return btTransform(toBt(Eigen::Matrix3d(t.linear())), toBt(Eigen::Vector3d(t.translation())));
}
inline Eigen::Isometry3d toEigen(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  out.translation() = toEigen(t.getOrigin());
  return out;
}

}  // namespace detail

struct TrialWorld::Bullet {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;  // rigid bodies and link colliders
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  std::unique_ptr<btMultiBody> robot;
  std::vector<btRigidBody*> object_bodies;  // TrialWorld::objects_[i]'s body at index i
  std::unique_ptr<btMotionState> table_state;
  btRigidBody* table = nullptr;

  Bullet() {
    world = std::make_unique<btMultiBodyDynamicsWorld>(&dispatcher, &broadphase, &solver, &config);
    // Same insertion order and sorted pairs give bitwise-identical runs.
    world->getDispatchInfo().m_deterministicOverlappingPairs = true;
  }
  ~Bullet() {
    for (auto& c : constraints) world->removeMultiBodyConstraint(c.get());
    if (robot) world->removeMultiBody(robot.get());
    for (auto& o : objects) {
      if (auto* rb = btRigidBody::upcast(o.get()))
        world->removeRigidBody(rb);
      else
        world->removeCollisionObject(o.get());
    }
  }
};

}  // namespace graspbench::sim
