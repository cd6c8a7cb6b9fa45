// Placement modes of the clutter protocols: packed objects stand upright side by side without overlap; a pile is
// dropped into a box whose walls are then gone; scatter leaves out what does not fit instead of overlapping it.
#include <gtest/gtest.h>

#include <cmath>

#include "graspbench/sim/rng.hpp"
#include "graspbench/sim/scene.hpp"
#include "graspbench/sim/world.hpp"

namespace graspbench::sim {
namespace {

const Scene& shippedScene(const std::string& name) {
  static std::map<std::string, Scene> scenes;
  auto it = scenes.find(name);
  if (it == scenes.end())
    it = scenes.emplace(name, Scene::load(std::string(GRASPBENCH_SOURCE_DIR) + "/scenes/" + name + ".yaml")).first;
  return it->second;
}

double footprintRadius(const TrialWorld& world, int i) {
  const Eigen::Vector3d e = world.objectAsset(i).extent;
  return 0.5 * std::hypot(e.x(), e.y());
}

TEST(Placement, PackedObjectsStandUprightSideBySideWithoutOverlap) {
  const Scene& scene = shippedScene("packed");
  ASSERT_EQ(scene.placement.mode, PlacementMode::Packed);
  int placed_total = 0;
  for (int trial = 0; trial < 6; ++trial) {
    TrialWorld world(scene);
    auto rng = trialRng(scene.seed, static_cast<std::uint64_t>(trial), "placement");
    world.placeObjects(rng);
    ASSERT_FALSE(world.unstable());
    const int n = world.objectCount();
    placed_total += n;
    ASSERT_GE(n, 2) << "trial " << trial;
    for (int i = 0; i < n; ++i) {
      const Eigen::Isometry3d pose = world.objectPose(i);
      // Upright as authored: the object's z axis still points up, and it rests on the table.
      // Curved objects (the banana) rock onto their resting point; a toppled one would lie at about 90°.
      EXPECT_GT(pose.linear().col(2).z(), std::cos(20 * M_PI / 180))
          << "trial " << trial << " object " << i << " " << world.objectAsset(i).spec.name;
      EXPECT_NEAR(world.objectBottomZ(i), scene.table.topZ(), 0.005) << "trial " << trial << " object " << i;
      double nearest_gap = 1e9;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const double gap = (pose.translation() - world.objectPose(j).translation()).head<2>().norm() -
                           footprintRadius(world, i) - footprintRadius(world, j);
        EXPECT_GT(gap, 0.0) << "trial " << trial << ": bounding circles of objects " << i << " and " << j << " overlap";
        nearest_gap = std::min(nearest_gap, gap);
      }
      // Side by side: a neighbour within twice the separation (plus what settling moved).
      EXPECT_LT(nearest_gap, 2 * scene.placement.min_separation + 0.005) << "trial " << trial << " object " << i;
    }
  }
  // Five rarely all fit side by side in the region: most do.
  EXPECT_GE(placed_total, 6 * 3);
}

TEST(Placement, PileObjectsAreDroppedIntoABoxWhoseWallsAreThenGone) {
  const Scene& scene = shippedScene("pile");
  ASSERT_EQ(scene.placement.mode, PlacementMode::Pile);
  const PlacementSettings& p = scene.placement;
  int tilted = 0, present = 0, trials = 10;
  for (int trial = 0; trial < trials; ++trial) {
    TrialWorld world(scene);
    auto rng = trialRng(scene.seed, static_cast<std::uint64_t>(trial), "placement");
    world.placeObjects(rng);
    ASSERT_FALSE(world.unstable());
    ASSERT_EQ(world.objectCount(), 5) << "a pile drops every object";
    for (int i = 0; i < world.objectCount(); ++i) {
      const Eigen::Vector3d c = world.objectPose(i).translation();
      // What rolled off the table or out of the workspace once the walls went is taken out; the rest lies on
      // the table or on other objects, none sunk into the table.
      const bool outside = !scene.workspace.contains(c) || world.objectBottomZ(i) < scene.table.topZ() - 0.02;
      EXPECT_EQ(world.object(i).removed, outside) << "trial " << trial << " object " << i;
      if (world.object(i).removed) continue;
      ++present;
      EXPECT_GT(world.objectBottomZ(i), scene.table.topZ() - 0.003) << "trial " << trial << " object " << i;
      EXPECT_LT(world.objectLinearVelocity(i).norm(), 0.05) << "trial " << trial << " object " << i << " still moving";
      tilted += world.objectPose(i).linear().col(2).z() < std::cos(30 * M_PI / 180);
    }
    if (trial == 0) {
      // The walls are gone: a box dropped where the -x wall stood falls onto the table, not onto a wall top
      // pile_wall_height up.
      const int probe_asset = 0;
      const Eigen::Vector3d e = scene.objects[probe_asset]->extent;
      Eigen::Isometry3d at_wall = Eigen::Isometry3d::Identity();
      // Its +x face 5 mm short of the box's inside: 2 cm of it over where the 5 cm wall stood.
      at_wall.translation() =
          Eigen::Vector3d(p.region_min.x() - 0.005 - 0.5 * e.x(), 0.5 * (p.region_min.y() + p.region_max.y()),
                          scene.table.topZ() + 0.5 * e.z() + 0.05);
      const int probe = world.addObject(probe_asset, at_wall);
      world.stepFor(1.0);
      EXPECT_LT(world.objectBottomZ(probe), scene.table.topZ() + 0.02);
    }
  }
  EXPECT_GE(present, 5 * trials * 3 / 5) << "most objects stay on the table";
  // Random orientations: unlike scatter and packed, many objects end up lying on a side.
  EXPECT_GT(tilted, present / 5) << tilted << " of " << present << " objects tilted more than 30°";
}

TEST(Placement, ScatterLeavesOutWhatDoesNotFitInsteadOfOverlappingIt) {
  // Ten 5 cm cubes cannot keep 2 cm apart in a 10 cm square region: fewer are placed, none inside another.
  Scene scene = Scene::load(std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/cube_scene.yaml");
  scene.object_count_min = scene.object_count_max = 10;
  scene.placement.mode = PlacementMode::Scatter;
  scene.placement.region_min = {0.5, -0.05};
  scene.placement.region_max = {0.6, 0.05};
  TrialWorld world(scene);
  auto rng = trialRng(1, 0, "placement");
  world.placeObjects(rng);
  ASSERT_FALSE(world.unstable());
  EXPECT_GE(world.objectCount(), 2);
  EXPECT_LT(world.objectCount(), 10);
  for (int i = 0; i < world.objectCount(); ++i) {
    EXPECT_NEAR(world.objectBottomZ(i), scene.table.topZ(), 0.003) << "object " << i << " rests on the table";
    for (int j = i + 1; j < world.objectCount(); ++j)
      EXPECT_GT((world.objectPose(i).translation() - world.objectPose(j).translation()).head<2>().norm(), 0.05)
          << "cubes " << i << " and " << j << " overlap";
  }
}

}  // namespace
}  // namespace graspbench::sim
