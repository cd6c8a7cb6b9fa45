// ArmKinematics on the shipped arm7: FK against the modified-DH table, the Jacobian against finite
// differences, and IK round trips.
#include "graspbench/sim/kinematics.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

namespace gs = graspbench::sim;

namespace {

const std::string kArm7 = std::string(GRASPBENCH_SOURCE_DIR) + "/assets/robots/arm7/arm7.urdf";

const gs::RobotModel& arm7() {
  static const gs::RobotModel model = gs::RobotModel::loadUrdf(kArm7);
  return model;
}

/// The usual "ready" posture: elbow bent, hand pointing down.
Eigen::VectorXd ready() {
  Eigen::VectorXd q(7);
  q << 0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4;
  return q;
}

/// Flange pose from the modified-DH table (Craig): T = Π RotX(α) TransX(a) RotZ(θ) TransZ(d), then d = 0.107.
/// Written from the table alone, independently of the URDF.
Eigen::Isometry3d dhFlange(const Eigen::VectorXd& q) {
  const double a[7] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088};
  const double d[7] = {0.333, 0, 0.316, 0, 0.384, 0, 0};
  const double alpha[7] = {0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2};
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) {
    t = t * Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX()) * Eigen::Translation3d(a[i], 0, 0) *
        Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(0, 0, d[i]);
  }
  return t * Eigen::Translation3d(0, 0, 0.107);
}

Eigen::VectorXd randomWithin(const gs::ArmKinematics& k, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd q(k.dof());
  for (int i = 0; i < k.dof(); ++i) q[i] = k.lowerLimits()[i] + u(rng) * (k.upperLimits()[i] - k.lowerLimits()[i]);
  return q;
}

double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

}  // namespace

TEST(ArmKinematics, ChainStructure) {
  const gs::ArmKinematics k(arm7(), "base", "tcp");
  EXPECT_EQ(k.dof(), 7);
  ASSERT_EQ(k.jointIndices().size(), 7u);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(arm7().joints[k.jointIndices()[i]].name, "joint" + std::to_string(i + 1));
  EXPECT_DOUBLE_EQ(k.lowerLimits()[3], -3.0718);
  EXPECT_DOUBLE_EQ(k.upperLimits()[5], 3.7525);
  // base, link1..link7, hand, tcp
  ASSERT_EQ(k.chainLinks().size(), 10u);
  EXPECT_EQ(arm7().links[k.chainLinks().front()].name, "base");
  EXPECT_EQ(arm7().links[k.chainLinks()[8]].name, "hand");
  EXPECT_EQ(arm7().links[k.chainLinks().back()].name, "tcp");
  EXPECT_THROW(gs::ArmKinematics(arm7(), "hand", "base"), std::invalid_argument);
  EXPECT_THROW(gs::ArmKinematics(arm7(), "finger_left", "tcp"), std::invalid_argument);
  EXPECT_THROW(gs::ArmKinematics(arm7(), "base", "nope"), std::out_of_range);
}

