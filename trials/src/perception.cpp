#include "graspbench/trials/perception.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "graspbench/detector/metric.hpp"
#include "graspbench/sim/world_renderer.hpp"

namespace graspbench::trials {

RgbdImage toDetectorInput(const sim::Frame& frame, double table_top_z, double max_tilt_rad) {
  RgbdImage image;
  image.rgb = frame.rgb;
  image.depth = frame.depth;
  const sim::PinholeCamera& c = frame.camera;
  image.intrinsics = CameraIntrinsics{c.width, c.height, c.fx, c.fy, c.cx, c.cy};
  const Eigen::Vector3d axis = c.world_from_camera.linear().col(2);
  // Angle between the optical axis and straight down.
  const double tilt = std::acos(std::clamp(-axis.z() / axis.norm(), -1.0, 1.0));
  const double height = c.world_from_camera.translation().z() - table_top_z;
  if (tilt <= max_tilt_rad && height > 0) image.table_depth = height * std::cos(tilt);
  return image;
}

std::vector<int> presentObjectIds(const sim::TrialWorld& world) {
  std::vector<int> ids;
  for (int i = 0; i < world.objectCount(); ++i)
    if (!world.object(i).removed) ids.push_back(sim::mask_id::kFirstObject + i);
  return ids;
}

RgbdImage detectorInputFor(const Detector& detector, const sim::Frame& frame, const sim::TrialWorld& world,
                           double opening_margin, std::vector<GroundTruthGrasp>& truth) {
  RgbdImage image = toDetectorInput(frame, world.scene().table.topZ());
  truth.clear();
  if (!detector.usesGroundTruth()) return image;
  image.mask = frame.mask;
  image.object_ids = presentObjectIds(world);
  truth = groundTruthGrasps(world, frame.camera, opening_margin);
  image.ground_truth_grasps.emplace();
  for (const auto& t : truth) image.ground_truth_grasps->push_back(t.rect);
  return image;
}

RectToPoseOptions withGripper(RectToPoseOptions o, const sim::GripperModel& g) {
  o.max_opening = g.max_opening;
  o.pad_thickness = g.pad_thickness;
  o.pad_length = g.pad_length;
  o.pad_reach = g.pad_reach;
  o.min_height_above_table = std::round((g.pad_reach + o.pad_table_clearance) * 1e6) / 1e6;
  if (g.hand_length > 0 && g.hand_width > 0) {
    o.hand_standoff = g.hand_standoff;
    o.hand_length = g.hand_length;
    o.hand_width = g.hand_width;
  } else {
    o.check_hand_clearance = false;
  }
  return o;
}

JawGeometry jawGeometry(const sim::GripperModel& g) {
  return JawGeometry{g.max_opening, g.pad_length, g.pad_thickness};
}

std::optional<GraspRect> projectGrasp(const sim::GraspPose& g, const sim::PinholeCamera& camera, double opening_margin,
                                      double pad_length) {
  const double z = (camera.world_from_camera.inverse() * g.position).z();
  const Eigen::Vector3d closing = g.orientation().col(1);
  const auto centre = camera.project(g.position);
  const auto along = camera.project(g.position + 0.02 * closing);  // a 2 cm step gives the image direction
  if (!centre || !along || z <= 0) return std::nullopt;
  GraspRect r;
  r.x = centre->x();
  r.y = centre->y();
  r.angle = std::atan2(along->y() - centre->y(), along->x() - centre->x());
  r.width = std::max(0.005, g.opening - opening_margin) * camera.fx / z;
  r.height = pad_length * camera.fx / z;
  r.confidence = 1.0;
  return r;
}

std::vector<GroundTruthGrasp> groundTruthGrasps(const sim::TrialWorld& world, const sim::PinholeCamera& camera,
                                                double opening_margin) {
  std::vector<GroundTruthGrasp> out;
  for (int i = 0; i < world.objectCount(); ++i) {
    if (world.object(i).removed) continue;
    sim::GraspPose g;
    if (!sim::geometricGrasp(world, i, g)) continue;
    auto r = projectGrasp(g, camera, opening_margin, world.robot().gripper().pad_length);
    if (!r) continue;
    r->branch = "oracle";
    out.push_back({*r, g, i});
  }
  return out;
}

int nearestObject(const sim::TrialWorld& world, const Eigen::Vector3d& point) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < world.objectCount(); ++i) {
    if (world.object(i).removed) continue;
    const double d = (world.objectPose(i).translation() - point).norm();
    if (d < best_d) best_d = d, best = i;
  }
  return best;
}

