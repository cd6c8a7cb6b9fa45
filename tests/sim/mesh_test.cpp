// Collision hulls: simplifiedHull keeps a hull within its tolerance with a fraction of the vertices.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "graspbench/sim/mesh.hpp"

using namespace graspbench::sim;

namespace {

/// A UV sphere's vertices (radius r, `rings` × `segments`, plus the poles), as a turned ball's hull has.
ConvexPiece uvSphere(double r, int rings, int segments) {
  ConvexPiece p{{0, 0, r}, {0, 0, -r}};
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double theta = M_PI * i / rings, phi = 2 * M_PI * j / segments;
      p.emplace_back(r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi), r * std::cos(theta));
    }
  return p;
}

double support(const ConvexPiece& p, const Eigen::Vector3d& u) {
  double best = -1e9;
  for (const auto& v : p) best = std::max(best, v.dot(u));
  return best;
}

}  // namespace

TEST(SimplifiedHull, ABallKeepsItsShapeWithAFractionOfTheVertices) {
  const ConvexPiece ball = uvSphere(0.035, 24, 40);  // 922 vertices, like the shipped balls' hulls
  ASSERT_EQ(ball.size(), 922u);
  const ConvexPiece simple = simplifiedHull(ball);
  EXPECT_LT(simple.size(), ball.size() / 4) << simple.size() << " vertices";
  EXPECT_GE(simple.size(), 20u);
  // A subset of the original vertices: the hull can only shrink.
  for (const auto& v : simple)
    EXPECT_TRUE(std::any_of(ball.begin(), ball.end(), [&](const Eigen::Vector3d& w) { return (v - w).norm() == 0; }));
  // Its extent in any direction falls short of the ball's by less than the tolerance (plus the curvature
  // between the face planes it was checked against, well under it at this size).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d u = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const double loss = support(ball, u) - support(simple, u);
    EXPECT_GE(loss, -1e-12);
    worst = std::max(worst, loss);
  }
  EXPECT_LT(worst, kHullSimplificationTolerance * 1.5) << worst;
  EXPECT_GT(worst, 0.0);  // it did simplify
  // A looser tolerance gives fewer vertices still; a tighter one more.
  EXPECT_LT(simplifiedHull(ball, 3e-3).size(), simple.size());
  EXPECT_GT(simplifiedHull(ball, 1e-4).size(), simple.size());
}

TEST(SimplifiedHull, SmallAndFlatPiecesComeBackUnchanged) {
  ConvexPiece box;
  for (int i = 0; i < 8; ++i) box.emplace_back(i & 1 ? 0.02 : -0.02, i & 2 ? 0.03 : -0.03, i & 4 ? 0.01 : -0.01);
  EXPECT_EQ(simplifiedHull(box), box);
  ConvexPiece disc;  // coplanar: no volume to simplify
  for (int j = 0; j < 32; ++j) disc.emplace_back(0.05 * std::cos(j * M_PI / 16), 0.05 * std::sin(j * M_PI / 16), 0.0);
  EXPECT_EQ(simplifiedHull(disc), disc);
}
