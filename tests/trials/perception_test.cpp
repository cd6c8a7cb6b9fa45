// Frame → detector input and rectangle → grasp pose on synthetic frames whose geometry is known by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "graspbench/sim/world_renderer.hpp"

#include "graspbench/detector/baselines.hpp"
#include "graspbench/trials/perception.hpp"
#include "support/cube_scenes.hpp"

using namespace graspbench;
using namespace graspbench::trials;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The default scene's camera: 0.85 m above a table top at z = 0.4, looking straight down, image top = +x.
/// Its axes in the world: camera x = −y, camera y = −x, camera z = −z.
sim::PinholeCamera topDownCamera() {
  sim::PinholeCamera c;
  c.world_from_camera = sim::PinholeCamera::lookAt({0.55, 0.0, 1.25}, {0.55, 0.0, 0.4}, {1, 0, 0});
  return c;
}

/// The table at depth 0.85 with a 40×40 px box top 5 cm higher (depth 0.80) centred on pixel (400, 300).
cv::Mat boxDepth() {
  cv::Mat d(480, 640, CV_32FC1, cv::Scalar(0.85f));
  d(cv::Rect(380, 280, 41, 41)).setTo(0.80f);
  return d;
}

/// A rectangle across boxDepth()'s box at its centre, closing along image +u: 28.515 px at 0.80 m = 40 mm, which
/// the 10 mm margin makes a 50 mm opening.
GraspRect rectAcrossTheBox() {
  GraspRect r;
  r.x = 400, r.y = 300, r.width = 28.515, r.height = 10, r.angle = 0;
  return r;
}

sim::Workspace workspace() { return {}; }  // x 0.25..0.85, y −0.35..0.35, z 0.35..1.0

/// The table with a 10 cm tall box (top z = 0.50, depth 0.75, 41 px = 54 mm) centred on pixel (400, 300) ...
cv::Mat tallNeighbourDepth() {
  cv::Mat d(480, 640, CV_32FC1, cv::Scalar(0.85f));
  d(cv::Rect(380, 280, 41, 41)).setTo(0.75f);
  return d;
}
/// ... and a rectangle 60 px (89 mm) beside it, closing towards it: the 200 mm hand would sweep over the box.
GraspRect rectBesideTallNeighbour() {
  GraspRect r;
  r.x = 400, r.y = 360, r.width = 28.515, r.height = 10, r.angle = kPi / 2;
  return r;
}

}  // namespace