TEST(ArmKinematics, ForwardAtZeroMatchesTheDhTable) {
  const gs::ArmKinematics to_hand(arm7(), "base", "hand");
  const gs::ArmKinematics to_tcp(arm7(), "base", "tcp");
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(7);
  const Eigen::Isometry3d flange = dhFlange(q0);
  // By hand: the arm stands straight, the flange 0.088 m out and 0.333 + 0.316 + 0.384 − 0.107 m up, facing down.
  EXPECT_NEAR((flange.translation() - Eigen::Vector3d(0.088, 0, 0.926)).norm(), 0, 1e-12);
  EXPECT_NEAR((flange.linear() * Eigen::Vector3d::UnitZ() + Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);

  const Eigen::Isometry3d hand = to_hand.forward(q0);
  EXPECT_NEAR((hand.translation() - flange.translation()).norm(), 0, 1e-9);
  // The hand is the flange turned −π/4 about its z.
  const Eigen::Matrix3d hand_expected = flange.linear() * Eigen::AngleAxisd(-M_PI / 4, Eigen::Vector3d::UnitZ());
  EXPECT_LT(rotationAngle(hand.linear(), hand_expected), 1e-9);

  const Eigen::Isometry3d tcp = to_tcp.forward(q0);
  EXPECT_NEAR((tcp.translation() - Eigen::Vector3d(0.088, 0, 0.926 - 0.1034)).norm(), 0, 1e-9);
  EXPECT_LT(rotationAngle(tcp.linear(), hand_expected), 1e-9);

  const auto poses = to_tcp.linkPoses(q0);
  ASSERT_EQ(poses.size(), 10u);
  EXPECT_TRUE(poses[0].isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_NEAR((poses[1].translation() - Eigen::Vector3d(0, 0, 0.333)).norm(), 0, 1e-9);       // link1
  EXPECT_NEAR((poses[4].translation() - Eigen::Vector3d(0.0825, 0, 0.649)).norm(), 0, 1e-9);  // link4 (elbow)
  EXPECT_NEAR((poses[5].translation() - Eigen::Vector3d(0, 0, 1.033)).norm(), 0, 1e-9);       // link5 (wrist centre)
  EXPECT_TRUE(poses.back().isApprox(tcp, 1e-12));
}

TEST(ArmKinematics, ForwardAtRandomPosturesMatchesTheDhTable) {
  const gs::ArmKinematics k(arm7(), "base", "hand");
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomWithin(k, rng);
    const Eigen::Isometry3d flange = dhFlange(q);
    const Eigen::Isometry3d hand = k.forward(q);
    ASSERT_NEAR((hand.translation() - flange.translation()).norm(), 0, 1e-9) << q.transpose();
    ASSERT_LT(rotationAngle(hand.linear(), flange.linear() * Eigen::AngleAxisd(-M_PI / 4, Eigen::Vector3d::UnitZ())),
              1e-9);
  }
}

TEST(ArmKinematics, JacobianMatchesFiniteDifferences) {
  const gs::ArmKinematics k(arm7(), "base", "tcp");
  std::mt19937_64 rng(11);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = randomWithin(k, rng);
    const auto j = k.jacobian(q);
    ASSERT_EQ(j.cols(), 7);
    for (int i = 0; i < 7; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Eigen::Isometry3d tp = k.forward(qp), tm = k.forward(qm);
      const Eigen::Vector3d v = (tp.translation() - tm.translation()) / (2 * h);
      const Eigen::AngleAxisd daa(tp.linear() * tm.linear().transpose());
      const Eigen::Vector3d w = daa.axis() * daa.angle() / (2 * h);
      EXPECT_LT((j.col(i).head<3>() - v).norm(), 1e-6) << "trial " << trial << " joint " << i;
      EXPECT_LT((j.col(i).tail<3>() - w).norm(), 1e-6) << "trial " << trial << " joint " << i;
    }
  }
}

TEST(ArmKinematics, PrismaticFingerChain) {
  const gs::ArmKinematics k(arm7(), "hand", "finger_left");
  ASSERT_EQ(k.dof(), 1);
  EXPECT_DOUBLE_EQ(k.upperLimits()[0], 0.04);
  Eigen::VectorXd q(1);
  q << 0.03;
  EXPECT_NEAR((k.forward(q).translation() - Eigen::Vector3d(0, 0.03, 0)).norm(), 0, 1e-12);
  Eigen::Matrix<double, 6, 1> expected;
  expected << 0, 1, 0, 0, 0, 0;
  EXPECT_NEAR((k.jacobian(q).col(0) - expected).norm(), 0, 1e-12);
}

TEST(ArmKinematics, RejectsBadArguments) {
  const gs::ArmKinematics k(arm7(), "base", "tcp");
  EXPECT_THROW(k.forward(Eigen::VectorXd::Zero(6)), std::invalid_argument);
  Eigen::VectorXd nan_q = Eigen::VectorXd::Zero(7);
  nan_q[2] = std::nan("");
  EXPECT_THROW(k.jacobian(nan_q), std::invalid_argument);
  try {
    k.linkPoses(Eigen::VectorXd::Zero(8));
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected 7 joint values, got 8"), std::string::npos) << e.what();
  }
  Eigen::Isometry3d bad = k.forward(ready());
  bad.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(k.inverse(bad, ready()), std::invalid_argument);
  Eigen::Isometry3d sheared = k.forward(ready());
  sheared.linear()(0, 1) += 0.3;
  EXPECT_THROW(k.inverse(sheared, ready()), std::invalid_argument);
  gs::IkOptions o;
  o.home = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(k.inverse(k.forward(ready()), ready(), o), std::invalid_argument);
}