int aimedObject(const sim::TrialWorld& world, const cv::Mat& mask, const GraspRect& rect,
                const Eigen::Vector3d& grasp_point) {
  if (mask.empty() || mask.type() != CV_16UC1) return nearestObject(world, grasp_point);
  std::vector<int> pixels(static_cast<size_t>(world.objectCount()), 0);
  for (const auto& [col, row] : rasterisePixels(rect)) {
    if (row < 0 || col < 0 || row >= mask.rows || col >= mask.cols) continue;
    const int i = int(mask.at<uint16_t>(row, col)) - int(sim::mask_id::kFirstObject);
    if (i >= 0 && i < world.objectCount() && !world.object(i).removed) ++pixels[size_t(i)];
  }
  const auto most = std::max_element(pixels.begin(), pixels.end());
  if (most == pixels.end() || *most == 0) return nearestObject(world, grasp_point);
  return static_cast<int>(most - pixels.begin());
}

std::string toString(PoseRejection r) {
  switch (r) {
    case PoseRejection::None:
      return "none";
    case PoseRejection::NoDepth:
      return "no valid depth at the rectangle's centre";
    case PoseRejection::OutsideImage:
      return "rectangle centre outside the image";
    case PoseRejection::OutsideWorkspace:
      return "grasp point outside the workspace";
    case PoseRejection::WiderThanStroke:
      return "rectangle wider than the gripper's stroke";
    case PoseRejection::PadsBlocked:
      return "a pad's footprint is blocked in the depth image at every opening";
    case PoseRejection::HandBlocked:
      return "a taller neighbour under the hand keeps the pads above the object";
  }
  return "unknown";
}

std::optional<double> robustDepth(const cv::Mat& depth, double u, double v, int radius) {
  if (depth.empty() || depth.type() != CV_32FC1 || !std::isfinite(u) || !std::isfinite(v)) return std::nullopt;
  const int cu = static_cast<int>(std::lround(u)), cv_ = static_cast<int>(std::lround(v));
  std::vector<float> values;
  values.reserve(static_cast<size_t>((2 * radius + 1) * (2 * radius + 1)));
  for (int y = std::max(0, cv_ - radius); y <= std::min(depth.rows - 1, cv_ + radius); ++y)
    for (int x = std::max(0, cu - radius); x <= std::min(depth.cols - 1, cu + radius); ++x) {
      const float z = depth.at<float>(y, x);
      if (std::isfinite(z) && z > 0) values.push_back(z);
    }
  if (values.empty()) return std::nullopt;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<long>(mid), values.end());
  double m = values[mid];
  if (values.size() % 2 == 0) {  // even count: mean of the two middle values
    const float lower = *std::max_element(values.begin(), values.begin() + static_cast<long>(mid));
    m = 0.5 * (m + lower);
  }
  return m;
}

