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

/// Collision pieces (convex vertex sets) in world coordinates, m.
using Pieces = std::vector<std::vector<Eigen::Vector3d>>;
/// A horizontal section of a set of pieces: one convex polygon per piece that the plane cuts.
using Section = std::vector<std::vector<Eigen::Vector2d>>;
/// Horizontal sections of a set of pieces, computed once per height (0.1 mm keys).
using Sections = std::map<long, Section>;

const Section& sectionOf(Sections& cache, const Pieces& of, double z) {
  const long key = std::lround(z * 1e4);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, sectionPolygons(of, key * 1e-4)).first;
  return it->second;
}

void validateCandidateOptions(const TrialWorld& world, int target, const GraspCandidateOptions& o) {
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
}

/// Appends the collision pieces of `asset` placed at `pose` to `pieces`, raising `top` to their highest vertex.
void appendWorldPieces(const ObjectAsset& asset, const Eigen::Isometry3d& pose, Pieces& pieces, double& top) {
  for (const auto& piece : asset.collision_pieces) {
    std::vector<Eigen::Vector3d> world_piece;
    for (const auto& v : piece) {
      world_piece.push_back(pose * v);
      top = std::max(top, world_piece.back().z());
    }
    pieces.push_back(std::move(world_piece));
  }
}

/// A grasp found on a section, before the clearance checks: its score (lower is better), the TCP's height z (m),
/// the closing angle (rad), the opening (m), the chord's centre (world xy, m), the closing direction d and the
/// line's normal n.
struct Candidate {
  double score, z, angle, opening;
  Eigen::Vector2d centre, d, n;
};

/// One object in its world as the planner sees it: the target's collision geometry, that of the other objects
/// still there (for the neighbour clearance), and the gripper's dimensions that the checks use. The sections
/// of both are cached per height across the enumeration and the checks.
class CandidatePlanner {
 public:
  CandidatePlanner(const TrialWorld& world, int target, const GraspCandidateOptions& o);

  /// Every antipodal grasp on the target's sections that fits the stroke, best first.
  std::vector<Candidate> rankedCandidates();
  /// Whether the pads, sweeping down from above, clear the object itself on the way to `c`.
  bool padsClear(const Candidate& c) { return padSlabsClear(sections_, pieces_, c, top_); }
  /// Whether the pads and the hand clear the other objects on the way to `c`.
  bool neighboursClear(const Candidate& c);

 private:
  void addChordRuns(const Section& section, double z, double angle, const Eigen::Vector2d& d, const Eigen::Vector2d& n,
                    const Eigen::Vector2d& origin, std::vector<Candidate>& out) const;
  bool padSlabsClear(Sections& cache, const Pieces& of, const Candidate& c, double z_end);

  const GraspCandidateOptions& o_;
  Pieces pieces_, others_;
  double top_ = -1e9, others_top_ = -1e9;
  Eigen::Vector2d com_;
  /// The gripper as read from the URDF (Scene::gripper, as the robot holds it).
  const GripperModel& gripper_;
  double stroke_, pad_thickness_, pad_reach_, pad_half_width_, cos_cone_;
  double z_low_, z_high_;  ///< the TCP's lowest and highest grasp height, m
  double hand_half_width_, hand_half_length_;
  Sections sections_, other_sections_;
};

CandidatePlanner::CandidatePlanner(const TrialWorld& world, int target, const GraspCandidateOptions& o)
    : o_(o), gripper_(world.robot().gripper()) {
  const Eigen::Isometry3d pose = world.objectPose(target);
  // The grasp is planned on the collision geometry: it is what the fingers will actually meet.
  appendWorldPieces(world.objectAsset(target), pose, pieces_, top_);
  // The other objects still in the world, for the neighbour clearance.
  if (o.require_pad_clearance && o.clear_neighbours)
    for (int i = 0; i < world.objectCount(); ++i) {
      if (i == target || world.object(i).removed) continue;
      appendWorldPieces(world.objectAsset(i), world.objectPose(i), others_, others_top_);
    }
  com_ = pose.translation().head<2>();
  const double table_top = world.scene().table.topZ();
  stroke_ = gripper_.max_opening;
  pad_thickness_ = gripper_.pad_thickness;
  pad_reach_ = gripper_.pad_reach;  // the pads' lower edge below the TCP
  // The pad-clearance lines run 1 mm inside the pad's side edges.
  pad_half_width_ = std::round((0.5 * gripper_.pad_length - 0.001) * 1e6) / 1e6;
  cos_cone_ = std::cos(o.friction_cone_deg * M_PI / 180.0);
  // Heights the hand can use: the pads' lower edge (with table_clearance to spare) clear of the table, and the
  // TCP at most max_depth_below_top under the object's top, less where the hand's underside (5 mm to spare)
  // would meet it first.
  const double max_depth = gripper_.hand_length > 0 ? std::min(o.max_depth_below_top, gripper_.hand_standoff - 0.005)
                                                    : o.max_depth_below_top;  // a hand without collision shapes
  z_low_ = std::max(table_top + std::round((pad_reach_ + o.table_clearance) * 1e6) / 1e6, top_ - max_depth);
  z_high_ = std::max(z_low_, top_ - o.min_depth_below_top);
  hand_half_width_ = 0.5 * std::max(gripper_.hand_width, 0.0);
  hand_half_length_ = 0.5 * std::max(gripper_.hand_length, 0.0);
}

