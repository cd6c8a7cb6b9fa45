// Confidence-switched selection (paper Sec. IV-E): RGN if > δ_rgn, else PGN if > δ_pgn, else GGN.
#include <gtest/gtest.h>

#include "graspbench/detector/dsgd.hpp"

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
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.99}), ranked("pgn", {0.99}), ranked("rgn", {0.96, 0.5}), 0.95, 0.90), "rgn");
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
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.5}), ranked("pgn", {0.9000001}), ranked("rgn", {0.95}), 0.95, 0.90), "pgn");
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.5}), ranked("pgn", {0.90}), ranked("rgn", {0.9500001}), 0.95, 0.90), "rgn");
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
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.3}), ranked("pgn", {0.5, 0.99}), ranked("rgn", {0.5, 0.99}), 0.95, 0.90), "ggn");
}

TEST(DsgdSelection, EmptyBranches) {
  EXPECT_EQ(selectDsgdBranch({}, {}, {}, 0.95, 0.90), "");
  EXPECT_EQ(selectDsgdBranch({}, ranked("pgn", {0.3}), ranked("rgn", {0.4}), 0.95, 0.90), "rgn");
  EXPECT_EQ(selectDsgdBranch(ranked("ggn", {0.3}), {}, {}, 0.95, 0.90), "ggn");
}

}  // namespace
}  // namespace graspbench