// Random postures within the limits -> FK -> IK from the ready posture: every one must come back within
// 1 mm and 1°, with every joint within its limits.
TEST(ArmKinematics, InverseReachesFiftyRandomReachablePoses) {
  const gs::ArmKinematics k(arm7(), "base", "tcp");
  std::mt19937_64 rng(2024);
  gs::IkOptions options;
  options.home = ready();
  int successes = 0;
  long total_iterations = 0;
  double worst_p = 0, worst_o = 0;
  const auto start = std::chrono::steady_clock::now();
  const int n = 50;
  for (int trial = 0; trial < n; ++trial) {
    const Eigen::VectorXd q_true = randomWithin(k, rng);
    const Eigen::Isometry3d target = k.forward(q_true);
    options.seed = static_cast<unsigned long long>(trial);
    const gs::IkResult r = k.inverse(target, ready(), options);
    total_iterations += r.iterations;
    ASSERT_EQ(r.q.size(), 7);
    EXPECT_TRUE(((r.q - k.lowerLimits()).array() >= 0).all() && ((k.upperLimits() - r.q).array() >= 0).all())
        << "trial " << trial << ": " << r.q.transpose();
    // Check against FK, not only the solver's own report.
    const Eigen::Isometry3d reached = k.forward(r.q);
    const double ep = (reached.translation() - target.translation()).norm();
    const double eo = rotationAngle(reached.linear(), target.linear());
    EXPECT_NEAR(ep, r.position_error, 1e-9);
    worst_p = std::max(worst_p, ep);
    worst_o = std::max(worst_o, eo);
    const bool ok = r.success && ep < 1e-3 && eo < M_PI / 180;
    successes += ok;
    EXPECT_TRUE(ok) << "trial " << trial << ": position error " << ep << " m, orientation error " << eo
                    << " rad, iterations " << r.iterations;
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::cout << "IK: " << successes << "/" << n << " solved, mean " << double(total_iterations) / n << " iterations, "
            << ms / n << " ms per solve, worst " << worst_p * 1e3 << " mm / " << worst_o * 180 / M_PI << " deg\n";
  RecordProperty("ik_success", successes);
  RecordProperty("ik_mean_iterations", std::to_string(double(total_iterations) / n));
  RecordProperty("ik_ms_per_solve", std::to_string(ms / n));
  EXPECT_EQ(successes, n);
}

TEST(ArmKinematics, InverseIsDeterministicAndStaysWithinLimitsForUnreachableTargets) {
  const gs::ArmKinematics k(arm7(), "base", "tcp");
  Eigen::Isometry3d far = k.forward(ready());
  far.translation() = Eigen::Vector3d(2.0, 0.5, 0.4);  // beyond the ~0.95 m reach
  gs::IkOptions o;
  o.restarts = 2;
  o.max_iterations = 100;
  const gs::IkResult a = k.inverse(far, ready(), o);
  const gs::IkResult b = k.inverse(far, ready(), o);
  EXPECT_FALSE(a.success);
  EXPECT_TRUE(a.q.allFinite());
  EXPECT_TRUE(((a.q - k.lowerLimits()).array() >= 0).all() && ((k.upperLimits() - a.q).array() >= 0).all());
  EXPECT_EQ(a.q, b.q);
  EXPECT_GT(a.iterations, 0);
  EXPECT_LE(a.iterations, 300);  // three attempts of at most 100 (stalled ones end early)
  // The best it can do is stretch toward the target: well short of the 2.06 m to the target.
  EXPECT_GT(a.position_error, 0.8);
}

TEST(ArmKinematics, InverseFromTheAnswerTakesNoIterations) {
  const gs::ArmKinematics k(arm7(), "base", "tcp");
  const gs::IkResult r = k.inverse(k.forward(ready()), ready());
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.q, ready());
}

// The 4-DoF gantry of docs/robots.md: prismatic x, y, lift and a yaw wrist; top-down poses are exactly reachable.
TEST(ArmKinematics, GantryExampleReachesTopDownPoses) {
  const auto m = gs::RobotModel::loadUrdf(std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/urdf/gantry4.urdf");
  const gs::ArmKinematics k(m, "base", "tcp");
  ASSERT_EQ(k.dof(), 4);
  // At q = 0 the tcp hangs 1.0 − 0.075 − 0.315 − 0.015 − 0.07 = 0.525 m above the base, approach pointing down.
  const Eigen::Isometry3d t0 = k.forward(Eigen::VectorXd::Zero(4));
  EXPECT_NEAR((t0.translation() - Eigen::Vector3d(0, 0, 0.525)).norm(), 0, 1e-12);
  EXPECT_NEAR(t0.linear().col(2).z(), -1.0, 1e-12);
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * t0.linear();
  target.translation() = Eigen::Vector3d(0.2, -0.3, 0.1);
  const gs::IkResult r = k.inverse(target, Eigen::VectorXd::Zero(4));
  ASSERT_TRUE(r.success) << r.position_error << " " << r.orientation_error;
  EXPECT_NEAR(r.q[0], 0.2, 1e-4);
  EXPECT_NEAR(r.q[1], -0.3, 1e-4);
  EXPECT_NEAR(r.q[2], 0.425, 1e-4);  // lift moves down (axis −z)
  EXPECT_NEAR(r.q[3], 0.7, 1e-3);    // the wrist turns about the vertical, before the hand's flip
  // A tilted approach is outside what four joints can do: reported as a failure, within limits.
  target.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()) * t0.linear();
  gs::IkOptions o;
  o.restarts = 1;
  const gs::IkResult tilted = k.inverse(target, Eigen::VectorXd::Zero(4), o);
  EXPECT_FALSE(tilted.success);
  EXPECT_NEAR(tilted.orientation_error, 0.5, 1e-3);
}

