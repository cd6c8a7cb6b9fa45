#include "graspbench/detector/baselines.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace graspbench {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct BoxScene {
  double x = 0.0, y = 0.0;  // box centre on the table, camera frame, metres
  double yaw = 0.0;         // direction of the 40 mm side from +x towards +y, radians
  double sx = 0.04, sy = 0.12, sz = 0.05;
  double table = 0.8;  // table depth (camera looks straight down), metres
};

// Ray-casts a table plane and boxes into a 640x480 depth image (fx = fy = 570); mask id i + 1 = boxes[i].
// All boxes stand on the table of the first.
RgbdImage render(const std::vector<BoxScene>& boxes) {
  RgbdImage img;
  img.intrinsics = {640, 480, 570.0, 570.0, 319.5, 239.5};
  img.depth = cv::Mat(480, 640, CV_32F);
  img.mask = cv::Mat(480, 640, CV_16U, cv::Scalar(0));
  img.rgb = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  const double table = boxes.front().table;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const double d[3] = {(u - 319.5) / 570.0, (v - 239.5) / 570.0, 1.0};
      double nearest = table;  // d.z = 1: the ray parameter t is the depth
      int id = 0;
      for (std::size_t k = 0; k < boxes.size(); ++k) {
        const BoxScene& b = boxes[k];
        const double c = std::cos(b.yaw), s = std::sin(b.yaw);
        const double half[3] = {b.sx / 2, b.sy / 2, b.sz / 2};
        // Slab test in the box frame; the ray starts at the camera origin.
        const double o_w[3] = {-b.x, -b.y, -(table - b.sz / 2)};
        const double o[3] = {c * o_w[0] + s * o_w[1], -s * o_w[0] + c * o_w[1], o_w[2]};
        const double dl[3] = {c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]};
        double t0 = 0, t1 = 1e9;
        for (int i = 0; i < 3; ++i) {
          if (std::abs(dl[i]) < 1e-15) {
            if (std::abs(o[i]) > half[i]) t0 = 2e9;
            continue;
          }
          double ta = (-half[i] - o[i]) / dl[i], tb = (half[i] - o[i]) / dl[i];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
        }
        if (t0 <= t1 && t0 < nearest) nearest = t0, id = static_cast<int>(k) + 1;
      }
      img.depth.at<float>(v, u) = static_cast<float>(nearest);
      img.mask.at<uint16_t>(v, u) = static_cast<uint16_t>(id);
    }
  for (std::size_t k = 0; k < boxes.size(); ++k) img.object_ids.push_back(static_cast<int>(k) + 1);
  return img;
}

RgbdImage render(const BoxScene& b) { return render(std::vector<BoxScene>{b}); }

// Pixel of the box top's centre.
std::array<double, 2> topCentre(const BoxScene& b) {
  const double z = b.table - b.sz;
  return {319.5 + 570.0 * b.x / z, 239.5 + 570.0 * b.y / z};
}

double widthMetres(const GraspRect& g, double z) { return g.width * z / 570.0; }

// The top grasp closes across the 40 mm side: its angle, its centre split into the offset across the
// box (between the jaws: must be small) and along it (any position along the 120 mm side holds, so
// that tolerance is looser), and its size in metres.
void expectAcrossNarrowSide(const GraspRect& g, const BoxScene& b, double margin, double across_tol_px,
                            double along_tol_px) {
  const auto c = topCentre(b);
  const double dx = g.x - c[0], dy = g.y - c[1];
  EXPECT_LT(angleDifference(g.angle, b.yaw), 15 * kDeg) << "angle " << g.angle / kDeg << " deg";
  EXPECT_LT(std::abs(dx * std::cos(b.yaw) + dy * std::sin(b.yaw)), across_tol_px) << dx << ", " << dy;
  EXPECT_LT(std::abs(-dx * std::sin(b.yaw) + dy * std::cos(b.yaw)), along_tol_px) << dx << ", " << dy;
  EXPECT_NEAR(widthMetres(g, b.table - b.sz), b.sx + margin, 0.005);
  EXPECT_NEAR(g.height * (b.table - b.sz) / 570.0, 0.02, 0.002);
  EXPECT_GE(g.confidence, 0.0);
  EXPECT_LE(g.confidence, 1.0);
}