namespace {

/// Valid pixels (depth > 0 and finite) in the (2r+1)² window around (u, v), clipped to the image, and the
/// nearest depth among them (+inf when none).
struct WindowCount {
  int valid = 0, total = 0;
  float nearest = std::numeric_limits<float>::infinity();
};
WindowCount countWindow(const cv::Mat& depth, int u, int v, int r) {
  WindowCount c;
  for (int y = std::max(0, v - r); y <= std::min(depth.rows - 1, v + r); ++y)
    for (int x = std::max(0, u - r); x <= std::min(depth.cols - 1, u + r); ++x) {
      ++c.total;
      const float z = depth.at<float>(y, x);
      if (std::isfinite(z) && z > 0) {
        ++c.valid;
        c.nearest = std::min(c.nearest, z);
      }
    }
  return c;
}

/// The surface depth the clearance checks read where world point `q` projects: the median of the valid
/// depths in the (2·window + 1)² window; where fewer than half of that window's pixels are valid (a hole),
/// the nearest valid depth within `hole_window` pixels; nothing when `q` falls outside the image or no pixel
/// there has valid depth.
std::optional<double> surfaceDepthAt(const sim::PinholeCamera& camera, const cv::Mat& depth, const Eigen::Vector3d& q,
                                     int window, int hole_window) {
  const auto px = camera.project(q);
  if (!px) return std::nullopt;
  const int u = static_cast<int>(std::lround(px->x())), v = static_cast<int>(std::lround(px->y()));
  if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) return std::nullopt;
  // The sensor drops the pixels on both sides of a depth edge: a hole is taken to be
  // as high as the highest surface next to it, so a pad or the hand is not sent onto an object's edge.
  const WindowCount here = countWindow(depth, u, v, window);
  if (2 * here.valid < here.total && hole_window > 0) {
    const WindowCount around = countWindow(depth, u, v, hole_window);
    if (around.valid == 0) return std::nullopt;
    return around.nearest;
  }
  return robustDepth(depth, u, v, window);
}

/// Whether both pads of `pose` can descend to it: every sampled point of each pad's footprint (a
/// thickness × length slab just outside the opening) sees, in `depth`, a surface no higher than the pad's
/// lower edge. A hole reads as the nearest surface beside it (surfaceDepthAt); a wide hole with no valid
/// pixel within hole_window counts as clear. With `side_clearance` > 0 a line of points that far inside each
/// pad's inner face is read too, so an object's edge within it blocks the pad; there a hole reads as clear,
/// since the pad's own samples already treat the sensor's dropout beside an edge as the edge.
bool padsClear(const sim::GraspPose& pose, const sim::PinholeCamera& camera, const cv::Mat& depth,
               const RectToPoseOptions& o, double side_clearance) {
  const Eigen::Matrix3d axes = pose.orientation();
  const Eigen::Vector3d jaw = axes.col(0), closing = axes.col(1), approach = axes.col(2);
  const Eigen::Isometry3d camera_from_world = camera.world_from_camera.inverse();
  // Offsets beyond the opening's edge: the clearance line (when asked for), then the pad's own slab.
  const double offsets[] = {-side_clearance, 0.15 * o.pad_thickness, 0.5 * o.pad_thickness, 0.85 * o.pad_thickness};
  for (int side : {-1, 1})
    for (size_t k = side_clearance > 0 ? 0 : 1; k < std::size(offsets); ++k)
      for (double j : {-0.5, -0.25, 0.0, 0.25, 0.5}) {
        const Eigen::Vector3d q =
            pose.position + side * (0.5 * pose.opening + offsets[k]) * closing + j * o.pad_length * jaw;
        const auto surface = surfaceDepthAt(camera, depth, q, o.footprint_window, k == 0 ? 0 : o.hole_window);
        if (!surface) continue;
        const double pad_edge = (camera_from_world * (q + o.pad_reach * approach)).z();
        if (*surface < pad_edge - o.clearance_tolerance) return false;
      }
  return true;
}

/// How far (m, along −approach) the TCP of `pose` must rise for the hand's underside to clear every surface
/// seen under its footprint in `depth`; 0 when it already does.
double handRaise(const sim::GraspPose& pose, const sim::PinholeCamera& camera, const cv::Mat& depth,
                 const RectToPoseOptions& o) {
  const Eigen::Matrix3d axes = pose.orientation();
  const Eigen::Vector3d jaw = axes.col(0), closing = axes.col(1), approach = axes.col(2);
  const Eigen::Isometry3d camera_from_world = camera.world_from_camera.inverse();
  double raise = 0;
  for (int a = -2; a <= 2; ++a)
    for (int b = -10; b <= 10; ++b) {
      const Eigen::Vector3d q = pose.position - o.hand_standoff * approach + (a / 4.0) * o.hand_length * jaw +
                                (b / 20.0) * o.hand_width * closing;
      const auto surface = surfaceDepthAt(camera, depth, q, o.footprint_window, o.hole_window);
      if (!surface) continue;
      const double underside = (camera_from_world * q).z();
      raise = std::max(raise, underside - *surface + o.hand_clearance);
    }
  return raise;
}