TEST(RectToPose, KnownPixelMapsToTheExpectedWorldPointYawAndOpening) {
  const sim::PinholeCamera cam = topDownCamera();
  GraspRect r = rectAcrossTheBox();
  // The mapping alone: the 50 mm opening is narrower than the 57.5 mm box, which the pad check would widen
  // (tested below).
  RectToPoseOptions mapping;
  mapping.check_pad_clearance = false;
  const RectPose rp = rectToPose(r, cam, boxDepth(), 0.4, workspace(), mapping);
  ASSERT_TRUE(rp.pose) << toString(rp.rejection);
  // Depth images are float32: 0.8f differs from 0.8 by 1.2e-8 m.
  constexpr double tol = 1e-7;
  EXPECT_NEAR(rp.depth, 0.80, 1e-6);
  // Camera-frame point: ((400 − 319.5) / 570.3 · 0.8, (300 − 239.5) / 570.3 · 0.8, 0.8) = (0.112923, 0.084868, 0.8).
  const double xc = (400 - 319.5) / 570.3 * 0.8, yc = (300 - 239.5) / 570.3 * 0.8;
  EXPECT_NEAR(rp.surface_point.x(), 0.55 - yc, tol);
  EXPECT_NEAR(rp.surface_point.y(), -xc, tol);
  EXPECT_NEAR(rp.surface_point.z(), 0.45, tol);
  // Pushed 15 mm down along the approach (straight down).
  EXPECT_NEAR(rp.pose->position.x(), 0.55 - yc, tol);
  EXPECT_NEAR(rp.pose->position.y(), -xc, tol);
  EXPECT_NEAR(rp.pose->position.z(), 0.435, tol);
  EXPECT_NEAR((rp.pose->approach - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
  // Image +u is world −y: yaw −90°.
  EXPECT_NEAR(rp.pose->yaw, -kPi / 2, 1e-9);
  EXPECT_NEAR(rp.pose->opening, 0.040 + 0.010, 1e-6);

  // Image +v (θ = 90°) is world −x: yaw ±180°.
  r.angle = kPi / 2;
  const RectPose down = rectToPose(r, cam, boxDepth(), 0.4, workspace(), mapping);
  ASSERT_TRUE(down.pose);
  EXPECT_NEAR(std::abs(down.pose->yaw), kPi, 1e-9);
  // 45° in the image: between −y and −x, i.e. −135°.
  r.angle = kPi / 4;
  EXPECT_NEAR(rectToPose(r, cam, boxDepth(), 0.4, workspace(), mapping).pose->yaw, -3 * kPi / 4, 1e-9);
}

TEST(RectToPose, OpeningIsClampedToTheStrokeAndTheTcpStaysAboveTheTable) {
  const sim::PinholeCamera cam = topDownCamera();
  GraspRect r;
  r.x = 320, r.y = 240, r.width = 60, r.angle = 0.3;  // on the bare table (depth 0.85, z = 0.4): 89.4 mm
  // Wider than the 80 mm stroke: executed with the opening clamped to the stroke...
  const RectPose rp = rectToPose(r, cam, boxDepth(), 0.4, workspace());
  ASSERT_TRUE(rp.pose);
  EXPECT_NEAR(rp.pose->opening, 0.080, 1e-12);
  // ... or, when asked, rejected (the fingers would land on the object).
  RectToPoseOptions reject;
  reject.reject_wider_than_stroke = true;
  const RectPose wide = rectToPose(r, cam, boxDepth(), 0.4, workspace(), reject);
  EXPECT_FALSE(wide.pose);
  EXPECT_EQ(wide.rejection, PoseRejection::WiderThanStroke);
  // 75 mm + 10 mm margin: the margin is clamped, the rectangle kept.
  r.width = 75.0 / 0.85 * 0.5703;
  const RectPose fits = rectToPose(r, cam, boxDepth(), 0.4, workspace());
  ASSERT_TRUE(fits.pose);
  EXPECT_NEAR(fits.pose->opening, 0.080, 1e-12);
  // 0.4 − 0.015 would be inside the table: floored at table + 14 mm.
  EXPECT_NEAR(rp.pose->position.z(), 0.414, 1e-9);

  RectToPoseOptions o;
  o.grasp_depth = 0.03;
  o.opening_margin = 0.0;
  o.max_opening = 0.1;
  o.check_pad_clearance = false;
  r.x = 400, r.y = 300, r.width = 28.515;
  const RectPose deep = rectToPose(r, cam, boxDepth(), 0.4, workspace(), o);
  ASSERT_TRUE(deep.pose);
  EXPECT_NEAR(deep.pose->position.z(), 0.42, 1e-7);
  EXPECT_NEAR(deep.pose->opening, 0.040, 1e-6);
}

TEST(RectToPose, PadClearanceWidensTheOpeningUntilThePadsClearTheBox) {
  const sim::PinholeCamera cam = topDownCamera();
  // The box top spans 41 px at 0.80 m: 57.5 mm, i.e. 28.8 mm either side of its centre.
  GraspRect r = rectAcrossTheBox();
  // Laid out for 12 mm pads, whose inner footprint samples lie 15 % of the thickness (1.8 mm) outside the inner
  // face. The TCP, 15 mm below the box top, projects 1.5 px nearer the principal point, so with arm7's 8 mm pads
  // (samples 1.2 mm out) one pad's inner samples land on the box's last pixel column at 60 mm and 65 mm is chosen.
  RectToPoseOptions o;
  o.pad_thickness = 0.012;
  o.pad_side_clearance = 0;  // the pads' own footprint only (the clearance line is tested below)
  const RectPose rp = rectToPose(r, cam, boxDepth(), 0.4, workspace(), o);
  ASSERT_TRUE(rp.pose) << toString(rp.rejection);
  // 50 and 55 mm put the pads' inner faces (±25, ±27.5 mm) over the box; 60 mm (±30 mm) clears it.
  EXPECT_NEAR(rp.pose->opening, 0.060, 1e-9);
  EXPECT_NEAR(rp.pose->position.z(), 0.435, 1e-7);  // the depth is kept when widening suffices
  EXPECT_FALSE(rp.tight);
}

// The 60 mm grasp above leaves 1.2 mm between a pad's inner face (±30 mm) and the box top's edge (±28.8 mm); in
// the simulation a pad that close shoved a mug or a box on the way down. With the default 3 mm side clearance
// the line 3 mm inside each pad must see the table too. Its points lie at the TCP's depth (0.815 m), where the
// box top's last column (u = 420) reaches 0.1443 m from the optical axis in the camera frame: at 65 mm the
// line lies at 0.1424 m (u 419.2, on the box), at 70 mm at 0.1449 m (u 420.9, the 3×3 median sees 3 box pixels
// of 9), clear. The depth stays, and the grasp is not tight.
TEST(RectToPose, PadSideClearanceWidensTheOpeningPastTheBoxsEdge) {
  const sim::PinholeCamera cam = topDownCamera();
  GraspRect r = rectAcrossTheBox();
  RectToPoseOptions o;
  o.pad_thickness = 0.012;
  ASSERT_DOUBLE_EQ(o.pad_side_clearance, 0.003);
  const RectPose rp = rectToPose(r, cam, boxDepth(), 0.4, workspace(), o);
  ASSERT_TRUE(rp.pose) << toString(rp.rejection);
  EXPECT_NEAR(rp.pose->opening, 0.070, 1e-9);
  EXPECT_NEAR(rp.pose->position.z(), 0.435, 1e-7);
  EXPECT_FALSE(rp.tight);
  // Half the stroke of clearance leaves no opening with room: the pads' own check decides, as without it.
  o.pad_side_clearance = 0.039;
  const RectPose none = rectToPose(r, cam, boxDepth(), 0.4, workspace(), o);
  ASSERT_TRUE(none.pose) << toString(none.rejection);
  EXPECT_NEAR(none.pose->opening, 0.060, 1e-9);
  EXPECT_NEAR(none.pose->position.z(), 0.435, 1e-7);
  EXPECT_TRUE(none.tight);
}

// A 76.5 mm box top (55 px at 0.80 m) in the 80 mm stroke: only the full stroke clears the pads (±40 mm against
// ±38.2 mm), with 1.8 mm of room, less than the clearance. The grasp is kept at full depth, marked tight, exactly
// as the pads' check alone gives it; it is not sent shallower to look for room (a ring's wall slipped so).
TEST(RectToPose, WithoutRoomForTheClearanceTheGraspIsKeptAndMarkedTight) {
  const sim::PinholeCamera cam = topDownCamera();
  cv::Mat d(480, 640, CV_32FC1, cv::Scalar(0.85f));
  d(cv::Rect(373, 280, 55, 41)).setTo(0.80f);
  GraspRect r;
  r.x = 400, r.y = 300, r.width = 45, r.height = 10, r.angle = 0;  // 63 mm + 10 mm margin
  RectToPoseOptions plain;
  plain.pad_side_clearance = 0;
  const RectPose without = rectToPose(r, cam, d, 0.4, workspace(), plain);
  const RectPose with = rectToPose(r, cam, d, 0.4, workspace());
  ASSERT_TRUE(without.pose && with.pose) << toString(without.rejection) << ", " << toString(with.rejection);
  EXPECT_NEAR(without.pose->opening, 0.080, 1e-9);
  EXPECT_FALSE(without.tight);
  EXPECT_TRUE(with.tight);
  EXPECT_EQ(with.pose->opening, without.pose->opening);
  EXPECT_LT((with.pose->position - without.pose->position).norm(), 1e-12);
}

// A structured-light sensor drops the pixels on both sides of a depth edge. With the box's left and right edges
// lost in 3 px bands (columns 377..383 and 417..423, the box top's outer 4 columns among them), a pad sampled
// in a band must not read it as clear: it would come down on the box's edge.
TEST(RectToPose, DropoutBesideAnEdgeBlocksAPadLikeTheEdgeItself) {
  const sim::PinholeCamera cam = topDownCamera();
  cv::Mat holes = boxDepth();
  holes(cv::Rect(377, 280, 7, 41)).setTo(0.0f);
  holes(cv::Rect(417, 280, 7, 41)).setTo(0.0f);
  GraspRect r = rectAcrossTheBox();
  RectToPoseOptions o;
  o.pad_thickness = 0.012;   // as in PadClearanceWidensTheOpeningUntilThePadsClearTheBox
  o.pad_side_clearance = 0;  // the pads' own footprint, where holes read as the edge beside them
  const RectPose clean = rectToPose(r, cam, boxDepth(), 0.4, workspace(), o);
  const RectPose robust = rectToPose(r, cam, holes, 0.4, workspace(), o);
  ASSERT_TRUE(clean.pose && robust.pose);
  // The box top spans ±28.8 mm: the pads' inner faces (± opening / 2) must lie beyond it.
  EXPECT_GE(robust.pose->opening / 2, 0.0288);
  EXPECT_NEAR(robust.pose->opening, clean.pose->opening, 1e-9);

  RectToPoseOptions holes_clear = o;
  holes_clear.hole_window = 0;
  const RectPose fragile = rectToPose(r, cam, holes, 0.4, workspace(), holes_clear);
  ASSERT_TRUE(fragile.pose);
  EXPECT_LT(fragile.pose->opening / 2, 0.0288) << "read as clear, the bands let the pads onto the box";
}

// A 76.5 mm box top (55 px at 0.80 m, columns 373..427) whose left and right edges the sensor lost in 4 px bands
// (2 px of the top, 2 px of the table beside it): read as the top beside them, the bands block the pads at every
// opening of the 80 mm stroke. The second pass reads them as clear and gets the stroke-wide grasp, whose pads
// (±40 mm) do lie beyond the box (±38.2 mm); a candidate that was not blocked is left as it was.
TEST(RectToPose, BlockedOnlyByHolesTheSecondPassReadsThemAsClear) {
  const sim::PinholeCamera cam = topDownCamera();
  cv::Mat d(480, 640, CV_32FC1, cv::Scalar(0.85f));
  d(cv::Rect(373, 280, 55, 41)).setTo(0.80f);
  d(cv::Rect(371, 280, 4, 41)).setTo(0.0f);
  d(cv::Rect(426, 280, 4, 41)).setTo(0.0f);
  std::vector<GraspRect> rects(2);
  rects[0].x = 400, rects[0].y = 300, rects[0].width = 54.5, rects[0].height = 10, rects[0].angle = 0;
  rects[1].x = 200, rects[1].y = 150, rects[1].width = 20, rects[1].height = 10, rects[1].angle = 0;  // bare table
  std::vector<RectPose> poses;
  for (const GraspRect& r : rects) poses.push_back(rectToPose(r, cam, d, 0.4, workspace()));
  ASSERT_FALSE(poses[0].pose);
  ASSERT_EQ(poses[0].rejection, PoseRejection::PadsBlocked);
  ASSERT_TRUE(poses[1].pose) << toString(poses[1].rejection);
  const sim::GraspPose table_grasp = *poses[1].pose;

  const std::vector<bool> retried = retryBlockedWithHolesClear(rects, poses, cam, d, 0.4, workspace(), {});
  EXPECT_EQ(retried, (std::vector<bool>{true, false}));
  ASSERT_TRUE(poses[0].pose) << toString(poses[0].rejection);
  EXPECT_NEAR(poses[0].pose->opening, 0.080, 1e-9);
  EXPECT_GT(poses[0].pose->opening / 2, 0.0382);
  EXPECT_EQ(poses[1].pose->opening, table_grasp.opening);
  EXPECT_EQ(poses[1].pose->position, table_grasp.position);

  // Nothing to retry when holes were read as clear from the start, and lists of different lengths are refused.
  RectToPoseOptions holes_clear;
  holes_clear.hole_window = 0;
  std::vector<RectPose> again{rectToPose(rects[0], cam, d, 0.4, workspace(), holes_clear)};
  EXPECT_TRUE(again[0].pose);
  EXPECT_EQ(retryBlockedWithHolesClear({rects[0]}, again, cam, d, 0.4, workspace(), holes_clear),
            std::vector<bool>{false});
  EXPECT_THROW(retryBlockedWithHolesClear(rects, again, cam, d, 0.4, workspace(), {}), std::invalid_argument);
}

TEST(RectToPose, PadsBlockedAtEveryOpeningAndDepthRejectTheRectangle) {
  const sim::PinholeCamera cam = topDownCamera();
  // A 100 mm wide box top (depth 0.80, 5 cm above the table): no opening of the 80 mm stroke goes around it.
  cv::Mat d(480, 640, CV_32FC1, cv::Scalar(0.85f));
  const int half = static_cast<int>(std::lround(0.05 * 570.3 / 0.80));
  d(cv::Rect(400 - half, 300 - half, 2 * half + 1, 2 * half + 1)).setTo(0.80f);
  GraspRect r = rectAcrossTheBox();
  const RectPose rp = rectToPose(r, cam, d, 0.4, workspace());
  EXPECT_FALSE(rp.pose);
  EXPECT_EQ(rp.rejection, PoseRejection::PadsBlocked);
}

TEST(RectToPose, LedgesBesideTheObjectMakeTheGraspShallower) {
  const sim::PinholeCamera cam = topDownCamera();
  // The 57.5 mm box (top z = 0.45, depth 0.80) between two 56 mm wide ledges 16 mm lower (depth 0.816).
  cv::Mat d = boxDepth();
  d(cv::Rect(340, 280, 40, 41)).setTo(0.816f);
  d(cv::Rect(421, 280, 40, 41)).setTo(0.816f);
  GraspRect r = rectAcrossTheBox();
  RectToPoseOptions o;
  o.max_opening = 0.060;  // no opening of this stroke reaches beyond the ledges
  const RectPose rp = rectToPose(r, cam, d, 0.4, workspace(), o);
  ASSERT_TRUE(rp.pose) << toString(rp.rejection);
  // Pads reach 10 mm beyond the TCP (2 mm tolerance): at 15 and 10 mm below the top their edges (z 0.425,
  // 0.430) would hit the ledges (z 0.434); 5 mm (edge at 0.435) clears them.
  EXPECT_NEAR(rp.pose->position.z(), 0.445, 1e-7);
  EXPECT_GE(rp.pose->opening, 0.055 - 1e-9);  // and the pads clear the box itself
  EXPECT_LE(rp.pose->opening, 0.060 + 1e-9);
}

TEST(RectToPose, TheHandIsRaisedOverATallNeighbour) {
  const sim::PinholeCamera cam = topDownCamera();
  // The rectangle lies on the bare table beside the tall box.
  const cv::Mat d = tallNeighbourDepth();
  const GraspRect r = rectBesideTallNeighbour();
  RectToPoseOptions off;
  off.check_hand_clearance = false;
  const RectPose low = rectToPose(r, cam, d, 0.4, workspace(), off);
  ASSERT_TRUE(low.pose) << toString(low.rejection);
  EXPECT_NEAR(low.pose->position.z(), 0.414, 1e-7);  // table top + 14 mm
  const RectPose raised = rectToPose(r, cam, d, 0.4, workspace());
  ASSERT_TRUE(raised.pose) << toString(raised.rejection);
  // The hand's underside (53.4 mm behind the TCP) hand_clearance (6 mm) over the box top: TCP at
  // 0.50 + 0.006 − 0.0534.
  EXPECT_NEAR(raised.pose->position.z(), 0.4526, 1e-6);
  EXPECT_NEAR(raised.pose->position.x(), low.pose->position.x(), 1e-12);
  EXPECT_NEAR(raised.pose->position.y(), low.pose->position.y(), 1e-12);
}

TEST(RectToPose, MedianDepthSkipsMissingPixelsAndOutliers) {
  cv::Mat d = boxDepth();
  // Around (400, 300): the centre and eight more pixels missing, two speckles far off.
  d(cv::Rect(398, 298, 3, 3)).setTo(0.0f);
  d.at<float>(302, 402) = 0.3f;
  d.at<float>(298, 402) = std::numeric_limits<float>::quiet_NaN();
  d.at<float>(302, 398) = 1.9f;
  const auto z = robustDepth(d, 400, 300, 2);
  ASSERT_TRUE(z);
  EXPECT_NEAR(*z, 0.80, 1e-6);
  const cv::Mat empty(480, 640, CV_32FC1, cv::Scalar(0.0f));
  EXPECT_FALSE(robustDepth(empty, 400, 300, 2));
  GraspRect r;
  r.x = 400, r.y = 300, r.width = 20;
  const RectPose rp = rectToPose(r, topDownCamera(), empty, 0.4, workspace());
  EXPECT_FALSE(rp.pose);
  EXPECT_EQ(rp.rejection, PoseRejection::NoDepth);
}

TEST(RectToPose, PointsOutsideTheWorkspaceOrImageAreRejected) {
  GraspRect r;
  // Pixel (0, 0) on the table: x = 0.55 + 239.5 / 570.3 · 0.85 = 0.907 > 0.85.
  r.x = 0, r.y = 0, r.width = 20;
  RectPose rp = rectToPose(r, topDownCamera(), boxDepth(), 0.4, workspace());
  EXPECT_FALSE(rp.pose);
  EXPECT_EQ(rp.rejection, PoseRejection::OutsideWorkspace);
  r.x = 700;
  rp = rectToPose(r, topDownCamera(), boxDepth(), 0.4, workspace());
  EXPECT_EQ(rp.rejection, PoseRejection::OutsideImage);
}

TEST(DetectorInput, TableDepthOnlyForATopDownCamera) {
  sim::Frame f;
  f.camera = topDownCamera();
  f.depth = boxDepth();
  f.rgb = cv::Mat(480, 640, CV_8UC3, cv::Scalar(1, 2, 3));
  f.mask = cv::Mat(480, 640, CV_16UC1, cv::Scalar(0));
  RgbdImage in = toDetectorInput(f, 0.4);
  ASSERT_TRUE(in.table_depth);
  EXPECT_NEAR(*in.table_depth, 0.85, 1e-12);
  EXPECT_EQ(in.intrinsics.fx, 570.3);
  EXPECT_EQ(in.intrinsics.cx, 319.5);
  EXPECT_EQ(in.depth.size(), f.depth.size());
  EXPECT_TRUE(in.mask.empty());  // the sensor's part only: ground truth is detectorInputFor()'s to add
  EXPECT_TRUE(in.object_ids.empty());
  // Tilted by 30°: the table is not at one depth.
  f.camera.world_from_camera = sim::PinholeCamera::lookAt({0.1, 0.0, 1.0}, {0.55, 0.0, 0.4}, {1, 0, 0});
  EXPECT_FALSE(toDetectorInput(f, 0.4).table_depth);
}

namespace {
/// A detector that declares nothing: it must see no ground truth.
struct PlainDetector : Detector {
  std::vector<GraspRect> detect(const RgbdImage&) override { return {}; }
  std::string name() const override { return "plain"; }
};
}  // namespace

TEST(DetectorInput, OnlyADetectorThatUsesGroundTruthSeesTheMaskTheObjectsAndTheirGrasps) {
  const sim::Scene& scene = graspbench_test::cubeCameraScene();
  sim::TrialWorld world(scene);
  const int cube = graspbench_test::placeCube(world, 0.3);
  sim::WorldRenderer renderer(scene);
  std::mt19937_64 rng(1);
  const sim::Frame frame = renderer.render(world, rng);
  const int cube_id = sim::mask_id::kFirstObject + cube;
  ASSERT_GT(cv::countNonZero(frame.mask == cube_id), 100) << "the camera does not see the cube";

  registerBuiltinDetectors();
  const auto oracle = DetectorRegistry::instance().create("oracle", {});
  const auto analytic = DetectorRegistry::instance().create("analytic", {});
  const PlainDetector plain;
  for (const Detector* d : {static_cast<const Detector*>(analytic.get()), static_cast<const Detector*>(&plain)}) {
    std::vector<GroundTruthGrasp> truth(1);  // left over from an earlier frame: must be cleared
    const RgbdImage seen = detectorInputFor(*d, frame, world, 0.01, truth);
    EXPECT_TRUE(seen.mask.empty()) << d->name();
    EXPECT_TRUE(seen.object_ids.empty()) << d->name();
    EXPECT_FALSE(seen.ground_truth_grasps) << d->name();
    EXPECT_TRUE(truth.empty()) << d->name();
    EXPECT_EQ(seen.depth.size(), frame.depth.size()) << d->name();  // the sensor's part is all there
    ASSERT_TRUE(seen.table_depth) << d->name();
  }

  std::vector<GroundTruthGrasp> truth;
  const RgbdImage seen = detectorInputFor(*oracle, frame, world, 0.01, truth);
  ASSERT_EQ(seen.mask.type(), CV_16UC1);
  EXPECT_EQ(cv::countNonZero(seen.mask == cube_id), cv::countNonZero(frame.mask == cube_id));
  EXPECT_EQ(seen.object_ids, std::vector<int>{cube_id});
  ASSERT_EQ(truth.size(), 1u);
  EXPECT_EQ(truth[0].object, cube);
  ASSERT_TRUE(seen.ground_truth_grasps);
  ASSERT_EQ(seen.ground_truth_grasps->size(), 1u);
  EXPECT_EQ((*seen.ground_truth_grasps)[0].x, truth[0].rect.x);
}

// The detectors' and rectToPose's numbers without a scene (kArm7Jaws, the options' defaults) are arm7's URDF.
TEST(JawGeometry, TheFallbackWithoutASceneIsArm7sUrdf) {
  const sim::Scene& scene = graspbench_test::cubeScene();  // assets/robots/arm7/arm7.urdf
  const JawGeometry urdf = jawGeometry(scene.gripper);
  EXPECT_NEAR(urdf.max_opening, kArm7Jaws.max_opening, 1e-12);
  EXPECT_NEAR(urdf.pad_length, kArm7Jaws.pad_length, 1e-12);
  EXPECT_NEAR(urdf.pad_thickness, kArm7Jaws.pad_thickness, 1e-12);

  const RectToPoseOptions fallback;
  const RectToPoseOptions from_urdf = withGripper(fallback, scene.gripper);
  EXPECT_NEAR(from_urdf.max_opening, fallback.max_opening, 1e-12);
  EXPECT_NEAR(from_urdf.pad_thickness, fallback.pad_thickness, 1e-12);
  EXPECT_NEAR(from_urdf.pad_length, fallback.pad_length, 1e-12);
  EXPECT_NEAR(from_urdf.pad_reach, fallback.pad_reach, 1e-12);
  EXPECT_NEAR(from_urdf.min_height_above_table, fallback.min_height_above_table, 1e-12);
  EXPECT_NEAR(from_urdf.hand_standoff, fallback.hand_standoff, 1e-12);
  EXPECT_NEAR(from_urdf.hand_length, fallback.hand_length, 1e-12);
  EXPECT_NEAR(from_urdf.hand_width, fallback.hand_width, 1e-12);
  EXPECT_TRUE(from_urdf.check_hand_clearance);

  const AnalyticOptions analytic = AnalyticOptions::fromParams({}, urdf);
  EXPECT_NEAR(analytic.max_opening, AnalyticOptions{}.max_opening, 1e-12);
  EXPECT_NEAR(analytic.finger_pad, AnalyticOptions{}.finger_pad, 1e-12);
  EXPECT_NEAR(analytic.finger_clearance, AnalyticOptions{}.finger_clearance, 1e-12);
  EXPECT_NEAR(OracleOptions::fromParams({}, urdf).max_opening, OracleOptions{}.max_opening, 1e-12);
  EXPECT_NEAR(OracleOptions::fromParams({}, urdf).finger_pad, OracleOptions{}.finger_pad, 1e-12);
  EXPECT_NEAR(RandomOptions::fromParams({}, urdf).max_opening, RandomOptions{}.max_opening, 1e-12);
  EXPECT_NEAR(RandomOptions::fromParams({}, urdf).finger_pad, RandomOptions{}.finger_pad, 1e-12);
}

// The stroke comes from the scene's URDF: a 90 mm rectangle is too wide for arm7 and fits its wide copy.
TEST(RectToPose, TheScenesGripperDecidesWhatIsTooWide) {
  const std::string dir = std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/";
  const sim::Scene narrow = sim::Scene::load(dir + "wide_box_scene.yaml");
  const sim::Scene wide = sim::Scene::load(dir + "wide_gripper_scene.yaml");
  const sim::PinholeCamera cam = topDownCamera();
  GraspRect r;
  r.x = 400, r.y = 300, r.height = 10, r.angle = 0;
  r.width = 0.09 * cam.fx / 0.80;  // 90 mm at the box top's depth
  RectToPoseOptions o;
  o.reject_wider_than_stroke = true;
  o.check_pad_clearance = false;
  o.check_hand_clearance = false;
  const RectPose too_wide = rectToPose(r, cam, boxDepth(), 0.4, workspace(), withGripper(o, narrow.gripper));
  EXPECT_FALSE(too_wide.pose);
  EXPECT_EQ(too_wide.rejection, PoseRejection::WiderThanStroke);
  const RectPose fits = rectToPose(r, cam, boxDepth(), 0.4, workspace(), withGripper(o, wide.gripper));
  ASSERT_TRUE(fits.pose) << toString(fits.rejection);
  EXPECT_NEAR(fits.pose->opening, 0.09 + o.opening_margin, 1e-6);
  // withGripper() carries every gripper number over.
  const RectToPoseOptions w = withGripper(o, wide.gripper);
  EXPECT_DOUBLE_EQ(w.max_opening, 0.12);
  EXPECT_DOUBLE_EQ(w.pad_thickness, 0.008);
  EXPECT_DOUBLE_EQ(w.pad_length, 0.02);
  EXPECT_DOUBLE_EQ(w.pad_reach, 0.01);
  EXPECT_DOUBLE_EQ(w.hand_standoff, 0.0534);
}

// Speckle (single pixels 7 cm above the table, one in every 2 × 2 block, as a noisy sensor's outliers) neither
// blocks a pad nor lifts the hand once each footprint point reads the median of its 3×3 window: the pose equals
// the one on clean depth. Read pixel by pixel, the same speckle changes the grasp.
TEST(RectToPose, FootprintMediansIgnoreSpeckle) {
  const sim::PinholeCamera cam = topDownCamera();
  cv::Mat speckled = boxDepth();
  for (int v = 1; v < speckled.rows; v += 2)
    for (int u = 0; u < speckled.cols; u += 2)
      if (speckled.at<float>(v, u) > 0.84f) speckled.at<float>(v, u) = 0.78f;
  GraspRect r = rectAcrossTheBox();
  // The pads' own footprint: at 70 mm the clearance line's 3×3 window holds 3 box pixels and, with one table
  // pixel in four speckled, a median at the box's edge could go either way.
  RectToPoseOptions footprint;
  footprint.pad_side_clearance = 0;
  const RectPose clean = rectToPose(r, cam, boxDepth(), 0.4, workspace(), footprint);
  ASSERT_TRUE(clean.pose) << toString(clean.rejection);
  const RectPose robust = rectToPose(r, cam, speckled, 0.4, workspace(), footprint);
  ASSERT_TRUE(robust.pose) << toString(robust.rejection);
  EXPECT_EQ(robust.pose->opening, clean.pose->opening);
  EXPECT_LT((robust.pose->position - clean.pose->position).norm(), 1e-12);

  RectToPoseOptions single_pixels = footprint;
  single_pixels.footprint_window = 0;
  const RectPose fragile = rectToPose(r, cam, speckled, 0.4, workspace(), single_pixels);
  EXPECT_TRUE(!fragile.pose || fragile.pose->opening != clean.pose->opening ||
              (fragile.pose->position - clean.pose->position).norm() > 1e-3)
      << "single-pixel reads were not affected by the speckle";
}

namespace {
/// Two cubes placed on the table, and a 320×240 instance mask painted by hand: object 1 on a 41×41 px square
/// at (100..140, 100..140), object 0 at (200..240, 100..140), table elsewhere.
struct TwoCubes {
  sim::Scene scene = sim::Scene::load(std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/two_cubes_camera.yaml");
  sim::TrialWorld world{scene};
  cv::Mat mask{240, 320, CV_16UC1, cv::Scalar(sim::mask_id::kTable)};
  TwoCubes() {
    std::mt19937_64 rng(5);
    world.placeObjects(rng);
    mask(cv::Rect(100, 100, 41, 41)).setTo(sim::mask_id::kFirstObject + 1);
    mask(cv::Rect(200, 100, 41, 41)).setTo(sim::mask_id::kFirstObject + 0);
  }
};

GraspRect rectAt(double x, double y) {
  GraspRect r;
  r.x = x, r.y = y, r.width = 30, r.height = 12, r.angle = 0.3;
  return r;
}
}  // namespace

TEST(AimedObject, TheObjectUnderTheRectangleNotTheNearestCentreOfMass) {
  TwoCubes t;
  ASSERT_EQ(t.world.objectCount(), 2);
  // The grasp point sits on object 0's centre of mass, but the rectangle covers object 1's pixels.
  const Eigen::Vector3d at_object0 = t.world.objectPose(0).translation();
  ASSERT_EQ(nearestObject(t.world, at_object0), 0);
  EXPECT_EQ(aimedObject(t.world, t.mask, rectAt(120, 120), at_object0), 1);
  EXPECT_EQ(aimedObject(t.world, t.mask, rectAt(220, 120), at_object0), 0);
  // Half on object 1's square (x 135..165 at angle 0.3 reaches back to about x 133), none on object 0's.
  EXPECT_EQ(aimedObject(t.world, t.mask, rectAt(150, 120), at_object0), 1);
}

TEST(AimedObject, FallsBackToTheNearestCentreOfMassOffTheObjectsAndForRemovedOnes) {
  TwoCubes t;
  const Eigen::Vector3d at_object1 = t.world.objectPose(1).translation();
  const Eigen::Vector3d at_object0 = t.world.objectPose(0).translation();
  // Bare table under the rectangle, and no mask at all.
  EXPECT_EQ(aimedObject(t.world, t.mask, rectAt(20, 20), at_object1), 1);
  EXPECT_EQ(aimedObject(t.world, cv::Mat(), rectAt(120, 120), at_object0), 0);
  // Pixels of an object no longer in the world do not count; nor do pixels outside the image.
  t.world.removeObject(1);
  EXPECT_EQ(aimedObject(t.world, t.mask, rectAt(120, 120), at_object1), 0);
  EXPECT_EQ(aimedObject(t.world, t.mask, rectAt(-50, 400), at_object0), 0);
  t.world.removeObject(0);
  EXPECT_EQ(nearestObject(t.world, at_object0), -1);
}

namespace {

/// The table (depth 0.85) with a cylinder of radius `r` lying on it, its axis along the image rows 260..340
/// and under column 400: each pixel's ray is intersected with the cylinder in the camera's x–z plane.
cv::Mat lyingCylinderDepth(double r) {
  cv::Mat d(480, 640, CV_32FC1, cv::Scalar(0.85f));
  const double zc = 0.85 - r;                    // the axis's depth
  const double xc = (400 - 319.5) / 570.3 * zc;  // and its camera x
  for (int v = 260; v <= 340; ++v)
    for (int u = 330; u <= 470; ++u) {
      const double a = (u - 319.5) / 570.3;  // ray (a, ·, 1)
      const double qa = a * a + 1, qb = -2 * (a * xc + zc), qc = xc * xc + zc * zc - r * r;
      const double disc = qb * qb - 4 * qa * qc;
      if (disc < 0) continue;
      d.at<float>(v, u) = static_cast<float>((-qb - std::sqrt(disc)) / (2 * qa));
    }
  return d;
}

}  // namespace

TEST(RectToPose, ARoundTopIsGraspedAtItsWidestPart) {
  const sim::PinholeCamera cam = topDownCamera();
  constexpr double r = 0.03175;  // a 63.5 mm can lying down: top at z = 0.4635, widest at z = 0.43175
  cv::Mat d = lyingCylinderDepth(r);
  GraspRect g;
  g.x = 400, g.y = 300, g.width = 46, g.height = 12, g.angle = 0;  // across the can
  const RectPose rp = rectToPose(g, cam, d, 0.4, workspace());
  ASSERT_TRUE(rp.pose) << toString(rp.rejection);
  EXPECT_NEAR(rp.surface_point.z(), 0.4 + 2 * r, 1e-3);
  // The pads (±10 mm about the TCP) span the widest part; grasp_depth alone would put their tips 6 mm above it.
  EXPECT_NEAR(rp.pose->position.z(), 0.4 + r, 0.002);
  RectToPoseOptions fixed;
  fixed.round_top_depth = false;
  const RectPose flat = rectToPose(g, cam, d, 0.4, workspace(), fixed);
  ASSERT_TRUE(flat.pose);
  EXPECT_NEAR(flat.pose->position.z(), 0.4 + 2 * r - 0.015, 1e-3);

  // The sensor drops 3 px at each silhouette edge: the last valid pixels lie 4.5 mm inside it, the grasp a few
  // millimetres higher but still with the widest part between the pads.
  for (int v = 260; v <= 340; ++v)
    for (int u = 330; u <= 470; ++u)
      if (d.at<float>(v, u) < 0.849f && (d.at<float>(v, u - 3) > 0.849f || d.at<float>(v, u + 3) > 0.849f))
        d.at<float>(v, u) = 0.0f;
  const RectPose dropped = rectToPose(g, cam, d, 0.4, workspace());
  ASSERT_TRUE(dropped.pose);
  EXPECT_GT(dropped.pose->position.z(), 0.4 + r - 0.002);
  EXPECT_LT(dropped.pose->position.z(), 0.4 + r + 0.006);

  // Along the can's axis the top is flat (the pads would land on the can there, so only the depth is asked).
  g.angle = kPi / 2;
  EXPECT_FALSE(roundTopGraspDepth(g, cam, lyingCylinderDepth(r), rp.depth, RectToPoseOptions{}));
  g.angle = 0;
  const auto across = roundTopGraspDepth(g, cam, lyingCylinderDepth(r), rp.depth, RectToPoseOptions{});
  ASSERT_TRUE(across);
  EXPECT_NEAR(*across, r, 0.002);
}

TEST(RectToPose, TheShadowBesideARoundTopDoesNotBlockItsPads) {
  const sim::PinholeCamera cam = topDownCamera();
  constexpr double r = 0.03175;
  cv::Mat d = lyingCylinderDepth(r);
  // The projector's shadow: 12 px (18 mm) of holes on the table beyond the can's right edge, where the pads
  // come down. Read as the can's last visible surface (20-odd mm below its top) they would block the pads at
  // every depth below it.
  for (int v = 250; v <= 350; ++v)
    for (int u = 401; u < 480; ++u)
      if (d.at<float>(v, u) > 0.849f && d.at<float>(v, u - 1) < 0.849f && d.at<float>(v, u - 1) > 0.0f) {
        for (int k = 0; k < 12; ++k) d.at<float>(v, u + k) = 0.0f;
        break;
      }
  GraspRect g;
  g.x = 400, g.y = 300, g.width = 46, g.height = 12, g.angle = 0;
  const RectPose rp = rectToPose(g, cam, d, 0.4, workspace());
  ASSERT_TRUE(rp.pose) << toString(rp.rejection);
  EXPECT_NEAR(rp.pose->position.z(), 0.4 + r, 0.002);
  // A flat top's hole still reads as the surface beside it (DropoutBesideAnEdgeBlocksAPadLikeTheEdgeItself).
}

TEST(RectToPose, AFlatTopUnderSensorNoiseKeepsTheGraspDepth) {
  const sim::PinholeCamera cam = topDownCamera();
  cv::Mat d = boxDepth();
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.0015f);  // the sensor's axial σ at 0.8 m is about 1.4 mm
  for (int v = 280; v <= 320; ++v)
    for (int u = 380; u <= 420; ++u) d.at<float>(v, u) += noise(rng);
  GraspRect g;
  g.x = 400, g.y = 300, g.width = 28.515, g.height = 10, g.angle = 0;
  EXPECT_FALSE(roundTopGraspDepth(g, cam, d, 0.80, RectToPoseOptions{}));
  const RectPose rp = rectToPose(g, cam, d, 0.4, workspace());
  ASSERT_TRUE(rp.pose) << toString(rp.rejection);
  EXPECT_NEAR(rp.pose->position.z(), 0.435, 0.0015);
}

TEST(RectToPose, ATallNeighbourThatLiftsThePadsAboveTheObjectRejectsTheRectangle) {
  const sim::PinholeCamera cam = topDownCamera();
  // As in TheHandIsRaisedOverATallNeighbour: the raised TCP is at 0.4526, the pad tips at 0.4426.
  const cv::Mat d = tallNeighbourDepth();
  const GraspRect g = rectBesideTallNeighbour();
  // A 20 mm tall object under the rectangle: the pads would close 22.6 mm above it.
  cv::Mat low = d.clone();
  low(cv::Rect(390, 352, 21, 17)).setTo(0.83f);
  const RectPose blocked = rectToPose(g, cam, low, 0.4, workspace());
  EXPECT_FALSE(blocked.pose);
  EXPECT_EQ(blocked.rejection, PoseRejection::HandBlocked);
  RectToPoseOptions no_hand;
  no_hand.check_hand_clearance = false;
  EXPECT_TRUE(rectToPose(g, cam, low, 0.4, workspace(), no_hand).pose);  // without the hand check: executed low
  // A 60 mm tall one: the raised pads still reach 17.4 mm down its flanks.
  cv::Mat tall = d.clone();
  tall(cv::Rect(390, 352, 21, 17)).setTo(0.79f);
  const RectPose raised = rectToPose(g, cam, tall, 0.4, workspace());
  ASSERT_TRUE(raised.pose) << toString(raised.rejection);
  EXPECT_NEAR(raised.pose->position.z(), 0.4526, 1e-6);
  // The bare table under the rectangle (TheHandIsRaisedOverATallNeighbour): nothing was reached before the
  // raise either, so the rectangle is executed and the physics decides.
  EXPECT_TRUE(rectToPose(g, cam, d, 0.4, workspace()).pose);
}