TEST(Analytic, ClosesAcrossTheNarrowSideOfACentredBox) {
  const BoxScene b;
  auto img = render(b);
  img.table_depth = b.table;
  AnalyticDetector det;
  const auto grasps = det.detect(img);
  ASSERT_FALSE(grasps.empty());
  expectAcrossNarrowSide(grasps.front(), b, det.options().margin, 2.0, 2.0);
  for (std::size_t i = 1; i < grasps.size(); ++i) EXPECT_LE(grasps[i].confidence, grasps[i - 1].confidence);
  // Deterministic: a second run, and a fresh detector, give the same rectangles bit for bit.
  for (const auto& again : {det.detect(img), AnalyticDetector().detect(img)}) {
    ASSERT_EQ(again.size(), grasps.size());
    for (std::size_t i = 0; i < grasps.size(); ++i) {
      EXPECT_EQ(again[i].x, grasps[i].x);
      EXPECT_EQ(again[i].angle, grasps[i].angle);
      EXPECT_EQ(again[i].confidence, grasps[i].confidence);
    }
  }
}

TEST(Analytic, RotatedOffCentreBoxWithRansacPlane) {
  BoxScene b;
  b.x = 0.04;
  b.y = -0.03;
  b.yaw = 30 * kDeg;
  const auto img = render(b);  // no table_depth: the support plane comes from RANSAC
  AnalyticDetector det;
  const cv::Mat h = det.heightMap(img);
  EXPECT_NEAR(h.at<float>(20, 20), 0.0, 1e-4);  // a table pixel
  const auto c = topCentre(b);
  EXPECT_NEAR(h.at<float>(static_cast<int>(c[1]), static_cast<int>(c[0])), 0.05, 1e-4);
  const auto grasps = det.detect(img);
  ASSERT_FALSE(grasps.empty());
  expectAcrossNarrowSide(grasps.front(), b, det.options().margin, 2.0, 3.0);
}

TEST(Analytic, SurvivesKinectLikeNoiseAndDropouts) {
  BoxScene b;
  b.x = -0.05;
  b.y = 0.02;
  b.yaw = 110 * kDeg;
  auto img = render(b);
  // Axial noise of a Kinect at 0.8 m (Nguyen et al. 2012: 1.2 mm + 1.9 mm (z - 0.4)^2 = 1.5 mm) and 2 %
  // of the pixels missing.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.0015);
  for (int v = 0; v < img.depth.rows; ++v)
    for (int u = 0; u < img.depth.cols; ++u) {
      float& z = img.depth.at<float>(v, u);
      z = rng() % 50 == 0 ? 0.0f : static_cast<float>(z + noise(rng));
    }
  AnalyticDetector det;
  const auto grasps = det.detect(img);
  ASSERT_FALSE(grasps.empty());
  expectAcrossNarrowSide(grasps.front(), b, det.options().margin, 2.0, 5.0);
}

TEST(Analytic, ASeamOfMissingDepthDoesNotSplitTheObject) {
  // A one-pixel column without depth runs down the middle of the box's top (a specular stripe, say).
  BoxScene b;
  auto img = render(b);
  img.table_depth = b.table;
  for (int v = 0; v < img.depth.rows; ++v)
    if (img.mask.at<uint16_t>(v, 320)) img.depth.at<float>(v, 320) = 0.0f;
  AnalyticDetector det;
  const auto grasps = det.detect(img);
  ASSERT_FALSE(grasps.empty());
  expectAcrossNarrowSide(grasps.front(), b, det.options().margin, 2.0, 3.0);
}

TEST(Analytic, ANeighbourBlockingAFingerLowersConfidence) {
  // Box A stands alone; box B has box C 6 mm beside its 120 mm face, half the 12 mm a finger needs.
  // The gap straddles the optical axis, so both walls face away from the camera and the table shows
  // through it.
  BoxScene a, b, c;
  a.y = 0.145;  // beyond B's and C's ends, its long faces near the axis
  b.x = -0.023;
  c.x = 0.023;
  auto img = render({a, b, c});
  img.table_depth = 0.8;
  const auto grasps = AnalyticDetector().detect(img);
  ASSERT_FALSE(grasps.empty());
  const auto onBox = [&](const GraspRect& g) {
    return img.mask.at<uint16_t>(static_cast<int>(std::lround(g.y)), static_cast<int>(std::lround(g.x)));
  };
  EXPECT_EQ(onBox(grasps.front()), 1);  // the free box comes first
  double best_b = -1;
  for (const auto& g : grasps)
    if (onBox(g) == 2) best_b = std::max(best_b, g.confidence);
  ASSERT_GE(best_b, 0.0) << "box B still has a (worse) grasp";
  // Half of one of B's two finger boxes overlaps C: clearance drops by about a quarter, confidence by
  // about 0.35 * 0.25 = 0.09 (measured: 1.00 for A, 0.88 for B).
  EXPECT_LT(best_b, grasps.front().confidence - 0.05);
  EXPECT_GT(best_b, grasps.front().confidence - 0.2);
}

