#pragma once
// Grasps from an object's collision geometry (ground truth): GraspPose, the grasp that the arm's execution
// (grasp_execution.hpp) and the free gripper (free_gripper.hpp) run, and the geometric planner that lists every
// top-down antipodal grasp of an object that fits the scene gripper's stroke.

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "graspbench/sim/world.hpp"

namespace graspbench::sim {

/// A grasp in the world: where the TCP goes, from which direction, rotated how, opened how far.
struct GraspPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< TCP (centre between the pads) at the grasp, world, m
  Eigen::Vector3d approach{0, 0, -1};                  ///< unit direction of travel into the grasp (TCP z axis)
  double yaw = 0;      ///< closing direction's angle in the world xy plane, rad (projected normal to approach)
  double opening = 0;  ///< finger opening before closing, m (clamped to the gripper's stroke, GripperModel)

  /// World <- TCP rotation: z = approach, y = closing direction.
  Eigen::Matrix3d orientation() const;
  Eigen::Isometry3d tcpPose() const;
};

/// A grasp computed from the object's geometry (ground truth): top-down, at a height the fingers can reach,
/// closing across the narrowest horizontal extent of the object's slice at that height, opening = width + margin.
/// Returns false when no slice fits the stroke.
bool geometricGrasp(const TrialWorld& world, int target, GraspPose& out, double margin = 0.02);
/// (The margin shrinks to GraspCandidateOptions::min_margin where the stroke allows no more; contacts must be
/// antipodal within 20°.)
/// It is the first of geometricGraspCandidates(world, target, {.margin = margin, .max_candidates = 1}).

/// Options for enumerating grasp candidates on an object's collision geometry.
struct GraspCandidateOptions {
  double margin =
      0.02;  ///< opening beyond the object's width, m (shrinks to min_margin where the stroke allows no more)
  double min_margin = 0.008;  ///< m, the least opening beyond the object's width a candidate may have
  /// The TCP goes no deeper than this below the object's top, m (and never so deep that the hand's underside,
  /// GripperModel::hand_standoff behind the TCP, comes within 5 mm of it) ...
  double max_depth_below_top = 0.045;
  double min_depth_below_top = 0.012;  ///< ... and no higher than this below it, m
  double table_clearance = 0.004;      ///< m between the pads' lower edge and the table top at the lowest grasp
  double angle_step_deg = 3.0;         ///< closing-direction step, degrees
  double offset_step = 0.004;          ///< m between parallel closing lines
  double height_step = 0.008;          ///< m between slice heights
  double friction_cone_deg = 20;       ///< contact normals within this angle of the closing line count as antipodal
  bool require_pad_clearance = true;   ///< drop candidates whose pads would hit the object while descending
  /// With require_pad_clearance, also drop candidates whose pads or hand would come down on another object of
  /// the world: a pad's slab from its lower edge up to the hand, the hand's footprint (hand_width ×
  /// hand_length, GripperModel) from its underside up to the tallest neighbour. Alone on the table nothing changes.
  bool clear_neighbours = true;
  /// Stop after this many candidates (the pad-clearance check runs only until then); all when unset.
  std::optional<size_t> max_candidates;
};

/// Every top-down antipodal grasp of object `target` that fits the stroke (and, by default, whose pads
/// clear the object on the way down), best first by the same score geometricGrasp() uses; geometricGrasp()
/// returns the first of these (with max_candidates = 1). Every candidate is top-down (approach (0, 0, −1)),
/// its position the TCP at the grasp in the world, m, its yaw the closing direction in [0, π), its opening
/// min(stroke, chord width + margin), m (the stroke: the scene's GripperModel::max_opening). Neighbouring
/// candidates differ by one angle, offset or height step, so the list is dense: thousands for a 5 cm cube.
/// Throws std::out_of_range for a bad target and std::invalid_argument for non-positive steps, a negative
/// margin or a cone outside (0°, 90°).
std::vector<GraspPose> geometricGraspCandidates(const TrialWorld& world, int target,
                                                const GraspCandidateOptions& options = {});

}  // namespace graspbench::sim
