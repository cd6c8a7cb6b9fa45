// The free-floating gripper: grasps tested without the arm succeed, collide, miss and slip where geometry
// and Coulomb's law say they should, agree with the arm's verdict, and are deterministic; and the grasp
// candidates of a cube are where its faces say.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "graspbench/sim/free_gripper.hpp"
#include "graspbench/sim/grasp_planner.hpp"
#include "support/shipped_solver_iterations.hpp"
#include "support/cube_scenes.hpp"

using namespace graspbench::sim;

namespace {

using graspbench_test::cubeScene;

const FreeGripper& gripper() {
  static const FreeGripper g(cubeScene());
  return g;
}

constexpr double kCubeYaw = 0.3;  // rad
constexpr double kSide = 0.05;    // m

/// A world with the 50 mm cube settled on the table at yaw kCubeYaw (the arm far above it at home).
int placeCube(TrialWorld& world, double yaw = kCubeYaw) { return graspbench_test::placeCube(world, yaw); }

/// Angle of a closing direction relative to the cube's face normals, folded into [0°, 45°].
double relativeToFacesDeg(double yaw, double cube_yaw) {
  double r = std::fmod((yaw - cube_yaw) * 180.0 / M_PI, 90.0);
  if (r < 0) r += 90.0;
  return std::min(r, 90.0 - r);
}

struct CubeCase {
  std::vector<ObjectState> objects;
  GraspPose grasp;
};

CubeCase cubeCase() {
  TrialWorld world(cubeScene());
  const int i = placeCube(world);
  CubeCase c;
  c.objects = objectStates(world);
  EXPECT_EQ(c.objects.size(), 1u);
  EXPECT_EQ(i, 0);
  EXPECT_TRUE(geometricGrasp(world, i, c.grasp));
  return c;
}

}  // namespace

TEST(FreeGripper, GeometricGraspLiftsAndHoldsTheCube) {
  const CubeCase c = cubeCase();
  FreeGripperOptions o;
  const FreeGripperResult r = gripper().test(c.objects, 0, c.grasp, o);
  ASSERT_TRUE(r.success) << toString(r.reason) << ": " << r.detail;
  EXPECT_EQ(r.reason, FailureReason::None);
  EXPECT_GT(r.after_close.left_n, 1.0);
  EXPECT_GT(r.after_close.right_n, 1.0);
  // A force-limited grip presses with its limit (70 N) on each side, within solver noise.
  EXPECT_NEAR(r.after_hold.left_n, 70.0, 10.0);
  EXPECT_NEAR(r.after_hold.right_n, 70.0, 10.0);
  // The hand lifts along −approach = +z by lift_height; the cube goes with it.
  EXPECT_GE(r.object_rise, o.lift_height - 0.01);
  EXPECT_LE(r.object_rise, o.lift_height + 0.01);
  // Descent, close, lift, hold: at least the commanded durations, and not much more. Closing ends once the
  // fingers rest: after the 10 mm each finger travels at close_speed, and well before close_time.
  const double moves = 1.5 * o.start_distance / o.approach_speed + 1.5 * o.lift_height / o.lift_speed + o.hold_time;
  const double travel = 0.5 * (c.grasp.opening - 0.05) / o.close_speed;
  EXPECT_GE(r.sim_seconds, moves + travel - 0.05);
  EXPECT_LE(r.sim_seconds, moves + travel + o.close_rest_time + 0.15 + 2 * o.settle_time);
  EXPECT_LT(r.sim_seconds, moves + o.close_time);
}

TEST(FreeGripper, OpeningNarrowerThanTheCubeCollidesOnApproach) {
  CubeCase c = cubeCase();
  c.grasp.opening = 0.03;  // pads 30 mm apart come down on top of a 50 mm cube
  const FreeGripperResult r = gripper().test(c.objects, 0, c.grasp);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.reason, FailureReason::CollisionOnApproach) << toString(r.reason) << ": " << r.detail;
}

TEST(FreeGripper, GraspBesideTheCubeFindsNoContact) {
  CubeCase c = cubeCase();
  // 10 cm across the closing line: the pads (20 mm wide) close on air; the cube's half-diagonal is 35 mm.
  const Eigen::Vector3d across = c.grasp.orientation().col(0);
  c.grasp.position += 0.10 * across;
  const FreeGripperResult r = gripper().test(c.objects, 0, c.grasp);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.reason, FailureReason::NoContact) << toString(r.reason) << ": " << r.detail;
  EXPECT_LT(r.after_close.left_n, 1.0);
  EXPECT_LT(r.after_close.right_n, 1.0);
}