TEST(Analytic, BoxWiderThanTheStrokeGivesNoGrasp) {
  BoxScene b;
  b.sx = 0.10;  // 100 mm x 120 mm: neither side fits an 80 mm stroke
  auto img = render(b);
  img.table_depth = b.table;
  EXPECT_TRUE(AnalyticDetector().detect(img).empty());
}

TEST(Oracle, ClosesAcrossTheNarrowSideFromTheMask) {
  BoxScene b;
  b.yaw = -50 * kDeg;
  b.x = -0.03;
  const auto img = render(b);
  OracleDetector det;
  EXPECT_TRUE(det.usesGroundTruth());
  const auto grasps = det.detect(img);
  ASSERT_EQ(grasps.size(), 1u);
  expectAcrossNarrowSide(grasps.front(), b, 0.01, 2.0, 2.0);
  EXPECT_GT(grasps.front().confidence, 0.5);  // 50 mm fits the 80 mm stroke
}

TEST(Oracle, NeedsAMask) {
  auto img = render(BoxScene{});
  img.mask.release();
  EXPECT_THROW(OracleDetector().detect(img), std::invalid_argument);
}

TEST(Random, ReproducibleForASeed) {
  auto img = render(BoxScene{});
  img.table_depth = 0.8;
  RandomDetector a({}, 42), b({}, 42), c({}, 43);
  const auto ga = a.detect(img), gb = b.detect(img), gc = c.detect(img);
  ASSERT_EQ(ga.size(), 10u);
  ASSERT_EQ(gb.size(), ga.size());
  bool differs = false;
  for (std::size_t i = 0; i < ga.size(); ++i) {
    EXPECT_EQ(ga[i].x, gb[i].x);
    EXPECT_EQ(ga[i].angle, gb[i].angle);
    EXPECT_EQ(ga[i].confidence, gb[i].confidence);
    differs |= ga[i].x != gc[i].x;
    // Centres lie on the box (the only pixels above the table).
    EXPECT_EQ(img.mask.at<uint16_t>(static_cast<int>(ga[i].y), static_cast<int>(ga[i].x)), 1);
    EXPECT_GE(ga[i].confidence, 0.0);
    EXPECT_LT(ga[i].confidence, 1.0);
    const double w = widthMetres(ga[i], 0.75);
    EXPECT_GE(w, 0.01 - 1e-9);
    EXPECT_LE(w, 0.08 + 1e-9);
  }
  EXPECT_TRUE(differs);
  a.reseed(42);
  const auto again = a.detect(img);
  EXPECT_EQ(again.front().x, ga.front().x);
  EXPECT_EQ(again.front().confidence, ga.front().confidence);
}

TEST(Registry, BuiltinsRegisterIdempotentlyAndParseParams) {
  registerBuiltinDetectors();
  registerBuiltinDetectors();
  auto& reg = DetectorRegistry::instance();
  for (const char* name : {"analytic", "oracle", "random"}) EXPECT_TRUE(reg.contains(name)) << name;
  DetectorConfig cfg;
  cfg.seed = 7;
  cfg.params = {{"count", "3"}};
  EXPECT_EQ(reg.create("random", cfg)->detect(render(BoxScene{})).size(), 3u);
  cfg.params = {{"max_opening", "wide"}};
  try {
    reg.create("analytic", cfg);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("params.max_opening"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("wide"), std::string::npos) << e.what();
  }
  cfg.params = {{"max_openning", "0.1"}};
  EXPECT_THROW(reg.create("oracle", cfg), std::invalid_argument);
  cfg.params = {{"angles", "0"}};
  EXPECT_THROW(reg.create("analytic", cfg), std::invalid_argument);
}

}  // namespace
}  // namespace graspbench
