#include "graspbench/detector/baselines.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <set>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "graspbench/detector/exec_detector.hpp"
#include "graspbench/detector/params.hpp"
#include "graspbench/detector/table_objects.hpp"

namespace graspbench {
namespace {

constexpr double kPi = std::numbers::pi;

// Metres spanned by one pixel step along direction (c, s) at depth z (a fronto-parallel approximation).
double metresPerPixel(const CameraIntrinsics& k, double z, double c, double s) {
  return z * std::hypot(c / k.fx, s / k.fy);
}

bool inside(const cv::Mat& m, int u, int v) { return u >= 0 && v >= 0 && u < m.cols && v < m.rows; }

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

void checkImage(const RgbdImage& image, const std::string& who) {
  if (image.depth.empty()) throw std::invalid_argument(who + ": RgbdImage::depth is empty");
  if (image.depth.type() != CV_32FC1)
    throw std::invalid_argument(who + ": RgbdImage::depth must be CV_32FC1 metres, got OpenCV type " +
                                std::to_string(image.depth.type()));
  if (!(image.intrinsics.fx > 0) || !(image.intrinsics.fy > 0))
    throw std::invalid_argument(who + ": intrinsics fx, fy must be > 0, got " + std::to_string(image.intrinsics.fx) +
                                ", " + std::to_string(image.intrinsics.fy));
}

}  // namespace

// ---------------------------------------------------------------------------------------------- options

double AnalyticOptions::fingerClearance(const JawGeometry& jaws) {
  return std::round((jaws.pad_thickness + 0.004) * 1e6) / 1e6;
}

AnalyticOptions AnalyticOptions::fromParams(const std::map<std::string, std::string>& params, const JawGeometry& jaws) {
  AnalyticOptions o;
  o.max_opening = jaws.max_opening;
  o.finger_pad = jaws.pad_length;
  o.finger_clearance = fingerClearance(jaws);
  ParamReader r("analytic", params);
  r.number("min_height", o.min_height, 1e-4, 1.0);
  r.number("max_opening", o.max_opening, 1e-3, 1.0);
  r.number("margin", o.margin, 0.0, 0.5);
  r.number("finger_pad", o.finger_pad, 1e-3, 0.5);
  r.number("finger_clearance", o.finger_clearance, 0.0, 0.5);
  r.number("min_normal_alignment", o.min_normal_alignment, 0.0, 1.0);
  r.integer("angles", o.angles, 1, 360);
  r.integer("stride", o.stride, 1, 100);
  r.integer("min_region", o.min_region, 1, 1 << 24);
  r.integer("max_grasps", o.max_grasps, 1, 100000);
  r.number("nms_radius", o.nms_radius, 0.0, 1e4);
  r.number("w_clearance", o.w_clearance, 0.0, 1e3);
  r.number("w_alignment", o.w_alignment, 0.0, 1e3);
  r.number("w_centrality", o.w_centrality, 0.0, 1e3);
  r.number("w_flatness", o.w_flatness, 0.0, 1e3);
  r.integer("ransac_iterations", o.ransac_iterations, 1, 1000000);
  r.number("ransac_threshold", o.ransac_threshold, 1e-5, 1.0);
  r.finish();
  if (o.margin >= o.max_opening)
    throw std::invalid_argument("detector 'analytic': params.margin: expected < max_opening (" +
                                std::to_string(o.max_opening) + "), got " + std::to_string(o.margin));
  if (o.w_clearance + o.w_alignment + o.w_centrality + o.w_flatness <= 0)
    throw std::invalid_argument("detector 'analytic': params.w_*: expected weights with a positive sum, got all 0");
  return o;
}

OracleOptions OracleOptions::fromParams(const std::map<std::string, std::string>& params, const JawGeometry& jaws) {
  OracleOptions o;
  o.max_opening = jaws.max_opening;
  o.finger_pad = jaws.pad_length;
  ParamReader r("oracle", params);
  r.number("max_opening", o.max_opening, 1e-3, 1.0);
  r.number("margin", o.margin, 0.0, 0.5);
  r.number("finger_pad", o.finger_pad, 1e-3, 0.5);
  r.integer("min_region", o.min_region, 1, 1 << 24);
  r.finish();
  return o;
}

RandomOptions RandomOptions::fromParams(const std::map<std::string, std::string>& params, const JawGeometry& jaws) {
  RandomOptions o;
  o.max_opening = jaws.max_opening;
  o.finger_pad = jaws.pad_length;
  ParamReader r("random", params);
  r.integer("count", o.count, 1, 100000);
  r.number("min_opening", o.min_opening, 0.0, 1.0);
  r.number("max_opening", o.max_opening, 1e-4, 1.0);
  r.number("finger_pad", o.finger_pad, 1e-3, 0.5);
  r.boolean("above_table", o.above_table);
  r.finish();
  if (o.min_opening > o.max_opening)
    throw std::invalid_argument("detector 'random': params.min_opening: expected <= max_opening (" +
                                std::to_string(o.max_opening) + "), got " + std::to_string(o.min_opening));
  return o;
}

// --------------------------------------------------------------------------------------------- analytic

AnalyticDetector::AnalyticDetector(AnalyticOptions options) : options_(options) {}

cv::Mat AnalyticDetector::heightMap(const RgbdImage& image) const {
  return heightAboveSupport(image, {options_.ransac_iterations, options_.ransac_threshold}, "analytic");
}

namespace {

/// What the analytic detector reads off one image: heights above the support plane, depth, the heights'
/// gradients (for edge normals) and the camera.
struct AnalyticMaps {
  const cv::Mat& height;
  const cv::Mat& depth;
  cv::Mat gx, gy;
  const CameraIntrinsics& k;
};

/// Height gradients for edge normals (missing depth counts as table there).
void heightGradients(const cv::Mat& height, cv::Mat& gx, cv::Mat& gy) {
  cv::Mat h0 = height.clone();
  cv::patchNaNs(h0, 0.0);
  cv::Sobel(h0, gx, CV_32F, 1, 0, 3);
  cv::Sobel(h0, gy, CV_32F, 0, 1, 3);
}

/// One connected object region: its label in `labels`, centroid and bounding box (pixels), and the distance of
/// its farthest pixel from the centroid (at least 1).
struct LabelledRegion {
  const cv::Mat& labels;
  int label;
  double mx, my;
  int bx, by, bw, bh;
  double r_max = 1.0;

