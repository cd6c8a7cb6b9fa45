#include "graspbench/detector/grasp_rect.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace graspbench {

std::array<std::array<double, 2>, 4> GraspRect::corners() const {
  // Closing direction (along width) and jaw direction (along height).
  const double cw = std::cos(angle), sw = std::sin(angle);
  const double hw = 0.5 * width, hh = 0.5 * height;
  const double jx = -sw * hh, jy = cw * hh;  // half jaw vector
  const double ox = cw * hw, oy = sw * hw;   // half opening vector
  // Jaw 1 at centre - opening, jaw 2 at centre + opening.
  return {
      {{x - ox + jx, y - oy + jy}, {x - ox - jx, y - oy - jy}, {x + ox - jx, y + oy - jy}, {x + ox + jx, y + oy + jy}}};
}

GraspRect GraspRect::fromCorners(const std::array<std::array<double, 2>, 4>& c) {
  GraspRect r;
  r.x = 0.25 * (c[0][0] + c[1][0] + c[2][0] + c[3][0]);
  r.y = 0.25 * (c[0][1] + c[1][1] + c[2][1] + c[3][1]);
  // Opening runs from corner 1 to corner 2; the jaw edge from corner 0 to corner 1.
  const double dx = c[2][0] - c[1][0], dy = c[2][1] - c[1][1];
  r.width = std::hypot(dx, dy);
  r.height = std::hypot(c[1][0] - c[0][0], c[1][1] - c[0][1]);
  r.angle = std::atan2(dy, dx);
  return r;
}

std::array<std::array<double, 2>, 4> GraspRect::cornellCorners() const {
  // Our order is [jaw1a, jaw1b, jaw2b, jaw2a] with 1->2 the opening; Cornell's starts one corner later.
  const auto c = corners();
  return {{c[1], c[2], c[3], c[0]}};
}

GraspRect GraspRect::fromCornellCorners(const std::array<std::array<double, 2>, 4>& p) {
  return fromCorners({{p[3], p[0], p[1], p[2]}});
}

double normalizeAngle(double angle) {
  double a = std::fmod(angle, std::numbers::pi);
  if (a < 0) a += std::numbers::pi;
  if (a >= std::numbers::pi) a -= std::numbers::pi;
  return a;
}

double angleDifference(double a, double b) {
  double d = std::fmod(std::abs(a - b), std::numbers::pi);
  return std::min(d, std::numbers::pi - d);
}

void sortByConfidence(std::vector<GraspRect>& grasps) {
  std::stable_sort(grasps.begin(), grasps.end(),
                   [](const GraspRect& a, const GraspRect& b) { return a.confidence > b.confidence; });
}

}  // namespace graspbench