/// How far the pads of `pose` reach below the highest surface between them, m (negative: they stay above it):
/// sampled along the closing line between the pads' inner faces, at the jaw's centre and a quarter of its
/// length either side; -inf when no sample sees a surface.
double padOverlap(const sim::GraspPose& pose, const sim::PinholeCamera& camera, const cv::Mat& depth,
                  const RectToPoseOptions& o) {
  const Eigen::Matrix3d axes = pose.orientation();
  const Eigen::Vector3d jaw = axes.col(0), closing = axes.col(1), approach = axes.col(2);
  const Eigen::Isometry3d camera_from_world = camera.world_from_camera.inverse();
  double overlap = -std::numeric_limits<double>::infinity();
  constexpr int kSteps = 16;
  for (int k = -kSteps; k <= kSteps; ++k)
    for (double j : {-0.25, 0.0, 0.25}) {
      const Eigen::Vector3d tip =
          pose.position + o.pad_reach * approach + (0.5 * pose.opening * k / kSteps) * closing + j * o.pad_length * jaw;
      const auto surface = surfaceDepthAt(camera, depth, tip, o.footprint_window, o.hole_window);
      if (surface) overlap = std::max(overlap, (camera_from_world * tip).z() - *surface);
    }
  return overlap;
}

}  // namespace

std::optional<double> roundTopGraspDepth(const GraspRect& rect, const sim::PinholeCamera& camera, const cv::Mat& depth,
                                         double centre_depth, const RectToPoseOptions& o) {
  if (depth.empty() || depth.type() != CV_32FC1 || !(centre_depth > 0)) return std::nullopt;
  const double du = std::cos(rect.angle), dv = std::sin(rect.angle);
  const int reach = static_cast<int>(std::ceil(0.5 * o.max_opening * camera.fx / centre_depth));
  double edge_depth[2] = {centre_depth, centre_depth};
  int edge_step[2] = {0, 0};
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? -1.0 : 1.0;
    double previous = centre_depth;
    for (int k = 1; k <= reach; ++k) {
      const double u = rect.x + sign * k * du, v = rect.y + sign * k * dv;
      if (u < 0 || v < 0 || u > depth.cols - 1 || v > depth.rows - 1) break;
      const auto z = robustDepth(depth, u, v, 1);
      if (!z) continue;  // a hole: the next valid sample decides
      if (std::abs(*z - previous) > o.profile_edge_jump) break;
      previous = *z;
      if (*z > edge_depth[side]) edge_depth[side] = *z;
      edge_step[side] = k;
    }
  }
  if (edge_depth[0] - centre_depth < o.round_top_min_fall || edge_depth[1] - centre_depth < o.round_top_min_fall)
    return std::nullopt;
  const double width = (edge_step[0] + edge_step[1]) * centre_depth / camera.fx;
  return std::clamp(0.5 * width, o.grasp_depth, std::max(o.grasp_depth, o.max_grasp_depth));
}

