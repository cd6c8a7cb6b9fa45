#include "graspbench/sim/grasp_planner.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace graspbench::sim {

Eigen::Matrix3d GraspPose::orientation() const {
  const Eigen::Vector3d z = approach.normalized();
  Eigen::Vector3d y(std::cos(yaw), std::sin(yaw), 0);
  y = (y - y.dot(z) * z);
  if (y.norm() < 1e-6) y = z.unitOrthogonal();  // approach along the yaw direction: any perpendicular will do
  y.normalize();
  Eigen::Matrix3d r;
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

Eigen::Isometry3d GraspPose::tcpPose() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = orientation();
  t.translation() = position;
  return t;
}

namespace {

/// A solid stretch of a line through the object: from `lo` to `hi` along the line, with |cos| between the
/// boundary normal and the line at each end (1 = the surface faces the jaw squarely).
struct Chord {
  double lo, hi, cos_lo, cos_hi;
};

/// Cross-section of the object's convex collision pieces at height z: one convex polygon per piece that the
/// plane cuts (the section of a convex polytope is the hull of where its point pairs straddle the plane).
std::vector<std::vector<Eigen::Vector2d>> sectionPolygons(const std::vector<std::vector<Eigen::Vector3d>>& pieces,
                                                          double z) {
  std::vector<std::vector<Eigen::Vector2d>> polygons;
  for (const auto& piece : pieces) {
    std::vector<cv::Point2d> cut;
    for (size_t i = 0; i < piece.size(); ++i)
      for (size_t j = i + 1; j < piece.size(); ++j) {
        const double a = piece[i].z() - z, b = piece[j].z() - z;
        if (a * b >= 0) continue;
        const Eigen::Vector3d p = piece[i] + (a / (a - b)) * (piece[j] - piece[i]);
        cut.emplace_back(p.x(), p.y());
      }
    if (cut.size() < 3) continue;
    std::vector<cv::Point2f> cutf(cut.begin(), cut.end()), hull;
    cv::convexHull(cutf, hull, false, true);  // counter-clockwise
    if (hull.size() < 3) continue;
    std::vector<Eigen::Vector2d> polygon;
    for (const auto& p : hull) polygon.emplace_back(p.x, p.y);
    polygons.push_back(std::move(polygon));
  }
  return polygons;
}

/// Pieces closer than this along a line count as touching: authored parts share faces, and Bullet's hull
/// computer moves vertices by a few micrometres, which would otherwise split one solid wall into slivers.
constexpr double kChordJoinGap = 2e-4;

/// Solid chords of the line origin + t·d through the union of convex polygons, sorted, touching ones merged.
std::vector<Chord> lineChords(const std::vector<std::vector<Eigen::Vector2d>>& polygons, const Eigen::Vector2d& origin,
                              const Eigen::Vector2d& d) {
  std::vector<Chord> chords;
  for (const auto& poly : polygons) {
    // Cyrus-Beck clipping against each edge's half-plane.
    double lo = -1e9, hi = 1e9, cos_lo = 0, cos_hi = 0;
    double area = 0;
    for (size_t k = 0; k < poly.size(); ++k)
      area += poly[k].x() * poly[(k + 1) % poly.size()].y() - poly[(k + 1) % poly.size()].x() * poly[k].y();
    const double orient = area >= 0 ? 1.0 : -1.0;
    bool empty = false;
    for (size_t k = 0; k < poly.size() && !empty; ++k) {
      const Eigen::Vector2d e = poly[(k + 1) % poly.size()] - poly[k];
      if (e.norm() < 1e-12) continue;
      const Eigen::Vector2d outward = orient * Eigen::Vector2d(e.y(), -e.x()).normalized();
      const double num = outward.dot(poly[k] - origin), den = outward.dot(d);
      if (std::abs(den) < 1e-12) {
        if (num < 0) empty = true;
        continue;
      }
      const double t = num / den;
      if (den > 0 && t < hi) {
        hi = t;
        cos_hi = std::abs(den);
      } else if (den < 0 && t > lo) {
        lo = t;
        cos_lo = std::abs(den);
      }
    }
    if (!empty && lo < hi) chords.push_back({lo, hi, cos_lo, cos_hi});
  }
  std::sort(chords.begin(), chords.end(), [](const Chord& a, const Chord& b) { return a.lo < b.lo; });
  std::vector<Chord> merged;
  for (const Chord& c : chords) {
    if (!merged.empty() && c.lo <= merged.back().hi + kChordJoinGap) {
      if (c.hi > merged.back().hi) {
        merged.back().hi = c.hi;
        merged.back().cos_hi = c.cos_hi;
      }
    } else {
      merged.push_back(c);
    }
  }
  return merged;
}

}  // namespace