// Coulomb: a grip of F per finger with combined friction μ holds a mass m while 2μF > mg. Bullet multiplies
// the coefficients: cube μ 0.5 × pad μ 1.0 = 0.5; m = 1 kg, so the threshold is F = 9.81 N. At every solver
// iteration count a shipped scene uses.
TEST(FreeGripper, FrictionLimitedHoldFollowsCoulomb) {
  const std::vector<Scene> scenes = atShippedSolverIterations(cubeScene());
  ASSERT_FALSE(scenes.empty());
  for (const Scene& scene : scenes) {
    SCOPED_TRACE("solver_iterations " + std::to_string(scene.physics.solver_iterations));
    const FreeGripper free_gripper(scene);
    const CubeCase c = cubeCase();
    const ObjectAsset& cube = *cubeScene().objects[0];
    const double mu = cube.spec.friction * 1.0, mg = cube.mass * 9.81;
    ASSERT_NEAR(mu, 0.5, 1e-12);
    const double threshold = mg / (2 * mu);
    FreeGripperOptions o;
    o.grip_force = 0.5 * threshold;
    const FreeGripperResult weak = free_gripper.test(c.objects, 0, c.grasp, o);
    EXPECT_FALSE(weak.success) << "F = " << o.grip_force << " N should slip";
    EXPECT_EQ(weak.reason, FailureReason::SlippedDuringHold) << toString(weak.reason) << ": " << weak.detail;
    // It did close on the cube (contact), it just could not carry it.
    EXPECT_GT(weak.after_close.left_n, 1.0);
    o.grip_force = 1.5 * threshold;
    const FreeGripperResult strong = free_gripper.test(c.objects, 0, c.grasp, o);
    EXPECT_TRUE(strong.success) << "F = " << o.grip_force << " N: " << toString(strong.reason) << ": " << strong.detail;
    EXPECT_NEAR(strong.after_hold.left_n, o.grip_force, 0.2 * o.grip_force);
  }
}

TEST(FreeGripper, PadsDrivenIntoTheTableCollideOnApproach) {
  CubeCase c = cubeCase();
  // Beside the cube, with the TCP 2 mm over the table: the pads reach 10 mm below the TCP, into the table top.
  c.grasp.position += 0.10 * c.grasp.orientation().col(0);
  c.grasp.position.z() = cubeScene().table.topZ() + 0.002;
  const FreeGripperResult r = gripper().test(c.objects, 0, c.grasp);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.reason, FailureReason::CollisionOnApproach) << toString(r.reason) << ": " << r.detail;
  // It stopped on the table: the descent had not finished (1.5 × start_distance / approach_speed).
  EXPECT_LT(r.sim_seconds, 1.5 * FreeGripperOptions{}.start_distance / FreeGripperOptions{}.approach_speed);
}

TEST(FreeGripper, SameArgumentsGiveBitwiseIdenticalResults) {
  const CubeCase c = cubeCase();
  const FreeGripperResult a = gripper().test(c.objects, 0, c.grasp);
  const FreeGripperResult b = gripper().test(c.objects, 0, c.grasp);
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.after_close.left_n, b.after_close.left_n);
  EXPECT_EQ(a.after_close.right_n, b.after_close.right_n);
  EXPECT_EQ(a.after_hold.left_n, b.after_hold.left_n);
  EXPECT_EQ(a.after_hold.right_n, b.after_hold.right_n);
  EXPECT_EQ(a.object_rise, b.object_rise);
  EXPECT_EQ(a.sim_seconds, b.sim_seconds);
  // test() is const and builds its own world: concurrent calls give the same bits.
  FreeGripperResult in_thread;
  std::thread t([&] { in_thread = gripper().test(c.objects, 0, c.grasp); });
  const FreeGripperResult here = gripper().test(c.objects, 0, c.grasp);
  t.join();
  EXPECT_EQ(in_thread.after_hold.left_n, a.after_hold.left_n);
  EXPECT_EQ(here.after_hold.right_n, a.after_hold.right_n);
  EXPECT_EQ(in_thread.object_rise, a.object_rise);
}

TEST(FreeGripper, AgreesWithTheArmOnTheCube) {
  TrialWorld world(cubeScene());
  const int i = placeCube(world);
  GraspPose grasp;
  ASSERT_TRUE(geometricGrasp(world, i, grasp));
  const FreeGripperResult free = gripper().test(objectStates(world), i, grasp);
  const ExecutionReport arm = executeGrasp(world, i, grasp);
  EXPECT_TRUE(arm.success) << toString(arm.reason) << ": " << arm.detail;
  EXPECT_EQ(free.success, arm.success) << toString(free.reason) << ": " << free.detail;
  // Both grips press with the same force limit.
  EXPECT_NEAR(free.after_close.left_n, arm.after_close.left_n, 10.0);
}

TEST(FreeGripper, BadArgumentsThrowNamingTheValue) {
  const CubeCase c = cubeCase();
  EXPECT_THROW(gripper().test(c.objects, 1, c.grasp), std::out_of_range);
  FreeGripperOptions o;
  o.start_distance = -0.1;
  try {
    gripper().test(c.objects, 0, c.grasp, o);
    ADD_FAILURE() << "a negative start distance was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("start_distance"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-0.1"), std::string::npos) << e.what();
  }
  std::vector<ObjectState> bad = c.objects;
  bad[0].asset_index = 7;
  EXPECT_THROW(gripper().test(bad, 0, c.grasp), std::out_of_range);
  // A scene whose TCP is not below the fingers' common link has no hand to cut off.
  Scene s = cubeScene();
  s.robot.tcp_link = "link3";
  try {
    FreeGripper g(s);
    ADD_FAILURE() << "a TCP on the arm was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cube_scene.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("link3"), std::string::npos) << e.what();
  }
}

