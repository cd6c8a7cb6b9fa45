#include "graspbench/detector/metric.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace graspbench {
namespace {

cv::RotatedRect toRotatedRect(const GraspRect& r) {
  // cv::RotatedRect's angle turns its width side from +x towards +y (degrees), as GraspRect::angle does.
  return cv::RotatedRect(cv::Point2f(static_cast<float>(r.x), static_cast<float>(r.y)),
                         cv::Size2f(static_cast<float>(std::abs(r.width)), static_cast<float>(std::abs(r.height))),
                         static_cast<float>(r.angle * 180.0 / std::numbers::pi));
}

// Position of (x, y) relative to a polygon: 0 outside, 1 inside, 2 on a vertex, 3 on an edge.
// Ray-crossing test counting right and left crossings separately (O'Rourke, Computational Geometry
// in C, ch. 7), which is the rule skimage.draw.polygon uses; any non-zero result counts as covered.
int pointInPolygon(const std::array<std::array<double, 2>, 4>& poly, double x, double y) {
  constexpr double kEps = 1e-12;
  int right = 0, left = 0;
  double x1 = poly[3][0] - x, y1 = poly[3][1] - y;
  for (const auto& p : poly) {
    const double x0 = p[0] - x, y0 = p[1] - y;
    if (std::abs(x0) < kEps && std::abs(y0) < kEps) return 2;
    if ((y0 > 0) != (y1 > 0) && (x0 * y1 - x1 * y0) / (y1 - y0) > 0) ++right;
    if ((y0 < 0) != (y1 < 0) && (x0 * y1 - x1 * y0) / (y1 - y0) < 0) ++left;
    x1 = x0;
    y1 = y0;
  }
  if ((right & 1) != (left & 1)) return 3;
  return (right & 1) ? 1 : 0;
}

std::vector<std::array<int, 2>> rasterise(const std::array<std::array<double, 2>, 4>& poly) {
  double xmin = poly[0][0], xmax = xmin, ymin = poly[0][1], ymax = ymin;
  for (const auto& p : poly) {
    xmin = std::min(xmin, p[0]);
    xmax = std::max(xmax, p[0]);
    ymin = std::min(ymin, p[1]);
    ymax = std::max(ymax, p[1]);
  }
  // skimage: the bounding box starts at int(max(0, min)) and ends at ceil(max), inclusive.
  const long c0 = static_cast<long>(std::max(0.0, xmin)), c1 = static_cast<long>(std::ceil(xmax));
  const long r0 = static_cast<long>(std::max(0.0, ymin)), r1 = static_cast<long>(std::ceil(ymax));
  std::vector<std::array<int, 2>> out;
  for (long r = r0; r <= r1; ++r)
    for (long c = c0; c <= c1; ++c)
      if (pointInPolygon(poly, static_cast<double>(c), static_cast<double>(r)) != 0)
        out.push_back({static_cast<int>(c), static_cast<int>(r)});
  return out;  // row-major order, hence sorted by (row, column)
}

double rasterisedIou(const std::array<std::array<double, 2>, 4>& a, const std::array<std::array<double, 2>, 4>& b) {
  const auto pa = rasterise(a), pb = rasterise(b);
  const auto less = [](const std::array<int, 2>& u, const std::array<int, 2>& v) {
    return u[1] != v[1] ? u[1] < v[1] : u[0] < v[0];
  };
  std::size_t inter = 0;
  for (auto ia = pa.begin(), ib = pb.begin(); ia != pa.end() && ib != pb.end();) {
    if (less(*ia, *ib))
      ++ia;
    else if (less(*ib, *ia))
      ++ib;
    else {
      ++inter;
      ++ia;
      ++ib;
    }
  }
  const std::size_t uni = pa.size() + pb.size() - inter;
  return uni == 0 ? 0.0 : static_cast<double>(inter) / static_cast<double>(uni);
}

}  // namespace

double jaccardExact(const GraspRect& a, const GraspRect& b) {
  const double area_a = std::abs(a.width * a.height), area_b = std::abs(b.width * b.height);
  double inter = 0.0;
  if (area_a > 0.0 && area_b > 0.0) {
    std::vector<cv::Point2f> pts;
    const int kind = cv::rotatedRectangleIntersection(toRotatedRect(a), toRotatedRect(b), pts);
    if (kind != cv::INTERSECT_NONE && pts.size() >= 3) {
      std::vector<cv::Point2f> hull;
      cv::convexHull(pts, hull);  // the vertices come unordered in some OpenCV versions
      inter = cv::contourArea(hull);
    }
  }
  // Float rounding inside OpenCV can push the intersection marginally past the smaller area.
  inter = std::min({inter, area_a, area_b});
  const double uni = area_a + area_b - inter;
  return uni <= 0.0 ? 0.0 : inter / uni;
}

double jaccardRasterised(const GraspRect& a, const GraspRect& b) { return rasterisedIou(a.corners(), b.corners()); }

std::vector<std::array<int, 2>> rasterisePixels(const GraspRect& rect) { return rasterise(rect.corners()); }

double jaccard(const GraspRect& prediction, const GraspRect& ground_truth, const MetricOptions& options) {
  if (options.mode == IouMode::kExact) return jaccardExact(prediction, ground_truth);
  auto gt = ground_truth.corners();
  if (options.round_ground_truth_corners)
    for (auto& p : gt) p = {std::round(p[0]), std::round(p[1])};
  return rasterisedIou(prediction.corners(), gt);
}

std::optional<double> bestIou(const GraspRect& prediction, const std::vector<GraspRect>& ground_truth,
                              const MetricOptions& options) {
  std::optional<double> best;
  for (const auto& gt : ground_truth) {
    if (!(angleDifference(prediction.angle, gt.angle) < options.angle_threshold)) continue;
    const double iou = jaccard(prediction, gt, options);
    if (!best || iou > *best) best = iou;
  }
  return best;
}

bool graspCorrect(const GraspRect& prediction, const std::vector<GraspRect>& ground_truth,
                  const MetricOptions& options) {
  for (const auto& gt : ground_truth)
    if (angleDifference(prediction.angle, gt.angle) < options.angle_threshold &&
        jaccard(prediction, gt, options) > options.iou_threshold)
      return true;
  return false;
}

bool imageCorrect(const std::vector<GraspRect>& predictions, const std::vector<GraspRect>& ground_truth,
                  const MetricOptions& options) {
  if (predictions.empty()) return false;
  const auto top = std::max_element(predictions.begin(), predictions.end(),  // first of the most confident
                                    [](const GraspRect& a, const GraspRect& b) { return a.confidence < b.confidence; });
  return graspCorrect(*top, ground_truth, options);
}

}  // namespace graspbench