std::vector<GraspPose> geometricGraspCandidates(const TrialWorld& world, int target, const GraspCandidateOptions& o) {
  if (target < 0 || target >= world.objectCount())
    throw std::out_of_range("geometricGraspCandidates: object " + std::to_string(target) + " not in [0, " +
                            std::to_string(world.objectCount()) + ")");
  auto positive = [](const char* key, double v) {
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("GraspCandidateOptions.") + key + ": expected > 0, got " +
                                  std::to_string(v));
  };
  positive("angle_step_deg", o.angle_step_deg);
  positive("offset_step", o.offset_step);
  positive("height_step", o.height_step);
  if (!(o.margin >= 0) || !std::isfinite(o.margin))
    throw std::invalid_argument("GraspCandidateOptions.margin: expected >= 0, got " + std::to_string(o.margin));
  if (!(o.friction_cone_deg > 0 && o.friction_cone_deg < 90))
    throw std::invalid_argument("GraspCandidateOptions.friction_cone_deg: expected in (0, 90), got " +
                                std::to_string(o.friction_cone_deg));
  if (o.max_candidates && *o.max_candidates == 0) return {};

  const ObjectAsset& asset = world.objectAsset(target);
  const Eigen::Isometry3d pose = world.objectPose(target);
  // The grasp is planned on the collision geometry: it is what the fingers will actually meet.
  std::vector<std::vector<Eigen::Vector3d>> pieces;
  double top = -1e9;
  for (const auto& piece : asset.collision_pieces) {
    std::vector<Eigen::Vector3d> world_piece;
    for (const auto& v : piece) {
      world_piece.push_back(pose * v);
      top = std::max(top, world_piece.back().z());
    }
    pieces.push_back(std::move(world_piece));
  }
  // The other objects still in the world, for the neighbour clearance below.
  std::vector<std::vector<Eigen::Vector3d>> others;
  double others_top = -1e9;
  if (o.require_pad_clearance && o.clear_neighbours)
    for (int i = 0; i < world.objectCount(); ++i) {
      if (i == target || world.object(i).removed) continue;
      const Eigen::Isometry3d other_pose = world.objectPose(i);
      for (const auto& piece : world.objectAsset(i).collision_pieces) {
        std::vector<Eigen::Vector3d> world_piece;
        for (const auto& v : piece) {
          world_piece.push_back(other_pose * v);
          others_top = std::max(others_top, world_piece.back().z());
        }
        others.push_back(std::move(world_piece));
      }
    }
  const Eigen::Vector2d com = pose.translation().head<2>();
  const double table_top = world.scene().table.topZ();
  // The gripper as read from the URDF (Scene::gripper, as the robot holds it).
  const GripperModel& gripper = world.robot().gripper();
  const double stroke = gripper.max_opening;
  const double pad_thickness = gripper.pad_thickness;
  const double pad_reach = gripper.pad_reach;  // the pads' lower edge below the TCP
  // The pad-clearance lines run 1 mm inside the pad's side edges.
  const double pad_half_width = std::round((0.5 * gripper.pad_length - 0.001) * 1e6) / 1e6;
  const double cos_cone = std::cos(o.friction_cone_deg * M_PI / 180.0);
  // Heights the hand can use: the pads' lower edge (with table_clearance to spare) clear of the table, and the
  // TCP at most max_depth_below_top under the object's top, less where the hand's underside (5 mm to spare)
  // would meet it first. High grasps first.
  const double max_depth = gripper.hand_length > 0 ? std::min(o.max_depth_below_top, gripper.hand_standoff - 0.005)
                                                   : o.max_depth_below_top;  // a hand without collision shapes
  const double z_low = std::max(table_top + std::round((pad_reach + o.table_clearance) * 1e6) / 1e6, top - max_depth);
  const double z_high = std::max(z_low, top - o.min_depth_below_top);
  std::vector<double> heights;
  for (double z = z_high; z >= z_low - 1e-9; z -= o.height_step) heights.push_back(z);

  struct Candidate {
    double score, z, angle, opening;
    Eigen::Vector2d centre, d, n;
  };
  std::vector<Candidate> candidates;
  // Horizontal sections of a set of pieces, computed once per height (0.1 mm keys).
  using Sections = std::map<long, std::vector<std::vector<Eigen::Vector2d>>>;
  auto sectionOf = [](Sections& cache, const std::vector<std::vector<Eigen::Vector3d>>& of,
                      double z) -> const std::vector<std::vector<Eigen::Vector2d>>& {
    const long key = std::lround(z * 1e4);
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, sectionPolygons(of, key * 1e-4)).first;
    return it->second;
  };
  Sections sections, other_sections;
  auto sectionAt = [&](double z) -> const std::vector<std::vector<Eigen::Vector2d>>& {
    return sectionOf(sections, pieces, z);
  };
  for (double z : heights) {
    const auto& section = sectionAt(z);
    if (section.empty()) continue;
    // Angles as k·step (not accumulated): with a whole-degree step they are exactly the integers of degrees.
    for (int k = 0; k * o.angle_step_deg < 180.0; ++k) {
      const double a = (k * o.angle_step_deg) * M_PI / 180.0;
      const Eigen::Vector2d d(std::cos(a), std::sin(a)), n(-std::sin(a), std::cos(a));
      for (double s = -0.15; s <= 0.15; s += o.offset_step) {
        const Eigen::Vector2d origin = com + s * n;
        const std::vector<Chord> chords = lineChords(section, origin, d);
        // The jaws close on the outer ends of a run of chords: one solid stretch, or several with gaps
        // between (across a bowl's or a mug's cavity, through a torus's hole, over an L's inner corner).
        for (size_t first = 0; first < chords.size(); ++first)
          for (size_t last = first; last < chords.size(); ++last) {
            const Chord c{chords[first].lo, chords[last].hi, chords[first].cos_lo, chords[last].cos_hi};
            const double width = c.hi - c.lo;
            if (width + o.min_margin > stroke) break;
            if (width < 0.005) continue;
            // Antipodal: both contact normals within the friction cone's half-angle of the closing line.
            if (c.cos_lo < cos_cone || c.cos_hi < cos_cone) continue;
            const Eigen::Vector2d centre = origin + 0.5 * (c.lo + c.hi) * d;
            // Near the centre of mass (less torque on the grip), high on the object, and not too thin.
            const double score = (centre - com).norm() + 0.3 * (z_high - z) + 0.5 * std::max(0.0, 0.025 - width);
            candidates.push_back({score, z, a, std::min(stroke, width + o.margin), centre, d, n});
          }
      }
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& x, const Candidate& y) { return x.score < y.score; });

  // The pads sweep down from above: no solid between the pads' lower edge and the object's top may lie
  // under a pad (between its inner and outer face) anywhere across the pad's width. Checked in score order
  // and only until max_candidates are found: that check costs more than the enumeration.
  auto padSlabsClear = [&](Sections& cache, const std::vector<std::vector<Eigen::Vector3d>>& of, const Candidate& c,
                           double z_end) {
    const double inner = 0.5 * c.opening - 0.0005, outer = 0.5 * c.opening + pad_thickness + 0.002;
    for (double z = c.z - pad_reach; z < z_end; z += 0.004)
      for (double s : {-pad_half_width, 0.0, pad_half_width})
        for (const Chord& ch : lineChords(sectionOf(cache, of, z), c.centre + s * c.n, c.d))
          // A chord overlapping either pad's slab [inner, outer] (on both sides of the centre) blocks it.
          if ((ch.hi > inner && ch.lo < outer) || (ch.lo < -inner && ch.hi > -outer)) return false;
    return true;
  };
  auto padsClear = [&](const Candidate& c) { return padSlabsClear(sections, pieces, c, top); };
  // Neighbours: nothing of theirs under a pad's slab between the pads' lower edge and the hand's underside,
  // nor under the hand's footprint from there up to the tallest of them (the hand comes down from above it).
  const double hand_half_width = 0.5 * std::max(gripper.hand_width, 0.0),
               hand_half_length = 0.5 * std::max(gripper.hand_length, 0.0);
  auto neighboursClear = [&](const Candidate& c) {
    if (others.empty()) return true;
    const double hand_bottom = c.z + gripper.hand_standoff;
    if (!padSlabsClear(other_sections, others, c, std::min(hand_bottom, others_top))) return false;
    if (hand_half_width <= 0 || hand_half_length <= 0) return true;  // a hand without collision shapes
    for (double z = hand_bottom; z < others_top; z += 0.004)
      for (double s = -hand_half_length; s <= hand_half_length + 1e-9; s += std::max(0.004, hand_half_length / 4))
        for (const Chord& ch : lineChords(sectionOf(other_sections, others, z), c.centre + s * c.n, c.d))
          if (ch.hi > -hand_half_width && ch.lo < hand_half_width) return false;
    return true;
  };
  std::vector<GraspPose> out;
  for (const Candidate& c : candidates) {
    if (o.require_pad_clearance && !padsClear(c)) continue;
    if (o.require_pad_clearance && o.clear_neighbours && !neighboursClear(c)) continue;
    GraspPose g;
    g.position = Eigen::Vector3d(c.centre.x(), c.centre.y(), c.z);
    g.approach = Eigen::Vector3d(0, 0, -1);
    g.yaw = c.angle;
    g.opening = c.opening;
    out.push_back(g);
    if (o.max_candidates && out.size() >= *o.max_candidates) break;
  }
  return out;
}

bool geometricGrasp(const TrialWorld& world, int target, GraspPose& out, double margin) {
  GraspCandidateOptions o;
  o.margin = margin;
  o.max_candidates = 1;
  const std::vector<GraspPose> first = geometricGraspCandidates(world, target, o);
  if (first.empty()) return false;
  out = first.front();
  return true;
}

}  // namespace graspbench::sim
