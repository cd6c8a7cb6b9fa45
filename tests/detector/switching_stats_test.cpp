// DSGD's switching between its branches judged on per-image outcomes, with no network: threshold calibration,
// the most significant threshold pair, the headroom of switching and the one-sided sign test
// (graspbench/detector/switching_stats.hpp, in the torch-free detector library).
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "graspbench/detector/switching_stats.hpp"

namespace graspbench {
namespace {

TEST(SwitchingStats, CalibrationJudgesEachBranchByItsPlacementCheckedGrasp) {
  auto outcome = [](double rgn_conf, bool rgn_top, bool rgn_checked, bool pgn_ok) {
    DsgdImageOutcome o;
    GraspRect g;
    g.confidence = 0.5, o.ggn = g;
    g.confidence = rgn_conf, o.rgn = g, o.rgn_correct = rgn_top, o.rgn_checked_correct = rgn_checked;
    g.confidence = 0.95, o.pgn = g, o.pgn_correct = pgn_ok, o.pgn_checked_correct = pgn_ok;
    return o;
  };
  // Six images where the RGN's top grasp is right but the check, taking a lower one, makes it wrong, and
  // the RGN is unsure there; the PGN is right. Eight where the RGN is sure and right and the PGN wrong. Judged
  // by its top grasps the RGN alone is perfect; judged as it executes (checked) it gets 8 of 14, and switching
  // to the PGN below δ_rgn gets all 14: 6 gains, no loss, p = 1/64.
  std::vector<DsgdImageOutcome> images;
  for (int i = 0; i < 6; ++i) images.push_back(outcome(0.6, true, false, true));
  for (int i = 0; i < 8; ++i) images.push_back(outcome(0.97, true, true, false));
  const DsgdThresholdChoice c = calibrateDsgdThresholds(images);
  EXPECT_TRUE(c.switching);
  EXPECT_EQ(c.best_branch, "rgn");
  EXPECT_DOUBLE_EQ(c.best_branch_accuracy, 8.0 / 14);
  EXPECT_DOUBLE_EQ(c.accuracy, 1.0);
  EXPECT_EQ(c.switching_gains, 6);
  EXPECT_EQ(c.switching_losses, 0);
  EXPECT_GE(c.rgn_threshold, 0.6);
  EXPECT_LT(c.rgn_threshold, 0.97);
  EXPECT_LT(c.pgn_threshold, 0.95);
  // Without checked verdicts the top grasps count, and the RGN alone is kept.
  for (auto& o : images) o.rgn_checked_correct.reset(), o.pgn_checked_correct.reset();
  const DsgdThresholdChoice top = calibrateDsgdThresholds(images);
  EXPECT_FALSE(top.switching);
  EXPECT_EQ(top.best_branch, "rgn");
  EXPECT_DOUBLE_EQ(top.accuracy, 1.0);
}

TEST(SwitchingStats, ABranchIsJudgedByTheGraspItWouldExecute) {
  DsgdImageOutcome o;
  o.rgn_correct = true, o.pgn_correct = false, o.ggn_correct = true;
  EXPECT_TRUE(branchCorrectAsExecuted(o, "rgn"));  // not checked: the top grasp's verdict
  EXPECT_FALSE(branchCorrectAsExecuted(o, "pgn"));
  o.rgn_checked_correct = false, o.pgn_checked_correct = true, o.ggn_checked_correct = true;
  EXPECT_FALSE(branchCorrectAsExecuted(o, "rgn"));  // checked: the checked grasp's
  EXPECT_TRUE(branchCorrectAsExecuted(o, "pgn"));
  EXPECT_TRUE(branchCorrectAsExecuted(o, "ggn"));
  EXPECT_FALSE(branchCorrectAsExecuted(o, ""));
}

TEST(SwitchingStats, TheMostSignificantPairIsNotTheMostAccurateOne) {
  auto outcome = [](double rgn_conf, bool rgn_ok, bool pgn_ok) {
    DsgdImageOutcome o;
    GraspRect g;
    g.confidence = 0.5, o.ggn = g, o.ggn_correct = false;
    g.confidence = rgn_conf, o.rgn = g, o.rgn_correct = rgn_ok;
    g.confidence = 0.99, o.pgn = g, o.pgn_correct = pgn_ok;
    return o;
  };
  // 10 images where the RGN is sure and right and the PGN wrong; 5 at ρ_r 0.5 where only the PGN is right;
  // 7 at ρ_r 0.7, 4 where only the PGN is right and 3 where only the RGN is. Switching below 0.7 to 0.99 gains
  // 9 and loses 3 (p = 299/4096, the most accurate pair); below 0.5 to 0.7 it gains 5 and loses none (p = 1/32).
  std::vector<DsgdImageOutcome> images;
  for (int i = 0; i < 10; ++i) images.push_back(outcome(0.99, true, false));
  for (int i = 0; i < 5; ++i) images.push_back(outcome(0.5, false, true));
  for (int i = 0; i < 4; ++i) images.push_back(outcome(0.7, false, true));
  for (int i = 0; i < 3; ++i) images.push_back(outcome(0.7, true, false));
  const DsgdThresholdChoice accurate = calibrateDsgdThresholds(images);
  EXPECT_EQ(accurate.switching_gains, 9);
  EXPECT_EQ(accurate.switching_losses, 3);
  EXPECT_FALSE(accurate.switching);
  const DsgdThresholdChoice c = mostSignificantSwitching(images);
  EXPECT_EQ(c.best_branch, "rgn");
  EXPECT_DOUBLE_EQ(c.best_branch_accuracy, 13.0 / 22);
  EXPECT_EQ(c.switching_gains, 5);
  EXPECT_EQ(c.switching_losses, 0);
  EXPECT_NEAR(c.sign_test_p, 1.0 / 32, 1e-12);
  EXPECT_TRUE(c.switching);
  EXPECT_NEAR(c.rgn_threshold, 0.69, 1e-9);  // of [0.5, 0.7), the nearest to the paper's 0.95 / 0.90
  EXPECT_NEAR(c.pgn_threshold, 0.90, 1e-9);
  EXPECT_DOUBLE_EQ(c.accuracy, 18.0 / 22);
  // The one image the PGN wins sits above two it loses, so every pair that gains it loses more (1 gained, 2
  // lost at best; p = 7/8 there, below 1, but it is a loss): the branch alone, p = 1.
  const DsgdThresholdChoice none = mostSignificantSwitching(
      {outcome(0.97, true, false), outcome(0.2, false, true), outcome(0.1, true, false), outcome(0.1, true, false)});
  EXPECT_EQ(none.switching_gains, 0);
  EXPECT_DOUBLE_EQ(none.sign_test_p, 1.0);
  EXPECT_FALSE(none.switching);
  EXPECT_DOUBLE_EQ(none.rgn_threshold, 0.0);
  EXPECT_THROW(mostSignificantSwitching(images, 0.0), std::invalid_argument);
  EXPECT_THROW(mostSignificantSwitching(images, 0.01, -0.1), std::invalid_argument);
}

TEST(SwitchingStats, HeadroomCountsTheBestBranchsMissesThatAnotherBranchGetsRight) {
  auto outcome = [](bool rgn, bool pgn, bool ggn) {
    DsgdImageOutcome o;
    o.rgn_correct = o.pgn_correct = o.ggn_correct = true;  // the top grasps; the checked verdicts decide
    o.rgn_checked_correct = rgn, o.pgn_checked_correct = pgn, o.ggn_checked_correct = ggn;
    return o;
  };
  // RGN wrong on 4 images: the PGN right on one, the GGN on one, both on one, neither on one.
  const std::vector<DsgdImageOutcome> images = {outcome(true, false, false), outcome(true, true, true),
                                                outcome(false, true, false), outcome(false, false, true),
                                                outcome(false, true, true),  outcome(false, false, false)};
  const SwitchingHeadroom rgn = switchingHeadroom(images, "rgn");
  EXPECT_EQ(rgn.misses, 4);
  EXPECT_EQ(rgn.recoverable, 3);
  const SwitchingHeadroom pgn = switchingHeadroom(images, "pgn");
  EXPECT_EQ(pgn.misses, 3);       // images 0, 3, 5
  EXPECT_EQ(pgn.recoverable, 2);  // the RGN on 0, the GGN on 3
  EXPECT_EQ(switchingHeadroom({}, "ggn").misses, 0);
  EXPECT_THROW(switchingHeadroom(images, "dsgd"), std::invalid_argument);
}

TEST(SwitchingStats, OneSidedSignTest) {
  EXPECT_DOUBLE_EQ(oneSidedSignTestP(0, 0), 1.0);
  EXPECT_NEAR(oneSidedSignTestP(5, 0), 1.0 / 32, 1e-12);
  EXPECT_NEAR(oneSidedSignTestP(1, 1), 0.75, 1e-12);         // P(X >= 1), X ~ B(2, 1/2)
  EXPECT_NEAR(oneSidedSignTestP(9, 1), 11.0 / 1024, 1e-12);  // (1 + 10) / 2^10
  EXPECT_NEAR(oneSidedSignTestP(0, 4), 1.0, 1e-12);
  EXPECT_THROW(oneSidedSignTestP(-1, 2), std::invalid_argument);
}

}  // namespace
}  // namespace graspbench