std::vector<Candidate> CandidatePlanner::rankedCandidates() {
  // High grasps first.
  std::vector<double> heights;
  for (double z = z_high_; z >= z_low_ - 1e-9; z -= o_.height_step) heights.push_back(z);
  std::vector<Candidate> candidates;
  for (double z : heights) {
    const Section& section = sectionOf(sections_, pieces_, z);
    if (section.empty()) continue;
    // Angles as k·step (not accumulated): with a whole-degree step they are exactly the integers of degrees.
    for (int k = 0; k * o_.angle_step_deg < 180.0; ++k) {
      const double a = (k * o_.angle_step_deg) * M_PI / 180.0;
      const Eigen::Vector2d d(std::cos(a), std::sin(a)), n(-std::sin(a), std::cos(a));
      for (double s = -0.15; s <= 0.15; s += o_.offset_step) {
        const Eigen::Vector2d origin = com_ + s * n;
        addChordRuns(section, z, a, d, n, origin, candidates);
      }
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& x, const Candidate& y) { return x.score < y.score; });
  return candidates;
}

/// The jaws close on the outer ends of a run of chords of the line origin + t·d: one solid stretch, or several
/// with gaps between (across a bowl's or a mug's cavity, through a torus's hole, over an L's inner corner).
void CandidatePlanner::addChordRuns(const Section& section, double z, double angle, const Eigen::Vector2d& d,
                                    const Eigen::Vector2d& n, const Eigen::Vector2d& origin,
                                    std::vector<Candidate>& out) const {
  const std::vector<Chord> chords = lineChords(section, origin, d);
  for (size_t first = 0; first < chords.size(); ++first)
    for (size_t last = first; last < chords.size(); ++last) {
      const Chord c{chords[first].lo, chords[last].hi, chords[first].cos_lo, chords[last].cos_hi};
      const double width = c.hi - c.lo;
      if (width + o_.min_margin > stroke_) break;
      if (width < 0.005) continue;
      // Antipodal: both contact normals within the friction cone's half-angle of the closing line.
      if (c.cos_lo < cos_cone_ || c.cos_hi < cos_cone_) continue;
      const Eigen::Vector2d centre = origin + 0.5 * (c.lo + c.hi) * d;
      // Near the centre of mass (less torque on the grip), high on the object, and not too thin.
      const double score = (centre - com_).norm() + 0.3 * (z_high_ - z) + 0.5 * std::max(0.0, 0.025 - width);
      out.push_back({score, z, angle, std::min(stroke_, width + o_.margin), centre, d, n});
    }
}

/// The pads sweep down from above: no solid of `of` between the pads' lower edge and `z_end` may lie under a
/// pad (between its inner and outer face) anywhere across the pad's width.
bool CandidatePlanner::padSlabsClear(Sections& cache, const Pieces& of, const Candidate& c, double z_end) {
  const double inner = 0.5 * c.opening - 0.0005, outer = 0.5 * c.opening + pad_thickness_ + 0.002;
  for (double z = c.z - pad_reach_; z < z_end; z += 0.004)
    for (double s : {-pad_half_width_, 0.0, pad_half_width_})
      for (const Chord& ch : lineChords(sectionOf(cache, of, z), c.centre + s * c.n, c.d))
        // A chord overlapping either pad's slab [inner, outer] (on both sides of the centre) blocks it.
        if ((ch.hi > inner && ch.lo < outer) || (ch.lo < -inner && ch.hi > -outer)) return false;
  return true;
}

/// Neighbours: nothing of theirs under a pad's slab between the pads' lower edge and the hand's underside, nor
/// under the hand's footprint from there up to the tallest of them (the hand comes down from above it).
bool CandidatePlanner::neighboursClear(const Candidate& c) {
  if (others_.empty()) return true;
  const double hand_bottom = c.z + gripper_.hand_standoff;
  if (!padSlabsClear(other_sections_, others_, c, std::min(hand_bottom, others_top_))) return false;
  if (hand_half_width_ <= 0 || hand_half_length_ <= 0) return true;  // a hand without collision shapes
  for (double z = hand_bottom; z < others_top_; z += 0.004)
    for (double s = -hand_half_length_; s <= hand_half_length_ + 1e-9; s += std::max(0.004, hand_half_length_ / 4))
      for (const Chord& ch : lineChords(sectionOf(other_sections_, others_, z), c.centre + s * c.n, c.d))
        if (ch.hi > -hand_half_width_ && ch.lo < hand_half_width_) return false;
  return true;
}

}  // namespace

std::vector<GraspPose> geometricGraspCandidates(const TrialWorld& world, int target, const GraspCandidateOptions& o) {
  validateCandidateOptions(world, target, o);
  if (o.max_candidates && *o.max_candidates == 0) return {};
  CandidatePlanner planner(world, target, o);
  const std::vector<Candidate> candidates = planner.rankedCandidates();
  // The clearance checks run in score order and only until max_candidates are found: they cost more than the
  // enumeration.
  std::vector<GraspPose> out;
  for (const Candidate& c : candidates) {
    if (o.require_pad_clearance && !planner.padsClear(c)) continue;
    if (o.require_pad_clearance && o.clear_neighbours && !planner.neighboursClear(c)) continue;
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
