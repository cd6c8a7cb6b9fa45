// Portable random variates: fixed values for a fixed seed (these numbers must not change between standard
// libraries or releases; a change here changes every seeded result), and the right moments over many draws.
#include "graspbench/common/random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <vector>

namespace graspbench::random {
namespace {

constexpr int kDraws = 100000;

TEST(Random, GoldenValuesForSeed42) {
  std::mt19937_64 u(42);
  EXPECT_EQ(unit(u), 0.75515553295453897);
  EXPECT_EQ(unit(u), 0.63903139385469743);
  EXPECT_EQ(unit(u), 0.7521452007480266);
  std::mt19937_64 n(42);
  EXPECT_EQ(standardNormal(n), 1.2938204232729367);
  EXPECT_EQ(standardNormal(n), 0.39797739618378869);
  EXPECT_EQ(standardNormal(n), 1.1185550524574781);
  std::mt19937_64 i(42);
  EXPECT_EQ(uniformInt(i, -5, 5), -3);
  EXPECT_EQ(uniformInt(i, -5, 5), -5);
  EXPECT_EQ(uniformInt(i, -5, 5), 4);
  std::mt19937_64 b(42);
  std::vector<int> coins;
  for (int k = 0; k < 8; ++k) coins.push_back(bernoulli(b, 0.3));
  EXPECT_EQ(coins, (std::vector<int>{0, 0, 0, 1, 0, 1, 0, 0}));
  std::mt19937_64 s(42);
  std::vector<int> order(8);
  std::iota(order.begin(), order.end(), 0);
  shuffle(order.begin(), order.end(), s);
  EXPECT_EQ(order, (std::vector<int>{7, 0, 5, 1, 2, 4, 3, 6}));
}

TEST(Random, UniformStaysInRangeWithTheRightMoments) {
  std::mt19937_64 rng(1);
  double sum = 0, sum2 = 0;
  for (int k = 0; k < kDraws; ++k) {
    const double x = uniform(rng, -2.0, 3.0);
    ASSERT_GE(x, -2.0);
    ASSERT_LT(x, 3.0);
    sum += x, sum2 += x * x;
  }
  const double mean = sum / kDraws, var = sum2 / kDraws - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.02);  // σ of the mean: 1.44 / √1e5 ≈ 0.0046
  EXPECT_NEAR(var, 25.0 / 12.0, 0.03);
}

TEST(Random, UniformIntCoversItsClosedRangeEvenly) {
  std::mt19937_64 rng(2);
  std::vector<int> counts(7, 0);
  for (int k = 0; k < kDraws; ++k) {
    const int v = uniformInt(rng, 3, 9);
    ASSERT_GE(v, 3);
    ASSERT_LE(v, 9);
    ++counts[v - 3];
  }
  for (int c : counts) EXPECT_NEAR(c, kDraws / 7.0, 600);  // σ ≈ 111
  EXPECT_EQ(uniformInt(rng, 4, 4), 4);
}

TEST(Random, StandardNormalHasZeroMeanAndUnitVariance) {
  std::mt19937_64 rng(3);
  double sum = 0, sum2 = 0, sum4 = 0;
  int beyond2 = 0;
  for (int k = 0; k < kDraws; ++k) {
    const double x = standardNormal(rng);
    sum += x, sum2 += x * x, sum4 += x * x * x * x;
    beyond2 += std::abs(x) > 2.0;
  }
  const double mean = sum / kDraws, var = sum2 / kDraws - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.015);         // σ of the mean ≈ 0.0032
  EXPECT_NEAR(var, 1.0, 0.02);           // σ of the variance ≈ 0.0045
  EXPECT_NEAR(sum4 / kDraws, 3.0, 0.1);  // a normal's fourth moment
  EXPECT_NEAR(beyond2 / double(kDraws), 0.0455, 0.004);
  std::mt19937_64 again(3);
  EXPECT_NEAR(
      normal(again, 10.0, 0.5),
      10.0 + 0.5 *
                 [] {
                   std::mt19937_64 r(3);
                   return standardNormal(r);
                 }(),
      1e-15);
}

TEST(Random, BernoulliHitsItsProbability) {
  std::mt19937_64 rng(4);
  int hits = 0;
  for (int k = 0; k < kDraws; ++k) hits += bernoulli(rng, 0.25);
  EXPECT_NEAR(hits / double(kDraws), 0.25, 0.006);  // σ ≈ 0.0014
  for (int k = 0; k < 100; ++k) {
    EXPECT_FALSE(bernoulli(rng, 0.0));
    EXPECT_TRUE(bernoulli(rng, 1.0));
  }
}

TEST(Random, ShuffleIsAPermutationWithUniformPositions) {
  std::mt19937_64 rng(5);
  std::vector<int> first_slot(5, 0);
  for (int k = 0; k < 20000; ++k) {
    std::vector<int> v{0, 1, 2, 3, 4};
    shuffle(v.begin(), v.end(), rng);
    std::vector<int> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    ASSERT_EQ(sorted, (std::vector<int>{0, 1, 2, 3, 4}));
    ++first_slot[v[0]];
  }
  for (int c : first_slot) EXPECT_NEAR(c, 4000, 250);  // σ ≈ 57
}

TEST(Random, UniformQuaternionsAreUnitAndCoverTheSphereEvenly) {
  std::mt19937_64 rng(9);
  constexpr int kDraws = 40000;
  double mean_z = 0, mean_abs_z = 0, mean_w = 0;
  for (int k = 0; k < kDraws; ++k) {
    const auto [w, x, y, z] = uniformQuaternion(rng);
    ASSERT_NEAR(w * w + x * x + y * y + z * z, 1.0, 1e-12);
    // z component of the rotated z axis: uniform on [-1, 1] for a uniform rotation (Archimedes).
    const double zz = 1 - 2 * (x * x + y * y);
    mean_z += zz / kDraws;
    mean_abs_z += std::abs(zz) / kDraws;
    mean_w += std::abs(w) / kDraws;
  }
  EXPECT_NEAR(mean_z, 0.0, 0.015);     // σ of the mean ≈ 0.0029
  EXPECT_NEAR(mean_abs_z, 0.5, 0.01);  // σ ≈ 0.0014
  // w of a uniform point on S³ has density (2/π)√(1 − w²): E|w| = 4/(3π) = 0.4244.
  EXPECT_NEAR(mean_w, 4 / (3 * 3.14159265358979), 0.01);
}

}  // namespace
}  // namespace graspbench::random
