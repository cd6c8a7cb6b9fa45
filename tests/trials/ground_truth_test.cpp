// Ground-truth grasps for the oracle: the geometric grasp of each object, projected into the camera image.
#include <gtest/gtest.h>

#include "graspbench/sim/world.hpp"
#include "graspbench/trials/perception.hpp"

using namespace graspbench;

TEST(GroundTruthGrasps, CubeGraspProjectsOntoTheCube) {
  const sim::Scene scene =
      sim::Scene::load(std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/cube_scene_camera.yaml");
  sim::TrialWorld world(scene);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.55, 0.02, scene.table.topZ() + 0.025);
  world.addObject(0, pose);
  world.stepFor(0.3);
  const double margin = 0.01;
  const auto truth = trials::groundTruthGrasps(world, scene.camera, margin);
  ASSERT_EQ(truth.size(), 1u);
  const GraspRect& r = truth[0].rect;
  const sim::GraspPose& g = truth[0].pose;
  // The rectangle's centre is where the camera sees the grasp point.
  const auto centre = scene.camera.project(g.position);
  ASSERT_TRUE(centre);
  EXPECT_NEAR(r.x, centre->x(), 1e-9);
  EXPECT_NEAR(r.y, centre->y(), 1e-9);
  // ... which is over the cube's centre (the cube is axis-aligned, so the grasp is centred on it), to within
  // half the planner's 4 mm offset step: its closing lines straddle the centre at ±2 mm. 0.5 mm more for the
  // cube's settling.
  EXPECT_NEAR(g.position.x(), 0.55, 2.5e-3);
  EXPECT_NEAR(g.position.y(), 0.02, 2.5e-3);
  // Width: the opening less the margin rectToPose adds back, at the grasp point's depth.
  const double z = (scene.camera.world_from_camera.inverse() * g.position).z();
  EXPECT_NEAR(r.width, (g.opening - margin) * scene.camera.fx / z, 1e-6);
  EXPECT_NEAR(g.opening, 0.05 + 0.02, 2e-3);  // 50 mm cube plus the 20 mm geometric margin
  EXPECT_DOUBLE_EQ(r.confidence, 1.0);
}

TEST(GroundTruthGrasps, EachGraspNamesTheObjectItWasPlannedOn) {
  const sim::Scene scene =
      sim::Scene::load(std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/two_cubes_camera.yaml");
  sim::TrialWorld world(scene);
  // Object 0 to the left, object 1 to the right of the table's middle, 10 cm apart.
  for (int i = 0; i < 2; ++i) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.55, i == 0 ? -0.05 : 0.05, scene.table.topZ() + 0.025);
    world.addObject(0, pose);
  }
  world.stepFor(0.3);
  const auto truth = trials::groundTruthGrasps(world, scene.camera, 0.01);
  ASSERT_EQ(truth.size(), 2u);
  for (const auto& t : truth) {
    ASSERT_TRUE(t.object == 0 || t.object == 1) << t.object;
    // The grasp point lies over the object it names (cube half-side 25 mm), not over the other.
    const Eigen::Vector3d centre = world.objectPose(t.object).translation();
    EXPECT_LT((t.pose.position - centre).head<2>().norm(), 0.025) << t.object;
  }
  EXPECT_NE(truth[0].object, truth[1].object);
}
