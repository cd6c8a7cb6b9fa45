#include "graspbench/detector/table_objects.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

namespace graspbench {

cv::Mat heightAboveSupport(const RgbdImage& image, const SupportPlaneOptions& options, const std::string& who) {
  const cv::Mat& depth = image.depth;
  if (depth.empty()) throw std::invalid_argument(who + ": RgbdImage::depth is empty");
  if (depth.type() != CV_32FC1)
    throw std::invalid_argument(who + ": RgbdImage::depth must be CV_32FC1 metres, got OpenCV type " +
                                std::to_string(depth.type()));
  const auto& k = image.intrinsics;
  if (!(k.fx > 0) || !(k.fy > 0))
    throw std::invalid_argument(who + ": intrinsics fx, fy must be > 0, got " + std::to_string(k.fx) + ", " +
                                std::to_string(k.fy));
  cv::Mat height(depth.size(), CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  if (image.table_depth) {
    const double table = *image.table_depth;  // subtract in double, then round once, as the heights always were
    for (int v = 0; v < depth.rows; ++v) {
      const float* z = depth.ptr<float>(v);
      float* h = height.ptr<float>(v);
      for (int u = 0; u < depth.cols; ++u)
        if (z[u] > 0 && std::isfinite(z[u])) h[u] = static_cast<float>(table - z[u]);
    }
    return height;
  }
  // RANSAC on a 4-pixel grid of deprojected points, then a least-squares refit on the inliers.
  std::vector<Eigen::Vector3d> pts;
  for (int v = 0; v < depth.rows; v += 4)
    for (int u = 0; u < depth.cols; u += 4) {
      const float z = depth.at<float>(v, u);
      if (z > 0 && std::isfinite(z)) pts.emplace_back((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
    }
  if (pts.size() < 3) return height;
  std::mt19937_64 rng(0x9e3779b97f4a7c15ULL);  // fixed: the detectors using this are deterministic
  Eigen::Vector3d best_n(0, 0, 1);
  double best_d = 0;
  std::size_t best_count = 0;
  for (int it = 0; it < options.ransac_iterations; ++it) {
    const auto& a = pts[rng() % pts.size()];
    const auto& b = pts[rng() % pts.size()];
    const auto& c = pts[rng() % pts.size()];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-12) continue;
    n.normalize();
    const double d = -n.dot(a);
    std::size_t count = 0;
    for (const auto& p : pts) count += std::abs(n.dot(p) + d) < options.ransac_threshold;
    if (count > best_count) best_count = count, best_n = n, best_d = d;
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::vector<const Eigen::Vector3d*> inliers;
  for (const auto& p : pts)
    if (std::abs(best_n.dot(p) + best_d) < options.ransac_threshold) inliers.push_back(&p), centroid += p;
  Eigen::Vector3d n = best_n;
  if (inliers.size() >= 3) {
    centroid /= static_cast<double>(inliers.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto* p : inliers) cov += (*p - centroid) * (*p - centroid).transpose();
    n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
  } else {
    centroid = -best_d * best_n;
  }
  if (n.dot(centroid) > 0) n = -n;  // point towards the camera, so heights above the table are positive
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (!(z > 0 && std::isfinite(z))) continue;
      const Eigen::Vector3d p((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
      height.at<float>(v, u) = static_cast<float>(n.dot(p - centroid));
    }
  return height;
}

cv::Mat objectMask(const cv::Mat& height, double min_height) {
  if (height.type() != CV_32FC1)
    throw std::invalid_argument("objectMask: height must be CV_32FC1 metres, got OpenCV type " +
                                std::to_string(height.type()));
  cv::Mat objects = height > min_height;  // NaN compares false: missing depth is not object
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  cv::morphologyEx(objects, objects, cv::MORPH_OPEN, kernel);
  // (An explicit test: OpenCV's vectorised `height != height` does not flag NaN on large images.)
  cv::Mat closed, missing(height.size(), CV_8U);
  for (int v = 0; v < height.rows; ++v) {
    const float* h = height.ptr<float>(v);
    uchar* m = missing.ptr<uchar>(v);
    for (int u = 0; u < height.cols; ++u) m[u] = std::isnan(h[u]) ? 255 : 0;
  }
  cv::morphologyEx(objects, closed, cv::MORPH_CLOSE, kernel);
  objects |= closed & missing;
  return objects;
}

ObjectRegions::ObjectRegions(const cv::Mat& mask) {
  if (mask.type() != CV_8UC1)
    throw std::invalid_argument("ObjectRegions: mask must be CV_8UC1, got OpenCV type " + std::to_string(mask.type()));
  cv::Mat centroids;
  count_ = cv::connectedComponentsWithStats(mask, labels_, stats_, centroids, 8, CV_32S) - 1;
  shapes_.resize(size_t(count_ + 1));
}

int ObjectRegions::labelNear(int u, int v, int radius) const {
  const auto inside = [&](int x, int y) { return x >= 0 && y >= 0 && x < labels_.cols && y < labels_.rows; };
  if (inside(u, v) && labels_.at<int>(v, u) > 0) return labels_.at<int>(v, u);
  int best = 0;
  long best_d2 = std::numeric_limits<long>::max();
  for (int y = v - radius; y <= v + radius; ++y)
    for (int x = u - radius; x <= u + radius; ++x) {
      if (!inside(x, y) || labels_.at<int>(y, x) == 0) continue;
      const long d2 = long(x - u) * (x - u) + long(y - v) * (y - v);
      if (d2 < best_d2) best_d2 = d2, best = labels_.at<int>(y, x);
    }
  return best;
}

const ObjectRegions::Shape& ObjectRegions::shape(int label) const {
  Shape& s = shapes_[size_t(label)];
  if (s.known) return s;
  // Only the region's bounding box holds its pixels.
  const int x0 = stats_.at<int>(label, cv::CC_STAT_LEFT), y0 = stats_.at<int>(label, cv::CC_STAT_TOP);
  const int x1 = x0 + stats_.at<int>(label, cv::CC_STAT_WIDTH), y1 = y0 + stats_.at<int>(label, cv::CC_STAT_HEIGHT);
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      if (labels_.at<int>(y, x) == label)
        n += 1, sx += x, sy += y, sxx += double(x) * x, syy += double(y) * y, sxy += double(x) * y;
  s.cx = sx / n, s.cy = sy / n;
  Eigen::Matrix2d cov;
  cov << sxx / n - s.cx * s.cx, sxy / n - s.cx * s.cy, sxy / n - s.cx * s.cy, syy / n - s.cy * s.cy;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);  // eigenvalues ascending
  s.ax = eig.eigenvectors()(0, 1), s.ay = eig.eigenvectors()(1, 1);
  s.elongation = std::sqrt(std::max(eig.eigenvalues()(1), 0.0) / std::max(eig.eigenvalues()(0), 1e-9));
  s.reach = 1;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      if (labels_.at<int>(y, x) == label) s.reach = std::max(s.reach, std::abs((x - s.cx) * s.ax + (y - s.cy) * s.ay));
  s.known = true;
  return s;
}

GraspPlacement ObjectRegions::placement(double x, double y, int search_radius_px) const {
  GraspPlacement p;
  if (!(std::abs(x) < 1e6 && std::abs(y) < 1e6)) return p;  // NaN, or far outside any image
  const int label = labelNear(int(std::lround(x)), int(std::lround(y)), std::max(0, search_radius_px));
  if (label == 0) return p;
  const Shape& s = shape(label);
  p.on_object = true;
  p.elongation = s.elongation;
  p.end_offset = std::abs((x - s.cx) * s.ax + (y - s.cy) * s.ay) / s.reach;
  return p;
}

}  // namespace graspbench
