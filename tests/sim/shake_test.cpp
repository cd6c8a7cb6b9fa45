// The optional shake after the hold: a firm grip survives it and the held object follows the commanded
// excursions; a grip with little friction to spare survives the static hold but not the shake.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "graspbench/sim/grasp_execution.hpp"
#include "graspbench/sim/grasp_planner.hpp"
#include "support/cube_scenes.hpp"

using namespace graspbench::sim;

namespace {

using graspbench_test::cubeScene;
using graspbench_test::placeCube;

ExecutionReport pickAndShake(double grip_force, bool shake, ShakeOptions shake_options = {}) {
  TrialWorld world(cubeScene());
  const int i = placeCube(world);
  GraspPose grasp;
  EXPECT_TRUE(geometricGrasp(world, i, grasp));
  ExecutionOptions o;
  o.grip_force = grip_force;
  o.cartesian_speed = 0.05;  // slow lift: the lift's own acceleration stays small against the friction margin
  o.shake = shake_options;
  o.shake.enabled = shake;
  return executeGrasp(world, i, grasp, o);
}

}  // namespace

TEST(Shake, FirmGripSurvivesAndTheObjectFollowsTheCommandedExcursions) {
  const ExecutionReport r = pickAndShake(70.0, true);
  ASSERT_TRUE(r.success) << toString(r.reason) << ": " << r.detail;
  EXPECT_TRUE(r.held);
  EXPECT_TRUE(r.shaken);
  ASSERT_EQ(r.shake.size(), 3u);
  EXPECT_EQ(r.shake[0].axis, "approach");
  EXPECT_EQ(r.shake[1].axis, "jaw");
  EXPECT_EQ(r.shake[2].axis, "rotation");
  const ShakeOptions defaults;
  for (const ShakeSegment& s : r.shake) {
    const bool rotation = s.axis == "rotation";
    const double nominal = rotation ? defaults.rotation_frequency : defaults.translation_frequency;
    EXPECT_LE(s.frequency, nominal + 1e-12) << s.axis;
    EXPECT_NEAR(s.peak_acceleration, std::pow(2 * M_PI * s.frequency, 2) * s.amplitude, 1e-9) << s.axis;
    // The arm takes the TCP 2A out, and the object, held by the pads, goes with it and is shaken with (2πf)²A.
    EXPECT_NEAR(s.tcp_peak_displacement, 2 * s.amplitude, 0.05 * 2 * s.amplitude) << s.axis;
    EXPECT_NEAR(s.object_peak_displacement, 2 * s.amplitude, 0.10 * 2 * s.amplitude) << s.axis;
    EXPECT_NEAR(s.object_acceleration, s.peak_acceleration, 0.10 * s.peak_acceleration) << s.axis;
  }
  // The approach segment of a top-down grasp is vertical and, on this posture, runs at its full 1.25 Hz:
  // (2π·1.25)² · 0.04 = 2.47 m/s².
  EXPECT_NEAR(r.shake[0].frequency, defaults.translation_frequency, 0.01);
  EXPECT_NEAR(r.shake[0].peak_acceleration, 2.47, 0.05);
  EXPECT_GT(r.sim_shake, 0.0);
  EXPECT_NEAR(r.after_shake.left_n, 70.0, 10.0);
}

// Coulomb again, with the shake's vertical acceleration: a grip of F per finger with combined friction μ holds
// the 1 kg cube at rest while 2μF > mg, and through the approach segment's upward acceleration a only while
// 2μF > m(g + a) = 1.25 mg (a = 2.47 m/s²). Cube μ 0.5 × pad μ 1.0 = 0.5 combined.
TEST(Shake, GripWithLittleFrictionToSpareHoldsStillButIsLostInTheShake) {
  const double mu = 0.5, mg = 1.0 * 9.81;
  const double weak = 1.15 * mg / (2 * mu);    // 2μF = 1.15 mg: above the hold's mg, below the shake's 1.25 mg
  const double strong = 1.40 * mg / (2 * mu);  // 2μF = 1.40 mg: above both
  const ExecutionReport still = pickAndShake(weak, false);
  EXPECT_TRUE(still.success) << "F = " << weak << " N without the shake: " << toString(still.reason) << ": "
                             << still.detail;
  const ExecutionReport shaken = pickAndShake(weak, true);
  EXPECT_FALSE(shaken.success);
  EXPECT_TRUE(shaken.held) << "the static hold must pass before the shake: " << shaken.detail;
  EXPECT_FALSE(shaken.shaken);
  EXPECT_EQ(shaken.reason, FailureReason::DroppedDuringShake) << toString(shaken.reason) << ": " << shaken.detail;
  const ExecutionReport firm = pickAndShake(strong, true);
  EXPECT_TRUE(firm.success) << "F = " << strong << " N with the shake: " << toString(firm.reason) << ": "
                            << firm.detail;
}

// A segment asked to go faster than the joints allow runs at the fastest frequency the joint bounds allow:
// asking for 4 Hz or 8 Hz gives the same, lower frequency (a bound, not a scale factor).
TEST(Shake, JointBoundsCapTheFrequency) {
  ShakeOptions fast, faster;
  fast.translation_frequency = 4.0;
  faster.translation_frequency = 8.0;
  const ExecutionReport a = pickAndShake(70.0, true, fast), b = pickAndShake(70.0, true, faster);
  ASSERT_EQ(a.shake.size(), 3u);
  ASSERT_EQ(b.shake.size(), 3u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(a.shake[size_t(k)].frequency, 4.0) << a.shake[size_t(k)].axis;
    EXPECT_NEAR(a.shake[size_t(k)].frequency, b.shake[size_t(k)].frequency, 1e-9) << a.shake[size_t(k)].axis;
  }
}

TEST(Shake, BadOptionsAreRefusedNamingTheKey) {
  TrialWorld world(cubeScene());
  const int i = placeCube(world);
  GraspPose grasp;
  ASSERT_TRUE(geometricGrasp(world, i, grasp));
  ExecutionOptions o;
  o.shake.enabled = true;
  o.shake.cycles = 0;
  try {
    executeGrasp(world, i, grasp, o);
    FAIL() << "cycles 0 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ShakeOptions.cycles"), std::string::npos) << e.what();
  }
  o.shake.cycles = 2;
  o.shake.rotation_frequency = -1;
  EXPECT_THROW(executeGrasp(world, i, grasp, o), std::invalid_argument);
}