  /// Whether the pixel nearest (u, v) belongs to the region.
  bool contains(double u, double v) const {
    const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
    return inside(labels, iu, iv) && labels.at<int>(iv, iu) == label;
  }
};

LabelledRegion labelledRegion(const cv::Mat& labels, const cv::Mat& stats, const cv::Mat& centroids, int label) {
  LabelledRegion r{labels,
                   label,
                   centroids.at<double>(label, 0),
                   centroids.at<double>(label, 1),
                   stats.at<int>(label, cv::CC_STAT_LEFT),
                   stats.at<int>(label, cv::CC_STAT_TOP),
                   stats.at<int>(label, cv::CC_STAT_WIDTH),
                   stats.at<int>(label, cv::CC_STAT_HEIGHT)};
  for (int v = r.by; v < r.by + r.bh; ++v)
    for (int u = r.bx; u < r.bx + r.bw; ++u)
      if (labels.at<int>(v, u) == label) r.r_max = std::max(r.r_max, std::hypot(u - r.mx, v - r.my));
  return r;
}

/// Closing direction number `ai` of o.angles over [0, pi) at a centre `z` metres away: its unit step (c, s) in
/// pixels, the metres one step spans, the pad's length in pixels and the most steps a walk takes before the
/// stroke is exceeded.
struct ClosingLine {
  double theta, c, s, step_m, pad_px;
  int max_steps;
};

ClosingLine closingLine(const AnalyticOptions& o, const CameraIntrinsics& k, double z, int ai) {
  ClosingLine line;
  line.theta = kPi * ai / o.angles;
  line.c = std::cos(line.theta), line.s = std::sin(line.theta);
  line.step_m = metresPerPixel(k, z, line.c, line.s);
  line.pad_px = o.finger_pad / metresPerPixel(k, z, -line.s, line.c);
  line.max_steps = static_cast<int>(std::ceil(o.max_opening / line.step_m)) + 2;
  return line;
}

/// Walks from (u0, v0) along `dir` (+1 or -1) times the line's step to the region's last pixel; returns the steps,
/// or -1 when the walk leaves the image or exceeds the stroke (no visible edge within reach).
int walkToEdge(const LabelledRegion& region, const ClosingLine& line, double u0, double v0, double dir) {
  int n = 0;
  while (region.contains(u0 + dir * (n + 1) * line.c, v0 + dir * (n + 1) * line.s)) {
    if (++n > line.max_steps) return -1;
  }
  const double ue = u0 + dir * (n + 1) * line.c, ve = v0 + dir * (n + 1) * line.s;
  if (!inside(region.labels, static_cast<int>(std::lround(ue)), static_cast<int>(std::lround(ve)))) return -1;
  return n;
}

/// Offsets across the pad, in pad lengths, of the lines that probe the jaws' contacts and clearance.
constexpr double kAcrossPad[] = {-0.5, -0.25, 0.0, 0.25, 0.5};

/// Across the pad at grasp centre (gu, gv): where each jaw meets the edge, and how the edge is oriented there.
/// The mean of the normals' alignment with the closing line and the jaws' consistency along the edge; unset when
/// no probe line finds both edges or the normals are outside the friction cone (not antipodal).
std::optional<double> jawAlignment(const AnalyticOptions& o, const AnalyticMaps& maps, const LabelledRegion& region,
                                   const ClosingLine& line, double gu, double gv) {
  const double c = line.c, s = line.s, pad_px = line.pad_px;
  double align_sum = 0;
  int align_n = 0;
  double fmin = 1e9, fmax = -1e9, bmin = 1e9, bmax = -1e9;
  int lines = 0;
  for (double t : kAcrossPad) {
    const double su = gu - s * t * pad_px, sv = gv + c * t * pad_px;
    if (!region.contains(su, sv)) continue;
    const int f = walkToEdge(region, line, su, sv, +1), b = walkToEdge(region, line, su, sv, -1);
    if (f < 0 || b < 0) continue;
    ++lines;
    fmin = std::min(fmin, double(f)), fmax = std::max(fmax, double(f));
    bmin = std::min(bmin, double(b)), bmax = std::max(bmax, double(b));
    for (int side = -1; side <= 1; side += 2) {
      const int n = side > 0 ? f : b;
      const int eu = static_cast<int>(std::lround(su + side * (n + 0.5) * c));
      const int ev = static_cast<int>(std::lround(sv + side * (n + 0.5) * s));
      if (!inside(maps.gx, eu, ev)) continue;
      const double ex = maps.gx.at<float>(ev, eu), ey = maps.gy.at<float>(ev, eu);
      const double g = std::hypot(ex, ey);
      if (g > 1e-9) align_sum += std::abs(ex * c + ey * s) / g, ++align_n;
    }
  }
  if (lines == 0) return std::nullopt;
  const double normal_align = align_n ? align_sum / align_n : 0.0;
  if (normal_align < o.min_normal_alignment) return std::nullopt;  // outside the friction cone: not antipodal
  const double spread = std::max(fmax - fmin, bmax - bmin);        // jaw not parallel to the edge
  const double consistency = clamp01(1.0 - spread / std::max(1.0, 0.5 * pad_px));
  return 0.5 * normal_align + 0.5 * consistency;
}

/// Clearance: the share of free (below min_height) pixels in a finger-sized box beyond each boundary, the
/// boundaries extent_px apart about (gu, gv). Unknown space and pixels off the image count as occupied.
double jawClearance(const AnalyticOptions& o, const cv::Mat& height, const ClosingLine& line, double gu, double gv,
                    double extent_px) {
  const double c = line.c, s = line.s, pad_px = line.pad_px;
  const double clear_px = std::max(1.0, o.finger_clearance / line.step_m);
  int free_n = 0, total_n = 0;
  for (int side = -1; side <= 1; side += 2) {
    const double edge = 0.5 * extent_px;  // boundary distance from the grasp centre, both sides
    for (double a = 1.0; a <= clear_px + 0.5; a += 1.0)
      for (double t : kAcrossPad) {
        const double pu = gu + side * (edge + a) * c - s * t * pad_px;
        const double pv = gv + side * (edge + a) * s + c * t * pad_px;
        const int iu = static_cast<int>(std::lround(pu)), iv = static_cast<int>(std::lround(pv));
        ++total_n;
        if (!inside(height, iu, iv)) continue;  // off the image: no room to verify
        const float h = height.at<float>(iv, iu);
        if (std::isnan(h))
          free_n += 0;  // unknown space counts as occupied
        else if (h < o.min_height)
          ++free_n;
      }
  }
  return total_n ? double(free_n) / total_n : 0.0;
}

/// Flatness of the top along the closing line through (u, v), from `bwd` steps back to `fwd` forward: 1 − 2·sd /
/// mean of the heights there, in [0, 1]; 0 where no height is known.
double topFlatness(const cv::Mat& height, const ClosingLine& line, int u, int v, int fwd, int bwd) {
  const double c = line.c, s = line.s;
  double hs = 0, hss = 0;
  int hn = 0;
  for (int n = -bwd; n <= fwd; ++n) {
    const int iu = static_cast<int>(std::lround(u + n * c)), iv = static_cast<int>(std::lround(v + n * s));
    const float h = height.at<float>(iv, iu);
    if (std::isfinite(h)) hs += h, hss += double(h) * h, ++hn;
  }
  const double mean = hn ? hs / hn : 0.0;
  const double sd = hn ? std::sqrt(std::max(0.0, hss / hn - mean * mean)) : 0.0;
  return mean > 0 ? clamp01(1.0 - 2.0 * sd / mean) : 0.0;
}

/// The grasp closing along `line` through region pixel (u, v) (depth z_here), scored; unset when either end finds
/// no edge within the stroke, the object with the margin is wider than the stroke, or the jaws are not antipodal.
std::optional<GraspRect> closingGrasp(const AnalyticOptions& o, const AnalyticMaps& maps, const LabelledRegion& region,
                                      const ClosingLine& line, int u, int v, double z_here) {
  const double c = line.c, s = line.s;
  const int fwd = walkToEdge(region, line, u, v, +1), bwd = walkToEdge(region, line, u, v, -1);
  if (fwd < 0 || bwd < 0) return std::nullopt;
  const double extent_px = fwd + bwd + 1.0;  // boundaries half a step beyond the last pixels
  const double extent_m = extent_px * line.step_m;
  if (extent_m + o.margin > o.max_opening) return std::nullopt;

  // Grasp centre: the midpoint of the two boundaries.
  const double gu = u + 0.5 * (fwd - bwd) * c, gv = v + 0.5 * (fwd - bwd) * s;
  const std::optional<double> alignment = jawAlignment(o, maps, region, line, gu, gv);
  if (!alignment) return std::nullopt;
  const double clearance = jawClearance(o, maps.height, line, gu, gv, extent_px);
  const double flatness = topFlatness(maps.height, line, u, v, fwd, bwd);
  const double centrality = clamp01(1.0 - std::hypot(gu - region.mx, gv - region.my) / region.r_max);

  const cv::Mat& depth = maps.depth;
  const double wsum = o.w_clearance + o.w_alignment + o.w_centrality + o.w_flatness;
  GraspRect g;
  g.x = gu;
  g.y = gv;
  const int cu = std::clamp(static_cast<int>(std::lround(gu)), 0, depth.cols - 1);
  const int cv_ = std::clamp(static_cast<int>(std::lround(gv)), 0, depth.rows - 1);
  const double zc = depth.at<float>(cv_, cu) > 0 ? double(depth.at<float>(cv_, cu)) : z_here;
  g.width = (extent_m + o.margin) / metresPerPixel(maps.k, zc, c, s);
  g.height = o.finger_pad / metresPerPixel(maps.k, zc, -s, c);
  g.angle = line.theta;
  g.confidence = clamp01(
      (o.w_clearance * clearance + o.w_alignment * *alignment + o.w_centrality * centrality + o.w_flatness * flatness) /
      wsum);
  g.branch = "analytic";
  return g;
}

/// Every candidate of a region: each stride-th pixel of it, closing in each of o.angles directions.
void addRegionCandidates(const AnalyticOptions& o, const AnalyticMaps& maps, const LabelledRegion& region,
                         std::vector<GraspRect>& candidates) {
  for (int v = region.by; v < region.by + region.bh; ++v)
    for (int u = region.bx; u < region.bx + region.bw; ++u) {
      if (u % o.stride != 0 || v % o.stride != 0 || region.labels.at<int>(v, u) != region.label) continue;
      const double z_here = maps.depth.at<float>(v, u);
      for (int ai = 0; ai < o.angles; ++ai)
        if (const auto g = closingGrasp(o, maps, region, closingLine(o, maps.k, z_here, ai), u, v, z_here))
          candidates.push_back(*g);
    }
}

/// Non-maximum suppression of candidates sorted best first, keeping at most max_grasps. Candidates of the same
/// direction scoring within 0.02 of a kept grasp are pixel-level variants of it; their confidence-weighted mean
/// centre is steadier than the single best.
std::vector<GraspRect> suppressNonMaxima(const std::vector<GraspRect>& candidates, const AnalyticOptions& o) {
  struct Cluster {
    double sx = 0, sy = 0, sw = 0, sc = 0, ss = 0, wsum = 0;
  };
  std::vector<GraspRect> kept;
  std::vector<Cluster> clusters;
  for (const auto& g : candidates) {
    std::size_t owner = kept.size();
    for (std::size_t i = 0; i < kept.size(); ++i)
      if (std::hypot(g.x - kept[i].x, g.y - kept[i].y) < o.nms_radius &&
          angleDifference(g.angle, kept[i].angle) < kPi / 12) {
        owner = i;
        break;
      }
    if (owner == kept.size()) {
      if (static_cast<int>(kept.size()) >= o.max_grasps) continue;
      kept.push_back(g);
      clusters.emplace_back();
    }
    if (g.confidence >= kept[owner].confidence - 0.02) {
      auto& c = clusters[owner];
      const double w = g.confidence;
      c.sx += w * g.x, c.sy += w * g.y, c.sw += w * g.width, c.wsum += w;
      c.sc += w * std::cos(2 * g.angle), c.ss += w * std::sin(2 * g.angle);  // doubled: angles are modulo pi
    }
  }
  for (std::size_t i = 0; i < kept.size(); ++i)
    if (clusters[i].wsum > 0) {
      kept[i].x = clusters[i].sx / clusters[i].wsum;
      kept[i].y = clusters[i].sy / clusters[i].wsum;
      kept[i].width = clusters[i].sw / clusters[i].wsum;
      kept[i].angle = normalizeAngle(0.5 * std::atan2(clusters[i].ss, clusters[i].sc));
    }
  return kept;
}

}  // namespace

std::vector<GraspRect> AnalyticDetector::detect(const RgbdImage& image) {
  const AnalyticOptions& o = options_;
  const cv::Mat height = heightMap(image);
  const cv::Mat objects = objectMask(height, o.min_height);
  cv::Mat labels, stats, centroids;
  const int n_labels = cv::connectedComponentsWithStats(objects, labels, stats, centroids, 8, CV_32S);
  AnalyticMaps maps{height, image.depth, {}, {}, image.intrinsics};
  heightGradients(height, maps.gx, maps.gy);

  std::vector<GraspRect> candidates;
  for (int label = 1; label < n_labels; ++label) {
    if (stats.at<int>(label, cv::CC_STAT_AREA) < o.min_region) continue;
    addRegionCandidates(o, maps, labelledRegion(labels, stats, centroids, label), candidates);
  }
  sortByConfidence(candidates);
  return suppressNonMaxima(candidates, o);
}

// ----------------------------------------------------------------------------------------------- oracle

OracleDetector::OracleDetector(OracleOptions options) : options_(options) {}

std::vector<GraspRect> OracleDetector::detect(const RgbdImage& image) {
  checkImage(image, "oracle");
  // Geometry ground truth, when the source has it, beats anything read off the mask (an L-shape's or a
  // mug's mask rectangle is not a grasp).
  if (image.ground_truth_grasps) {
    std::vector<GraspRect> out = *image.ground_truth_grasps;
    for (auto& r : out) r.branch = "oracle";
    sortByConfidence(out);
    return out;
  }
  if (image.mask.empty())
    throw std::invalid_argument("oracle: RgbdImage::mask is empty; the oracle needs ground truth");
  if (image.mask.type() != CV_16UC1)
    throw std::invalid_argument("oracle: RgbdImage::mask must be CV_16UC1, got OpenCV type " +
                                std::to_string(image.mask.type()));
  if (image.mask.size() != image.depth.size()) throw std::invalid_argument("oracle: mask and depth sizes differ");
  std::vector<int> ids = image.object_ids;
  if (ids.empty()) {  // every non-zero id is an object
    std::set<int> seen;
    for (int v = 0; v < image.mask.rows; ++v)
      for (int u = 0; u < image.mask.cols; ++u)
        if (const int id = image.mask.at<uint16_t>(v, u)) seen.insert(id);
    ids.assign(seen.begin(), seen.end());
  }
  const auto& k = image.intrinsics;
  std::vector<GraspRect> out;
  for (const int id : ids) {
    cv::Mat blob = image.mask == id;
    std::vector<cv::Point> pts;
    cv::findNonZero(blob, pts);
    if (static_cast<int>(pts.size()) < options_.min_region) continue;
    std::vector<float> zs;
    for (const auto& p : pts)
      if (const float z = image.depth.at<float>(p); z > 0 && std::isfinite(z)) zs.push_back(z);
    if (zs.empty()) continue;  // no depth on the object: no metric size
    std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
    const double z = zs[zs.size() / 2];
    const cv::Moments m = cv::moments(blob, true);
    const cv::RotatedRect box = cv::minAreaRect(pts);
    cv::Point2f v[4];
    box.points(v);
    const cv::Point2f e1 = v[1] - v[0], e2 = v[2] - v[1];
    const cv::Point2f narrow = std::hypot(e1.x, e1.y) <= std::hypot(e2.x, e2.y) ? e1 : e2;
    const double len = std::hypot(narrow.x, narrow.y);
    const double theta = len > 0 ? std::atan2(narrow.y, narrow.x) : 0.0;
    const double c = std::cos(theta), s = std::sin(theta);
    const double step_m = metresPerPixel(k, z, c, s);
    const double extent_m = (len + 1.0) * step_m;  // +1: the rectangle runs through pixel centres
    const double width_m = extent_m + options_.margin;
    GraspRect g;
    g.x = m.m10 / m.m00;
    g.y = m.m01 / m.m00;
    g.width = width_m / step_m;
    g.height = options_.finger_pad / metresPerPixel(k, z, -s, c);
    g.angle = normalizeAngle(theta);
    // Fits: 0.5..1 growing with the slack left in the stroke; too wide: below 0.5, shrinking with the excess.
    g.confidence = width_m <= options_.max_opening ? 0.5 + 0.5 * (1.0 - width_m / options_.max_opening)
                                                   : 0.5 * options_.max_opening / width_m;
    g.branch = "oracle";
    out.push_back(g);
  }
  sortByConfidence(out);
  return out;
}

// ----------------------------------------------------------------------------------------------- random

RandomDetector::RandomDetector(RandomOptions options, unsigned long long seed) : options_(options), rng_(seed) {}

double RandomDetector::uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

std::vector<GraspRect> RandomDetector::detect(const RgbdImage& image) {
  checkImage(image, "random");
  const cv::Mat& depth = image.depth;
  std::vector<cv::Point> candidates;
  std::vector<float> valid;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (!(z > 0 && std::isfinite(z))) continue;
      valid.push_back(z);
      if (options_.above_table && image.table_depth && z < *image.table_depth - 0.005) candidates.emplace_back(u, v);
    }
  double fallback_z = 1.0;  // used where the centre has no depth: the image's median depth, else 1 m
  if (!valid.empty()) {
    std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
    fallback_z = valid[valid.size() / 2];
  }
  const auto& k = image.intrinsics;
  std::vector<GraspRect> out;
  for (int i = 0; i < options_.count; ++i) {
    GraspRect g;
    if (!candidates.empty()) {
      const auto& p =
          candidates[std::min(candidates.size() - 1, static_cast<std::size_t>(uniform() * candidates.size()))];
      g.x = p.x;
      g.y = p.y;
    } else {
      g.x = uniform() * (depth.cols - 1);
      g.y = uniform() * (depth.rows - 1);
    }
    g.angle = uniform() * kPi;
    const double opening = options_.min_opening + uniform() * (options_.max_opening - options_.min_opening);
    const float zc = depth.at<float>(static_cast<int>(std::lround(g.y)), static_cast<int>(std::lround(g.x)));
    const double z = zc > 0 && std::isfinite(zc) ? double(zc) : fallback_z;
    const double c = std::cos(g.angle), s = std::sin(g.angle);
    g.width = opening / metresPerPixel(k, z, c, s);
    g.height = options_.finger_pad / metresPerPixel(k, z, -s, c);
    g.confidence = uniform();
    g.branch = "random";
    out.push_back(g);
  }
  sortByConfidence(out);
  return out;
}

