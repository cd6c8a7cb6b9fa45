#pragma once
// The two conversions between the simulator and a detector: a rendered Frame becomes the detector's
// RgbdImage, and an image-space GraspRect becomes a world GraspPose that executeGrasp() can run.

#include <optional>
#include <string>
#include <vector>

#include "graspbench/detector/detector.hpp"
#include "graspbench/detector/grasp_rect.hpp"
#include "graspbench/render/frame.hpp"
#include "graspbench/sim/grasp_planner.hpp"
#include "graspbench/sim/scene.hpp"
#include "graspbench/sim/world.hpp"

namespace graspbench::trials {

/// What the sensor gives a detector from a rendered frame: rgb, depth and intrinsics copied from the frame, and
/// `table_depth` — the camera's height above the table top (metres) when its optical axis points straight down
/// (within `max_tilt_rad` of −z), std::nullopt otherwise (a tilted camera sees the table at varying depth). No
/// ground truth: the mask, the object ids and the ground-truth grasps are left empty.
RgbdImage toDetectorInput(const sim::Frame& frame, double table_top_z, double max_tilt_rad = 0.01);

/// Ground-truth grasps of the objects still in the world, as rectangles in the camera's image: for each object,
/// sim::geometricGrasp (planned on its collision geometry) projected through the camera. The rectangle's width
/// is the grasp's opening less `opening_margin` (which rectToPose adds back), its height the pad's length
/// (GripperModel::pad_length: arm7's 20 mm);
/// confidence 1. Objects with no grasp that fits the stroke contribute nothing. Each rectangle comes with
/// the pose it was made from, which the trial executes as it is (a rectangle cannot say at what height).
struct GroundTruthGrasp {
  GraspRect rect;
  sim::GraspPose pose;
  int object = -1;  ///< world index of the object the grasp was planned on
};
/// A grasp pose as the camera sees it: centre = the projected TCP, angle = the projected closing direction,
/// width = (opening − opening_margin) and height = `pad_length` (m; the scene's GripperModel::pad_length),
/// both scaled by fx / (TCP depth); confidence 1. std::nullopt when the TCP is behind the camera or does not
/// project.
std::optional<GraspRect> projectGrasp(const sim::GraspPose& grasp, const sim::PinholeCamera& camera,
                                      double opening_margin, double pad_length);
std::vector<GroundTruthGrasp> groundTruthGrasps(const sim::TrialWorld& world, const sim::PinholeCamera& camera,
                                                double opening_margin);

/// The mask ids (sim::mask_id) of the objects still in the world, in world order.
std::vector<int> presentObjectIds(const sim::TrialWorld& world);

/// The image `detector` is shown of `world` as `frame` saw it, the one place that decides what a detector may
/// see: toDetectorInput() for every detector; for a detector whose usesGroundTruth() is true (the oracle) also
/// the instance mask, the present objects' mask ids and their ground-truth grasps (groundTruthGrasps() with
/// `opening_margin`), which are returned in `truth` as well, with the poses they were made from. Any other
/// detector gets an empty mask, no ids and no ground-truth grasps, and `truth` is left empty.
RgbdImage detectorInputFor(const Detector& detector, const sim::Frame& frame, const sim::TrialWorld& world,
                           double opening_margin, std::vector<GroundTruthGrasp>& truth);

/// World index of the present object whose centre of mass is nearest to `point`; -1 when none is left.
int nearestObject(const sim::TrialWorld& world, const Eigen::Vector3d& point);

/// The object a grasp made from rectangle `rect` (image pixels of the frame `mask` belongs to) is aimed at:
/// of the present objects, the one the instance mask (CV_16UC1, sim::mask_id) shows on most pixels inside the
/// rectangle, between the jaws; ties go to the lower index. When the rectangle covers no present object, or
/// the mask is empty or of another type, nearestObject(world, grasp_point). In clutter the nearest centre of
/// mass is often a neighbour's: a grasp on a long handle lies nearer a small object's centre than its own.
int aimedObject(const sim::TrialWorld& world, const cv::Mat& mask, const GraspRect& rect,
                const Eigen::Vector3d& grasp_point);

/// How a rectangle becomes a grasp pose.
struct RectToPoseOptions {
  /// Half-size of the square window around the rectangle's centre whose valid depths (> 0, finite) are
  /// medianed, pixels (2 → a 5×5 window).
  int depth_window = 2;
  /// Half-size of the window medianed at each point where the pad and hand checks below read the depth image,
  /// pixels (1 → 3×3): a stray pixel (lateral noise at an edge, a speckle, a hole) neither blocks a pad nor
  /// lifts the hand; 0 reads single pixels.
  int footprint_window = 1;
  /// Where fewer than half of a footprint window's pixels have depth (the sensor drops the pixels on both
  /// sides of an edge), the nearest valid depth within this many pixels is read
  /// instead, so a pad or the hand treats a hole beside an object's top as that top; 0: a hole reads as
  /// the median of whatever valid pixels the footprint window holds (none: clear).
  int hole_window = 4;
  /// Added to the metric opening (w_px · depth / fx), metres.
  double opening_margin = 0.010;
  /// The gripper's stroke: the opening is clamped to it, metres (withGripper() sets the scene's).
  double max_opening = kArm7Jaws.max_opening;
  /// The TCP goes this far beyond the deprojected surface point along the approach, metres.
  double grasp_depth = 0.015;
  /// ... but never lower than this above the table top, metres (the finger tips stay off the table):
  /// withGripper() sets it to the pads' reach beyond the TCP plus pad_table_clearance.
  double min_height_above_table = 0.014;
  double pad_table_clearance = 0.004;  ///< m left between the pad tips and the table at the lowest grasp
  /// Reject a rectangle whose metric width (before the margin) exceeds max_opening instead of executing it
  /// with the opening clamped to the stroke. Off by default: a rectangle's width may overstate the width
  /// at its centre (a hammer's silhouette box spans its head), and the physics then decides.
  bool reject_wider_than_stroke = false;
  /// Check in the depth image that both pads can descend to the grasp: no surface under a pad's footprint
  /// may lie above the pad's lower edge. When one does, the opening is widened in `widen_step` steps up to
  /// max_opening; a rectangle whose pads stay blocked is rejected (PadsBlocked) and the next one is tried.
  bool check_pad_clearance = true;
  double pad_thickness = kArm7Jaws.pad_thickness;  ///< m, a pad's extent along the closing direction beyond the opening
  double pad_length = kArm7Jaws.pad_length;        ///< m, a pad's extent along the jaw
  double pad_reach = 0.010;                        ///< m the pads reach beyond the TCP along the approach
  double clearance_tolerance = 0.002;  ///< m a surface may rise above the pad's edge (depth noise, mesh facets)
  /// m of free space wanted beside each pad's inner face: the pad check also reads a line of points this far
  /// inside the opening, and the opening widens until it is clear too. A pad that comes down within a
  /// millimetre or two of an object's edge shoves the object in the simulation (a mug's wall, a box's corner
  /// met diagonally). Where no opening within the stroke leaves this much room, the narrowest one whose pads
  /// clear the object is taken as without it and the pose is marked RectPose::tight (a trial tries such
  /// candidates after the others). Holes on the clearance line read as clear. 0: no clearance line.
  double pad_side_clearance = 0.003;
  double widen_step = 0.005;  ///< m, step of the widened opening and of the shallower grasp depths
  /// When no opening clears the pads at grasp_depth, shallower grasps are tried down to this depth, m.
  double min_grasp_depth = 0.005;
  /// Grasp a round top at its widest part: when the depth profile along the closing line falls away from the
  /// centre on both sides (a can or bottle lying down, a ball), the TCP goes half the profile's width below the
  /// top instead of grasp_depth, so that the flat pads meet the flanks where they are vertical; a pad closing
  /// above that point touches the flank with its lower edge and the object slips out downwards. Off:
  /// grasp_depth everywhere.
  bool round_top_depth = true;
  /// The profile counts as round when its last object pixel on each side lies at least this much deeper than
  /// the centre, m (a flat top under the sensor's noise stays within a few millimetres).
  double round_top_min_fall = 0.006;
  /// Consecutive profile samples whose depths differ by more than this belong to different surfaces (the edge
  /// of the object, or a neighbour), m.
  double profile_edge_jump = 0.008;
  /// The deepest grasp a round top gets, m below the top.
  double max_grasp_depth = 0.04;
  /// After the hand check raised the TCP, the pads must still reach this far below the highest surface between
  /// them, m; otherwise a taller neighbour under the hand keeps the pads above the object (rejected as
  /// HandBlocked, and the next candidate is tried). A rectangle whose pads overlapped nothing before the raise
  /// (the bare table) is left as it is: the physics decides.
  double min_pad_overlap = 0.005;
  /// Check in the depth image that the hand (the body the fingers hang from) stays above every surface
  /// under it: the TCP is raised along −approach until the hand's underside, `hand_standoff` behind the
  /// TCP, clears the highest surface in its `hand_length` × `hand_width` footprint by `hand_clearance`.
  /// A rectangle centred over a mug's floor thus grasps the mug's wall instead of driving the hand into the rim.
  bool check_hand_clearance = true;
  /// m the hand's underside stays above the highest surface seen under it. Larger than the pads' tolerance:
  /// the depth noise and a 1 mm contact threshold left a 2 mm gap touching a mug's rim (a replayed grasp hit
  /// the rim at that height and held 9 mm higher).
  double hand_clearance = 0.006;
  double hand_standoff = 0.0534;  ///< m from the TCP to the hand's underside (arm7: 103.4 − 50 mm)
  double hand_length = 0.06;      ///< m, the hand's extent along the jaw
  double hand_width = 0.20;       ///< m, the hand's extent along the closing direction
};

/// `o` with the numbers of the scene's gripper (read from its URDF): max_opening (the stroke), pad_thickness,
/// pad_length, pad_reach, min_height_above_table (pad_reach + pad_table_clearance) and the hand's standoff,
/// length and width; the hand check is switched off for a hand without collision shapes. runTrial() and datagen apply it, so the defaults above (arm7's hand) only matter
/// to a caller of rectToPose() that has no scene.
RectToPoseOptions withGripper(RectToPoseOptions o, const sim::GripperModel& gripper);

/// The jaws of the scene's gripper (read from its URDF) in the detector library's plain numbers: what the
/// trial runner hands every detector in DetectorConfig::jaws. kArm7Jaws, the detectors' fallback without a
/// scene, is tested equal to jawGeometry() of arm7's URDF.
JawGeometry jawGeometry(const sim::GripperModel& gripper);

/// Why a rectangle did not give a pose (reported as "unreachable" when no candidate is left).
enum class PoseRejection { None, NoDepth, OutsideImage, OutsideWorkspace, WiderThanStroke, PadsBlocked, HandBlocked };
std::string toString(PoseRejection r);

struct RectPose {
  std::optional<sim::GraspPose> pose;  ///< set when the rectangle gave a pose inside the workspace
  PoseRejection rejection = PoseRejection::None;
  double depth = 0;  ///< robust depth used at the centre, metres along the optical axis (0 if none)
  Eigen::Vector3d surface_point = Eigen::Vector3d::Zero();  ///< deprojected centre, world, m
  /// No opening within the stroke left RectToPoseOptions::pad_side_clearance beside the pads: `pose` is the
  /// narrowest whose pads clear the object at all.
  bool tight = false;
};

/// Median of the valid depths (> 0 and finite) in the (2r+1)² window around pixel (u, v), clipped to the
/// image; std::nullopt when the window holds none.
std::optional<double> robustDepth(const cv::Mat& depth, double u, double v, int radius);

/// Converts a rectangle seen by `camera` in `depth` (CV_32FC1, metres along the optical axis) to a grasp:
///  - position: the centre pixel deprojected with robustDepth(), then pushed `grasp_depth` along the
///    approach (half the top's width, up to max_grasp_depth, where roundTopGraspDepth() finds a round top),
///    and raised to `table_top_z + min_height_above_table` if it would end up lower;
///  - approach: the camera's optical axis (camera +z) in the world — a top-down camera gives a top-down grasp;
///  - yaw: the image closing direction (cos θ, sin θ) as a camera-frame vector (x right, y down), rotated
///    into the world and measured in the world xy plane (atan2(y, x));
///  - opening: width_px · depth / fx + opening_margin, clamped to [0, max_opening].
/// The pose is rejected when the centre has no valid depth, the position leaves `workspace`, (with
/// reject_wider_than_stroke) width_px · depth / fx > max_opening, or (with check_pad_clearance) a pad's
/// footprint stays blocked in the depth image at every opening up to max_opening and every grasp depth
/// down to min_grasp_depth, or (with check_hand_clearance) the raised hand keeps the pads above everything
/// between them that they reached before the raise (HandBlocked).
RectPose rectToPose(const GraspRect& rect, const sim::PinholeCamera& camera, const cv::Mat& depth, double table_top_z,
                    const sim::Workspace& workspace, const RectToPoseOptions& options = {});

/// How far below the centre's surface (depth `centre_depth`, m) the TCP of a grasp along `rect` goes when the
/// top is round across the closing line. The depth profile is sampled pixel by pixel along the closing line
/// from the centre out to half the stroke on either side (3×3 medians, holes skipped); on each side the walk
/// stops at the first change of more than profile_edge_jump between valid samples (the object's edge, or a
/// neighbour). When the last sample reached on both sides lies at least round_top_min_fall deeper than the
/// centre, the top is round and the result is half the metric distance between those two samples (a round
/// section's widest part lies its radius below its top), clamped to [grasp_depth, max_grasp_depth];
/// std::nullopt for a top that does not fall away on both sides.
std::optional<double> roundTopGraspDepth(const GraspRect& rect, const sim::PinholeCamera& camera, const cv::Mat& depth,
                                         double centre_depth, const RectToPoseOptions& o);

/// The second pass over a frame's candidates when none of `poses` (rectToPose() of `rects` with `o`) could be
/// executed: each one rejected as PadsBlocked is converted again with holes read as clear (hole_window 0),
/// in place. Returns which candidates were converted again (none when `o.hole_window` is 0 already).
/// Throws std::invalid_argument when the two lists differ in length.
std::vector<bool> retryBlockedWithHolesClear(const std::vector<GraspRect>& rects, std::vector<RectPose>& poses,
                                             const sim::PinholeCamera& camera, const cv::Mat& depth, double table_top_z,
                                             const sim::Workspace& workspace, const RectToPoseOptions& o);

}  // namespace graspbench::trials