RectPose rectToPose(const GraspRect& rect, const sim::PinholeCamera& camera, const cv::Mat& depth, double table_top_z,
                    const sim::Workspace& workspace, const RectToPoseOptions& o) {
  RectPose out;
  if (!(rect.x >= -0.5 && rect.x <= camera.width - 0.5 && rect.y >= -0.5 && rect.y <= camera.height - 0.5)) {
    out.rejection = PoseRejection::OutsideImage;
    return out;
  }
  const std::optional<double> z = robustDepth(depth, rect.x, rect.y, o.depth_window);
  if (!z) {
    out.rejection = PoseRejection::NoDepth;
    return out;
  }
  out.depth = *z;
  out.surface_point = camera.deproject(rect.x, rect.y, *z);
  double grasp_depth = o.grasp_depth;
  const std::optional<double> round = o.round_top_depth ? roundTopGraspDepth(rect, camera, depth, *z, o) : std::nullopt;
  if (round) grasp_depth = *round;
  // Beside a round top the holes are the sensor's dropout and shadow at its silhouette, which lies at its widest
  // part: lower than the last surface seen there, which the hole rule would put under the pads.
  RectToPoseOptions pad_o = o;
  if (round) pad_o.hole_window = 0;
  const Eigen::Matrix3d r = camera.world_from_camera.linear();
  sim::GraspPose pose;
  pose.approach = r.col(2).normalized();
  Eigen::Vector3d p = out.surface_point + grasp_depth * pose.approach;
  p.z() = std::max(p.z(), table_top_z + o.min_height_above_table);
  pose.position = p;
  const Eigen::Vector3d closing = r * Eigen::Vector3d(std::cos(rect.angle), std::sin(rect.angle), 0.0);
  pose.yaw = std::atan2(closing.y(), closing.x());
  const double width_m = std::abs(rect.width) * *z / camera.fx;
  pose.opening = std::clamp(width_m + o.opening_margin, 0.0, o.max_opening);
  if (o.reject_wider_than_stroke && width_m > o.max_opening) {
    out.rejection = PoseRejection::WiderThanStroke;
    return out;
  }
  if (!workspace.contains(pose.position)) {
    out.rejection = PoseRejection::OutsideWorkspace;
    return out;
  }
  if (o.check_hand_clearance) {
    const double raise = handRaise(pose, camera, depth, o);
    if (raise > 0) {
      const double before = padOverlap(pose, camera, depth, o);
      pose.position -= raise * pose.approach;
      if (before >= o.min_pad_overlap && padOverlap(pose, camera, depth, o) < o.min_pad_overlap) {
        out.rejection = PoseRejection::HandBlocked;
        return out;
      }
    }
  }
  if (o.check_pad_clearance) {
    // Wider first (the rectangle's width may understate the object's), then shallower: a rim or a handle
    // may leave room for the pads only near its top. At each depth the narrowest opening that leaves
    // pad_side_clearance beside both pads is taken; where none within the stroke does (a ring's wall, an object
    // nearly as wide as the stroke), the narrowest whose pads merely clear it, marked tight. The clearance thus
    // never moves a grasp to another depth nor rejects one: going shallower to find room let a ring slip.
    const auto widenUntilClear = [&](sim::GraspPose& p, double side_clearance) {
      bool ok = padsClear(p, camera, depth, pad_o, side_clearance);
      while (!ok && p.opening < o.max_opening - 1e-9) {
        p.opening = std::min(o.max_opening, p.opening + o.widen_step);
        ok = padsClear(p, camera, depth, pad_o, side_clearance);
      }
      return ok;
    };
    bool clear = false;
    const sim::GraspPose deepest = pose;
    for (double d = grasp_depth; !clear && d >= std::min(grasp_depth, o.min_grasp_depth) - 1e-9; d -= o.widen_step) {
      sim::GraspPose at_depth = deepest;
      at_depth.position = deepest.position - (grasp_depth - d) * at_depth.approach;
      pose = at_depth;
      clear = widenUntilClear(pose, o.pad_side_clearance);
      if (!clear && o.pad_side_clearance > 0) {
        pose = at_depth;
        clear = out.tight = widenUntilClear(pose, 0.0);
      }
    }
    if (!clear) {
      out.rejection = PoseRejection::PadsBlocked;
      return out;
    }
  }
  out.pose = pose;
  return out;
}

std::vector<bool> retryBlockedWithHolesClear(const std::vector<GraspRect>& rects, std::vector<RectPose>& poses,
                                             const sim::PinholeCamera& camera, const cv::Mat& depth, double table_top_z,
                                             const sim::Workspace& workspace, const RectToPoseOptions& o) {
  if (rects.size() != poses.size())
    throw std::invalid_argument("retryBlockedWithHolesClear: " + std::to_string(rects.size()) + " rectangles but " +
                                std::to_string(poses.size()) + " poses");
  std::vector<bool> retried(poses.size(), false);
  if (o.hole_window == 0) return retried;  // holes were read as clear already
  RectToPoseOptions holes_clear = o;
  holes_clear.hole_window = 0;
  for (size_t i = 0; i < poses.size(); ++i)
    if (poses[i].rejection == PoseRejection::PadsBlocked) {
      poses[i] = rectToPose(rects[i], camera, depth, table_top_z, workspace, holes_clear);
      retried[i] = true;
    }
  return retried;
}

}  // namespace graspbench::trials