// ----------------------------------------------------------------------------------------- registration

void registerBuiltinDetectors() {
  static std::once_flag once;
  std::call_once(once, [] {
    auto& registry = DetectorRegistry::instance();
    registry.add("analytic", "antipodal depth-edge pairs above the support plane (no learning)",
                 [](const DetectorConfig& config) {
                   return std::make_unique<AnalyticDetector>(
                       AnalyticOptions::fromParams(config.params, config.jaws.value_or(kArm7Jaws)));
                 });
    registry.add("oracle", "ground-truth masks: centroid grasp across the narrow side (upper bound for perception)",
                 [](const DetectorConfig& config) {
                   return std::make_unique<OracleDetector>(
                       OracleOptions::fromParams(config.params, config.jaws.value_or(kArm7Jaws)));
                 });
    registry.add("random", "uniformly random rectangles (lower bound)", [](const DetectorConfig& config) {
      return std::make_unique<RandomDetector>(RandomOptions::fromParams(config.params, config.jaws.value_or(kArm7Jaws)),
                                              config.seed);
    });
    registry.add("exec", "an external program spoken to in JSON lines (params.command; docs/bring-your-own.md)",
                 [](const DetectorConfig& config) { return makeExecDetector(execDetectorOptions(config)); });
  });
}

}  // namespace graspbench
