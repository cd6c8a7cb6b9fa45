// Confidence-switched selection (paper Sec. IV-E): RGN if > δ_rgn, else PGN if > δ_pgn, else GGN.
#include <gtest/gtest.h>

#include "graspbench/detector/dsgd.hpp"

#include <opencv2/imgproc.hpp>

namespace graspbench {
namespace {

std::vector<GraspRect> ranked(const std::string& branch, std::vector<double> conf) {
  std::vector<GraspRect> out;
  for (double c : conf) {
    GraspRect g;
    g.confidence = c;
    g.branch = branch;
    out.push_back(g);
  }
  return out;
}

TEST(DsgdSelection, RegionGraspWinsAboveItsThreshold) {
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.99}), ranked("pgn", {0.99}), ranked("rgn", {0.96, 0.5}), 0.95, 0.90),
            "rgn");
}

TEST(DsgdSelection, PixelGraspWhenRegionIsNotConfidentEnough) {
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.99}), ranked("pgn", {0.91}), ranked("rgn", {0.94}), 0.95, 0.90), "pgn");
}

TEST(DsgdSelection, GlobalGraspWhenNeitherLocalBranchIsConfident) {
  // GGN is selected even when its own confidence is lower than the others'.
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.2}), ranked("pgn", {0.89}), ranked("rgn", {0.94}), 0.95, 0.90), "ggn");
}

TEST(DsgdSelection, ThresholdsAreStrict) {
  // Exactly at the threshold does not "exceed" it.
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.5}), ranked("pgn", {0.90}), ranked("rgn", {0.95}), 0.95, 0.90), "ggn");
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.5}), ranked("pgn", {0.9000001}), ranked("rgn", {0.95}), 0.95, 0.90),
            "pgn");
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.5}), ranked("pgn", {0.90}), ranked("rgn", {0.9500001}), 0.95, 0.90),
            "rgn");
}

TEST(DsgdSelection, ThresholdsAreOptions) {
  // With δ_rgn = 0.5 a 0.6 region grasp wins; with δ_pgn = 0 any pixel grasp beats the global one.
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.9}), ranked("pgn", {0.99}), ranked("rgn", {0.6}), 0.5, 0.90), "rgn");
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.9}), ranked("pgn", {0.01}), ranked("rgn", {0.6}), 0.95, 0.0), "pgn");
  // δ = 1 can never be exceeded.
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.1}), ranked("pgn", {1.0}), ranked("rgn", {1.0}), 1.0, 1.0), "ggn");
}

TEST(DsgdSelection, OnlyTheBestCandidateOfEachBranchCounts) {
  // Lists are ranked; a confident second entry does not change the decision.
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.3}), ranked("pgn", {0.5, 0.99}), ranked("rgn", {0.5, 0.99}), 0.95, 0.90),
            "ggn");
}

TEST(DsgdSelection, EmptyBranches) {
  EXPECT_EQ(selectDsgdBranch({}, {}, {}, 0.95, 0.90), "");
  EXPECT_EQ(selectDsgdBranch({}, ranked("pgn", {0.3}), ranked("rgn", {0.4}), 0.95, 0.90), "rgn");
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.3}), {}, {}, 0.95, 0.90), "ggn");
}

// A 240 × 24 px bar lying along x at (320, 240) and a 60 px square at (120, 120): the mask placementCheckedRank reads.
ObjectRegions barAndSquare() {
  cv::Mat mask(480, 640, CV_8U, cv::Scalar(0));
  cv::rectangle(mask, cv::Rect(200, 228, 240, 24), cv::Scalar(255), cv::FILLED);
  cv::rectangle(mask, cv::Rect(90, 90, 60, 60), cv::Scalar(255), cv::FILLED);
  return ObjectRegions(mask);
}

GraspRect at(double x, double y, double confidence) {
  GraspRect g;
  g.x = x, g.y = y, g.width = 30, g.height = 15, g.confidence = confidence, g.branch = "rgn";
  return g;
}

TEST(DsgdPlacementCheck, PassesOverGraspsNearAnElongatedObjectsTip) {
  const ObjectRegions regions = barAndSquare();
  DsgdOptions o;  // defaults: 5 candidates, elongation >= 3, end offset > 0.6 fails
  // The bar reaches 120 px from its middle: x = 430 is at 0.92 of it, x = 400 at 0.67, x = 380 at 0.51, x = 210
  // at 0.92.
  EXPECT_EQ(placementCheckedRank({at(430, 240, 0.99), at(210, 240, 0.98), at(400, 240, 0.97), at(380, 240, 0.96)},
                                 regions, o),
            3);
  // The first that passes wins, even if a later one is nearer the middle.
  EXPECT_EQ(placementCheckedRank({at(380, 240, 0.99), at(320, 240, 0.98)}, regions, o), 0);
  // The square is not elongated: its corner passes.
  EXPECT_EQ(placementCheckedRank({at(430, 240, 0.99), at(148, 148, 0.9)}, regions, o), 1);
  // A centre on no object passes (the check knows nothing there).
  EXPECT_EQ(placementCheckedRank({at(430, 240, 0.99), at(600, 60, 0.5)}, regions, o), 1);
}

