// Placement: how a trial's objects get onto the table (TrialWorld::placeObjects), standing apart (scatter,
// packed) or dropped into a pile.
#include "graspbench/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "graspbench/sim/rng.hpp"
#include "world/bullet_world.hpp"

namespace graspbench::sim {

using detail::toBt;

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d uniformRotation(std::mt19937_64& rng) {
  const auto [w, x, y, z] = uniformQuaternion(rng);
  return Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
}

}  // namespace

void TrialWorld::placeObjects(std::mt19937_64& rng) {
  if (scene_.objects.empty()) throw std::runtime_error(scene_.path + ": the object pool is empty");
  const int count = uniformInt(rng, scene_.object_count_min, scene_.object_count_max);
  switch (scene_.placement.mode) {
    case PlacementMode::Scatter:
      placeStanding(rng, count, false);
      break;
    case PlacementMode::Packed:
      placeStanding(rng, count, true);
      break;
    case PlacementMode::Pile:
      placePile(rng, count);
      break;
  }
}

void TrialWorld::placeStanding(std::mt19937_64& rng, int count, bool packed) {
  const PlacementSettings& p = scene_.placement;
  std::vector<std::pair<Eigen::Vector2d, double>> circles;  // centre, radius
  for (int n = 0; n < count; ++n) {
    const int asset_index = uniformInt(rng, 0, static_cast<int>(scene_.objects.size()) - 1);
    const ObjectAsset& asset = *scene_.objects[asset_index];
    const Eigen::AlignedBox3d box = asset.mesh.bounds();
    const double radius = 0.5 * std::hypot(asset.extent.x(), asset.extent.y());
    std::optional<Eigen::Vector2d> spot;
    double yaw = 0;
    for (int attempt = 0; attempt < 100 && !spot; ++attempt) {
      Eigen::Vector2d xy;
      if (packed && !circles.empty()) {
        // Side by side: just beyond a random placed object's circle, in a random direction.
        const auto& [centre, other_radius] = circles[uniformIndex(rng, circles.size())];
        const double direction = uniform(rng, -kPi, kPi);
        const double distance = other_radius + radius + p.min_separation * (1.0 + unit(rng));
        xy = centre + distance * Eigen::Vector2d(std::cos(direction), std::sin(direction));
      } else {
        xy = Eigen::Vector2d(uniform(rng, p.region_min.x(), p.region_max.x()),
                             uniform(rng, p.region_min.y(), p.region_max.y()));
      }
      yaw = uniform(rng, p.yaw_min, p.yaw_max);
      bool clear = (xy.array() >= p.region_min.array()).all() && (xy.array() <= p.region_max.array()).all();
      for (const auto& [c, rad] : circles) clear = clear && (xy - c).norm() > rad + radius + p.min_separation;
      if (clear) spot = xy;
    }
    if (!spot) continue;  // no room left: overlapping objects would start inside each other and explode apart
    circles.emplace_back(*spot, radius);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    // The mesh-COM frame's lowest point (box.min().z()) sits drop_height above the table top.
    pose.translation() = Eigen::Vector3d(spot->x(), spot->y(), scene_.table.topZ() + p.drop_height - box.min().z());
    addObject(asset_index, pose);
  }
  settle(p.settle_time, p.rest_speed, p.rest_time);
}

void TrialWorld::placePile(std::mt19937_64& rng, int count) {
  const PlacementSettings& p = scene_.placement;
  // Walls 5 cm thick: a falling object cannot pass through one in a single step.
  const double top = scene_.table.topZ(), thickness = 0.05, height = p.pile_wall_height;
  const Eigen::Vector2d lo = p.region_min, hi = p.region_max, centre = 0.5 * (lo + hi), size = hi - lo;

  // The box: four static walls standing on the table around the region (inner faces on its edges).
  std::vector<btRigidBody*> walls;
  auto addWall = [&](const Eigen::Vector2d& xy, const Eigen::Vector2d& half_xy) {
    auto shape = std::make_unique<btBoxShape>(toBt(Eigen::Vector3d(half_xy.x(), half_xy.y(), 0.5 * height)));
    btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape.get());
    info.m_startWorldTransform =
        btTransform(btQuaternion::getIdentity(), toBt(Eigen::Vector3d(xy.x(), xy.y(), top + 0.5 * height)));
    info.m_friction = btScalar(0.5);
    auto wall = std::make_unique<btRigidBody>(info);
    bt_->world->addRigidBody(wall.get());
    walls.push_back(wall.get());
    bt_->shapes.push_back(std::move(shape));
    bt_->objects.push_back(std::move(wall));
  };
  const double half_t = 0.5 * thickness;
  addWall({lo.x() - half_t, centre.y()}, {half_t, 0.5 * size.y() + thickness});
  addWall({hi.x() + half_t, centre.y()}, {half_t, 0.5 * size.y() + thickness});
  addWall({centre.x(), lo.y() - half_t}, {0.5 * size.x(), half_t});
  addWall({centre.x(), hi.y() + half_t}, {0.5 * size.x(), half_t});

  // One at a time, in a uniformly random orientation, its lowest point drop_height above the pile's highest
  // point so far: none starts inside another, and none falls far enough to bounce out of the box.
  for (int n = 0; n < count; ++n) {
    const int asset_index = uniformInt(rng, 0, static_cast<int>(scene_.objects.size()) - 1);
    const ObjectAsset& asset = *scene_.objects[asset_index];
    // A random orientation whose footprint fits between the walls; a long object may need a few draws. One
    // that never fits (longer than the box's diagonal) is dropped from above the walls onto them.
    Eigen::Matrix3d rotation;
    Eigen::Vector3d rmin, rmax;
    bool fits = false;
    for (int attempt = 0; attempt < 100 && !fits; ++attempt) {
      rotation = uniformRotation(rng);
      rmin = Eigen::Vector3d::Constant(1e9);
      rmax = Eigen::Vector3d::Constant(-1e9);
      for (const auto& piece : asset.collision_pieces)
        for (const auto& v : piece) {
          const Eigen::Vector3d r = rotation * v;
          rmin = rmin.cwiseMin(r);
          rmax = rmax.cwiseMax(r);
        }
      fits = ((rmax - rmin).head<2>().array() < size.array()).all();
    }
    // Centre range that keeps the rotated object inside the box.
    const Eigen::Vector2d cmin = lo - rmin.head<2>(), cmax = hi - rmax.head<2>();
    Eigen::Vector2d xy = centre;
    if (fits)
      for (int axis = 0; axis < 2; ++axis) xy[axis] = uniform(rng, cmin[axis], cmax[axis]);
    double pile_top = fits ? top : top + height;
    for (int i = 0; i < objectCount(); ++i) pile_top = std::max(pile_top, objectTopZ(i));
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = rotation;
    pose.translation() = Eigen::Vector3d(xy.x(), xy.y(), pile_top + p.drop_height - rmin.z());
    addObject(asset_index, pose);
    settle(p.settle_time, p.rest_speed, p.rest_time);
  }
  for (btRigidBody* wall : walls) bt_->world->removeRigidBody(wall);
  settle(p.settle_time, p.rest_speed, p.rest_time);
  for (int i = 0; i < objectCount(); ++i) {
    const Eigen::Vector3d c = objectPose(i).translation();
    if (!scene_.workspace.contains(c) || objectBottomZ(i) < top - 0.02) removeObject(i);
  }
}

}  // namespace graspbench::sim