TEST(GraspCandidates, CubeCandidatesFollowItsFaces) {
  TrialWorld world(cubeScene());
  const int i = placeCube(world);
  GraspPose first;
  ASSERT_TRUE(geometricGrasp(world, i, first));
  const std::vector<GraspPose> all = geometricGraspCandidates(world, i);
  ASSERT_FALSE(all.empty());
  const Eigen::Matrix3d r = world.objectPose(i).linear();
  const double cube_yaw = std::atan2(r(1, 0), r(0, 0));  // as settled (the mesh is axis-aligned)
  EXPECT_NEAR(cube_yaw, kCubeYaw, 0.01);
  EXPECT_EQ(all.front().position, first.position);
  EXPECT_EQ(all.front().yaw, first.yaw);
  EXPECT_EQ(all.front().opening, first.opening);
  int near_0 = 0, near_90 = 0;
  for (const GraspPose& g : all) {
    EXPECT_LE(g.opening, 0.08);
    EXPECT_EQ(g.approach, Eigen::Vector3d(0, 0, -1));
    // Antipodal within the 20° cone: only lines within 20° of a face normal cross two opposite faces with
    // both normals inside the cone. The 45° lines (a 70.7 mm diagonal through the centre, 78.7 mm with the
    // 8 mm minimum margin, inside the 80 mm stroke) fail on the cone, not on the stroke.
    const double rel = relativeToFacesDeg(g.yaw, cube_yaw);
    EXPECT_LE(rel, 20.0 + 1e-6) << "yaw " << g.yaw;
    // Across opposite faces the chord is side / cos(angle); the opening adds the 20 mm margin, capped at the stroke.
    const double width = kSide / std::cos(rel * M_PI / 180.0);
    EXPECT_NEAR(g.opening, std::min(0.08, width + 0.02), 1e-3) << "yaw " << g.yaw;
    const double r90 = std::fmod(std::fmod((g.yaw - cube_yaw) * 180.0 / M_PI, 180.0) + 180.0, 180.0);
    if (std::min(r90, 180.0 - r90) < 1.5) ++near_0;
    if (std::abs(r90 - 90.0) < 1.5) ++near_90;
  }
  EXPECT_GT(near_0, 0);
  EXPECT_GT(near_90, 0);
  // max_candidates returns a prefix of the full list.
  GraspCandidateOptions o;
  o.max_candidates = 5;
  const std::vector<GraspPose> few = geometricGraspCandidates(world, i, o);
  ASSERT_EQ(few.size(), 5u);
  for (size_t k = 0; k < few.size(); ++k) {
    EXPECT_EQ(few[k].position, all[k].position);
    EXPECT_EQ(few[k].yaw, all[k].yaw);
  }
  // A narrower cone keeps only lines closer to the face normals.
  o = {};
  o.friction_cone_deg = 5;
  for (const GraspPose& g : geometricGraspCandidates(world, i, o))
    EXPECT_LE(relativeToFacesDeg(g.yaw, cube_yaw), 5.0 + 1e-6);
  o = {};
  o.angle_step_deg = 0;
  EXPECT_THROW(geometricGraspCandidates(world, i, o), std::invalid_argument);
  EXPECT_THROW(geometricGraspCandidates(world, 3, {}), std::out_of_range);
}

// The free hand cut from a published-style URDF: its TCP is a merged frame and its right finger mimics the
// left. The hand subtree keeps both, and the hand lifts the cube as the arm's does; the 90 mm box is tested
// with the wide copy's 120 mm stroke.
TEST(FreeGripper, HandsFromOtherUrdfsKeepTheirFramesMimicAndStroke) {
  const std::string dir = std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/";
  const Scene ros = Scene::load(dir + "ros_arm_scene.yaml");
  const CubeCase c = cubeCase();
  const FreeGripperResult r = FreeGripper(ros).test(c.objects, 0, c.grasp);
  EXPECT_TRUE(r.success) << toString(r.reason) << ": " << r.detail;
  EXPECT_TRUE(r.after_close.both(1.0));
  EXPECT_GT(r.object_rise, 0.15);

  const Scene wide = Scene::load(dir + "wide_gripper_scene.yaml");
  TrialWorld world(wide);
  const int i = placeCube(world);  // the 90 mm box, bottom face where the cube's would be
  GraspPose grasp;
  ASSERT_TRUE(geometricGrasp(world, i, grasp));
  EXPECT_GT(grasp.opening, 0.09);
  const FreeGripperResult w = FreeGripper(wide).test(objectStates(world), i, grasp);
  EXPECT_TRUE(w.success) << toString(w.reason) << ": " << w.detail;
  EXPECT_TRUE(w.after_close.both(1.0));
}