TEST(DsgdPlacementCheck, KeepsTheBestWhenNoneOfItsCandidatesPass) {
  const ObjectRegions regions = barAndSquare();
  DsgdOptions o;
  o.placement_candidates = 2;  // the passing third grasp is out of reach
  EXPECT_EQ(placementCheckedRank({at(430, 240, 0.99), at(210, 240, 0.98), at(320, 240, 0.97)}, regions, o), 0);
  EXPECT_EQ(placementCheckedRank({}, regions, o), 0);
  o.placement_candidates = 0;  // off
  EXPECT_EQ(placementCheckedRank({at(430, 240, 0.99), at(320, 240, 0.98)}, regions, o), 0);
}

TEST(DsgdPlacementCheck, ThresholdsAreOptions) {
  const ObjectRegions regions = barAndSquare();
  const std::vector<GraspRect> grasps{at(380, 240, 0.99), at(320, 240, 0.98)};  // 0.51 and 0.0 along the bar
  DsgdOptions o;
  EXPECT_EQ(placementCheckedRank(grasps, regions, o), 0);
  o.placement_max_end_offset = 0.5;
  EXPECT_EQ(placementCheckedRank(grasps, regions, o), 1);
  o.placement_min_elongation = 20;  // the bar (elongation 10) no longer counts as elongated
  EXPECT_EQ(placementCheckedRank(grasps, regions, o), 0);
}

TEST(DsgdPlacementCheck, EveryBranchIsCheckedAndTheSelectionFollowsItsBranch) {
  const ObjectRegions regions = barAndSquare();
  DsgdResult r;
  r.rgn = {at(430, 240, 0.99), at(320, 240, 0.98)};  // the bar's tip, then its middle: the check takes 1
  r.pgn = {at(210, 240, 0.9), at(400, 240, 0.8), at(148, 148, 0.7)};  // tip, tip (0.67), the square: 2
  r.ggn = {at(320, 240, 0.5)};                                        // the middle: 0
  r.selected_branch = "pgn";
  r.selected = r.pgn.front();
  applyPlacementCheck(r, regions, DsgdOptions{});
  EXPECT_EQ(r.rgn_checked_rank, 1);
  EXPECT_EQ(r.pgn_checked_rank, 2);
  EXPECT_EQ(r.ggn_checked_rank, 0);
  EXPECT_EQ(r.selected_rank, 2);
  EXPECT_EQ(r.selected.x, 148);
  // Nothing selected: the branches are still checked, and nothing is re-pointed.
  DsgdResult none;
  none.rgn = r.rgn;
  applyPlacementCheck(none, regions, DsgdOptions{});
  EXPECT_EQ(none.rgn_checked_rank, 1);
  EXPECT_EQ(none.selected_rank, 0);
  EXPECT_TRUE(none.selected_branch.empty());
}

TEST(DsgdRankedGrasps, SelectionFirstThenTheRestByConfidenceEachOnce) {
  DsgdResult r;
  r.rgn = {at(1, 0, 0.9), at(2, 0, 0.8), at(3, 0, 0.7)};
  r.pgn = ranked("pgn", {0.85, 0.2});
  r.ggn = ranked("ggn", {0.95});
  r.selected_branch = "rgn";
  r.selected_rank = 1;  // the placement check took the RGN's second grasp
  r.selected = r.rgn[1];
  const auto out = rankedDsgdGrasps(r);
  ASSERT_EQ(out.size(), 6u);
  EXPECT_EQ(out[0].x, 2);
  EXPECT_EQ(out[0].confidence, 0.8);
  const std::vector<double> rest{0.95, 0.9, 0.85, 0.7, 0.2};
  for (size_t i = 0; i < rest.size(); ++i) EXPECT_EQ(out[i + 1].confidence, rest[i]) << i;
  r.selected_branch.clear();
  EXPECT_EQ(rankedDsgdGrasps(r).size(), 6u);  // nothing selected: everything by confidence
}

TEST(DsgdPlacementCheck, OptionsFromDetectorParams) {
  DetectorConfig c;
  c.params = {{"placement_candidates", "3"},
              {"placement_min_elongation", "2.5"},
              {"placement_max_end_offset", "0.6"},
              {"placement_min_height", "0.01"}};
  const DsgdOptions o = dsgdOptionsFromParams(c);
  EXPECT_EQ(o.placement_candidates, 3);
  EXPECT_EQ(o.placement_min_elongation, 2.5);
  EXPECT_EQ(o.placement_max_end_offset, 0.6);
  EXPECT_EQ(o.placement_min_height, 0.01);
  c.params = {{"placement_min_elongation", "0.5"}};
  try {
    dsgdOptionsFromParams(c);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("placement_min_elongation"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspbench
