#pragma once
// Tiny DSGD configurations and synthetic RGB-D scenes for the dsgd tests.
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "graspbench/detector/dsgd.hpp"

#include "support/test_scratch.hpp"

namespace graspbench::testing_dsgd {

/// A configuration small enough to train for a few steps in seconds.
inline DsgdConfig tinyConfig() {
  DsgdConfig c = DsgdConfig::named("cpu-small");
  c.name = "tiny";
  c.input_size = 64;
  c.ggn = c.pgn = c.rgn = DenseNetSpec{4, {1, 1, 1}, 1};
  c.srn_channels = 8;
  c.seg_channels = 8;
  c.pgn_up_channels = {8, 8, 8, 8};
  c.regions = 16;
  return c;
}

/// A block of `length`×`breadth` pixels at (cx, cy) rotated by `angle` on a table, seen from above:
/// RGB (grey table, coloured block), depth (table 0.70 m, block top 0.65 m), mask, and the grasp that
/// closes across the block's breadth at its centre.
inline DsgdSample blockScene(int w, int h, double cx, double cy, double length, double breadth, double angle) {
  DsgdSample s;
  s.image.rgb = cv::Mat(h, w, CV_8UC3, cv::Scalar(90, 90, 90));
  s.image.depth = cv::Mat(h, w, CV_32FC1, cv::Scalar(0.70f));
  s.object_mask = cv::Mat(h, w, CV_8UC1, cv::Scalar(0));
  const cv::RotatedRect block({float(cx), float(cy)}, {float(length), float(breadth)},
                              float(angle * 180 / std::numbers::pi));
  cv::Point2f p[4];
  block.points(p);
  std::vector<cv::Point> poly(p, p + 4);
  cv::fillConvexPoly(s.image.rgb, poly, cv::Scalar(200, 60, 40));
  cv::fillConvexPoly(s.image.depth, poly, cv::Scalar(0.65f));
  cv::fillConvexPoly(s.object_mask, poly, cv::Scalar(1));
  GraspRect g;
  g.x = cx, g.y = cy;
  g.width = 1.4 * breadth;
  g.height = 0.5 * breadth;
  g.angle = angle + std::numbers::pi / 2;  // close across the breadth
  s.grasps.push_back(g);
  return s;
}

/// `n` random block scenes of size w×h, seeded.
inline std::vector<DsgdSample> blockScenes(int n, int w, int h, unsigned long long seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<DsgdSample> out;
  for (int i = 0; i < n; ++i) {
    const double side = std::min(w, h);
    out.push_back(blockScene(w, h, w / 2.0 + (u(rng) - 0.5) * side * 0.3, h / 2.0 + (u(rng) - 0.5) * side * 0.3,
                             side * (0.35 + 0.15 * u(rng)), side * (0.12 + 0.05 * u(rng)), u(rng) * std::numbers::pi));
  }
  return out;
}

/// A path inside this process's scratch folder (unique per process, so parallel ctest processes never share a
/// file; removed with everything in it when the process exits).
inline std::string tempPath(const std::string& name) {
  static const graspbench_test::ScratchDir dir("dsgd");
  return (dir / name).string();
}

}  // namespace graspbench::testing_dsgd