// The effort limits hold the arm's own weight in every posture: the static gravity torque about each joint
// axis, Σ z·((c − p) × m g) over the links it carries, stays below 70 % of that joint's effort limit, so a
// motor has headroom for a payload.
TEST(ArmKinematics, Arm7EffortLimitsCarryItsOwnWeightEverywhere) {
  const auto& m = arm7();
  const gs::ArmKinematics k(m, "base", "tcp");
  std::mt19937_64 rng(5);
  Eigen::VectorXd worst = Eigen::VectorXd::Zero(7);
  const int hand_index = 8;  // chain: base, link1..link7, hand, tcp
  for (int trial = 0; trial < 2000; ++trial) {
    const auto poses = k.linkPoses(randomWithin(k, rng));
    std::vector<Eigen::Vector3d> com;
    std::vector<double> mass;
    for (size_t c = 1; c < poses.size(); ++c) {
      const auto& link = m.links[k.chainLinks()[c]];
      com.push_back(poses[c] * link.inertial.origin.translation());
      mass.push_back(link.inertial.mass);
    }
    for (const char* f : {"finger_left", "finger_right"}) {
      const auto& link = m.links[m.linkIndex(f)];
      com.push_back(poses[hand_index] * link.inertial.origin.translation());
      mass.push_back(link.inertial.mass);
    }
    for (int j = 0; j < 7; ++j) {
      const Eigen::Vector3d z = poses[j + 1].linear().col(2), p = poses[j + 1].translation();
      double tau = 0;
      for (size_t c = static_cast<size_t>(j); c < com.size(); ++c)
        tau += z.dot((com[c] - p).cross(Eigen::Vector3d(0, 0, -9.81 * mass[c])));
      worst[j] = std::max(worst[j], std::abs(tau));
    }
  }
  EXPECT_LT(worst[0], 1e-9);  // joint 1 turns about the vertical
  for (int j = 0; j < 7; ++j)
    EXPECT_LT(worst[j], 0.7 * m.joints[k.jointIndices()[j]].effort) << "joint" << j + 1 << ": " << worst[j] << " N·m";
  EXPECT_GT(worst[1], 30.0);  // the shoulder does carry most of the arm (≈ 13 kg at up to ≈ 0.4 m)
}

TEST(ArmKinematics, EdgeCasesZeroDofChainAndUndampedSolve) {
  // hand -> tcp is a fixed offset: no joints, FK is the constant 0.1034 m along z.
  const gs::ArmKinematics fixed(arm7(), "hand", "tcp");
  EXPECT_EQ(fixed.dof(), 0);
  const Eigen::VectorXd none(0);
  EXPECT_NEAR((fixed.forward(none).translation() - Eigen::Vector3d(0, 0, 0.1034)).norm(), 0, 1e-12);
  EXPECT_EQ(fixed.jacobian(none).cols(), 0);
  EXPECT_TRUE(fixed.inverse(fixed.forward(none), none).success);
  Eigen::Isometry3d moved = fixed.forward(none);
  moved.translation().x() += 0.01;
  const gs::IkResult r = fixed.inverse(moved, none);
  EXPECT_FALSE(r.success);
  EXPECT_NEAR(r.position_error, 0.01, 1e-12);

  // Undamped (Gauss-Newton) steps from the stretched-out singular posture q = 0 stay finite and within limits.
  const gs::ArmKinematics k(arm7(), "base", "tcp");
  gs::IkOptions o;
  o.damping = 0;
  o.restarts = 2;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(7);
  q0[3] = -0.0698;  // elbow straight, on its limit
  const gs::IkResult u = k.inverse(k.forward(ready()), q0, o);
  EXPECT_TRUE(u.q.allFinite());
  EXPECT_TRUE(((u.q - k.lowerLimits()).array() >= 0).all() && ((k.upperLimits() - u.q).array() >= 0).all());
}
