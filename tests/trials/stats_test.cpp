// Wilson intervals against hand-computed values and the regression gate's decisions on constructed counts.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "graspbench/trials/stats.hpp"

using namespace graspbench::trials;

TEST(Wilson, MatchesHandComputedValues) {
  // 9/10, z = 1.96: centre (0.9 + z²/20) / (1 + z²/10) = 0.78898, half-width 0.19314.
  auto w = wilsonInterval(9, 10);
  EXPECT_NEAR(w.first, 0.59585, 1e-4);
  EXPECT_NEAR(w.second, 0.98212, 1e-4);
  // 0/10: the lower end is 0, the upper end z²/(n + z²) = 3.8415 / 13.8415 = 0.27753.
  w = wilsonInterval(0, 10);
  EXPECT_NEAR(w.first, 0.0, 1e-12);
  EXPECT_NEAR(w.second, 0.27753, 1e-4);
  // 10/10 mirrors 0/10.
  w = wilsonInterval(10, 10);
  EXPECT_NEAR(w.first, 1 - 0.27753, 1e-4);
  EXPECT_NEAR(w.second, 1.0, 1e-12);
  // 190/200 (the paper-sized run at 95%).
  w = wilsonInterval(190, 200);
  EXPECT_NEAR(w.first, 0.91042, 1e-4);
  EXPECT_NEAR(w.second, 0.97262, 1e-4);
}

TEST(Wilson, EmptyRunAndBadCounts) {
  const auto w = wilsonInterval(0, 0);
  EXPECT_EQ(w.first, 0.0);
  EXPECT_EQ(w.second, 1.0);
  EXPECT_THROW(wilsonInterval(5, 4), std::invalid_argument);
  EXPECT_THROW(wilsonInterval(-1, 4), std::invalid_argument);
}

TEST(Binomial, CdfExactValues) {
  EXPECT_NEAR(binomialCdf(1, 3, 0.5), 0.5, 1e-12);          // (1 + 3) / 8
  EXPECT_NEAR(binomialCdf(0, 4, 0.25), 0.31640625, 1e-12);  // 0.75^4
  EXPECT_NEAR(binomialCdf(36, 40, 0.95), 0.13815, 1e-4);
  EXPECT_NEAR(binomialCdf(35, 40, 0.95), 0.04803, 1e-4);
  EXPECT_EQ(binomialCdf(40, 40, 0.95), 1.0);
  EXPECT_EQ(binomialCdf(-1, 40, 0.95), 0.0);
}

TEST(Check, TwoProportionDecision) {
  // 180/200 vs 190/200: pooled 0.925, se 0.026339, z = -1.8983, p = 0.0288 < 0.05.
  CheckResult r = checkAgainstBaseline(180, 200, 190, 200);
  EXPECT_TRUE(r.regression);
  EXPECT_NEAR(r.statistic, -1.8983, 1e-3);
  EXPECT_NEAR(r.p_value, 0.02883, 1e-4);
  // 185/200 vs 190/200: z = -1.0328, p = 0.151: within noise.
  r = checkAgainstBaseline(185, 200, 190, 200);
  EXPECT_FALSE(r.regression);
  EXPECT_NEAR(r.p_value, 0.15085, 1e-4);
  // Better than the baseline never fails (one-sided).
  EXPECT_FALSE(checkAgainstBaseline(200, 200, 150, 200).regression);
  // Identical perfect runs: pooled variance 0, no evidence of a drop.
  r = checkAgainstBaseline(40, 40, 200, 200);
  EXPECT_FALSE(r.regression);
  EXPECT_EQ(r.p_value, 1.0);
  // A stricter alpha turns the first case into a pass.
  EXPECT_FALSE(checkAgainstBaseline(180, 200, 190, 200, 0.01).regression);
  EXPECT_THROW(checkAgainstBaseline(1, 0, 1, 1), std::invalid_argument);
}

TEST(Check, MinimumRateDecision) {
  // 36/40 against 95%: P(K <= 36) = 0.138: not significantly below.
  CheckResult r = checkAgainstMinimum(36, 40, 0.95);
  EXPECT_FALSE(r.regression);
  EXPECT_NEAR(r.p_value, 0.13815, 1e-4);
  // 35/40: P(K <= 35) = 0.048 < 0.05: a regression.
  r = checkAgainstMinimum(35, 40, 0.95);
  EXPECT_TRUE(r.regression);
  EXPECT_EQ(r.explanation.find("not significantly"), std::string::npos);
  EXPECT_THROW(checkAgainstMinimum(3, 4, 1.5), std::invalid_argument);
  EXPECT_THROW(checkAgainstMinimum(0, 0, 0.5), std::invalid_argument);
}

TEST(TwoProportion, MatchesHandComputedValues) {
  // 45/50 vs 35/50: pooled 0.8, se = sqrt(0.8 · 0.2 · 2/50) = 0.08, z = 0.2 / 0.08 = 2.5, p = 2Φ(−2.5) = 0.012419.
  EXPECT_NEAR(twoProportionZ(45, 50, 35, 50), 2.5, 1e-12);
  EXPECT_NEAR(twoProportionPValue(45, 50, 35, 50), 0.0124193, 1e-6);
  // Symmetric in the order of the runs, up to the sign of z.
  EXPECT_NEAR(twoProportionZ(35, 50, 45, 50), -2.5, 1e-12);
  EXPECT_NEAR(twoProportionPValue(35, 50, 45, 50), 0.0124193, 1e-6);
  // Equal rates, and rates that agree exactly at 0 or 1: nothing to reject.
  EXPECT_DOUBLE_EQ(twoProportionPValue(20, 40, 10, 20), 1.0);
  EXPECT_DOUBLE_EQ(twoProportionPValue(40, 40, 20, 20), 1.0);
  EXPECT_DOUBLE_EQ(twoProportionPValue(0, 40, 0, 20), 1.0);
  EXPECT_THROW(twoProportionZ(5, 4, 1, 2), std::invalid_argument);
  EXPECT_THROW(twoProportionZ(0, 0, 1, 2), std::invalid_argument);
}

TEST(Holm, StepDownAdjustmentInInputOrder) {
  // Sorted 0.005, 0.01, 0.03, 0.04 with m = 4: 4·0.005 = 0.02, 3·0.01 = 0.03, 2·0.03 = 0.06, max(0.06, 1·0.04) = 0.06.
  const std::vector<double> adjusted = holmAdjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(adjusted.size(), 4u);
  EXPECT_NEAR(adjusted[0], 0.03, 1e-12);
  EXPECT_NEAR(adjusted[1], 0.06, 1e-12);
  EXPECT_NEAR(adjusted[2], 0.06, 1e-12);
  EXPECT_NEAR(adjusted[3], 0.02, 1e-12);
  // Capped at 1; a single test is not adjusted; an empty family stays empty.
  EXPECT_DOUBLE_EQ(holmAdjust({0.5, 0.6})[0], 1.0);
  EXPECT_DOUBLE_EQ(holmAdjust({0.02})[0], 0.02);
  EXPECT_TRUE(holmAdjust({}).empty());
  EXPECT_THROW(holmAdjust({0.1, 1.5}), std::invalid_argument);
}
