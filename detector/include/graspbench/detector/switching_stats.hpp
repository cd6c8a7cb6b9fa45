#pragma once
// What switching between DSGD's branches earns on a set of images, judged from per-image verdicts alone
// (DsgdImageOutcome, as evaluateDsgd records them): the selection thresholds chosen on a grid, the most
// significant pair as an upper bound, the headroom over one branch and the sign test behind both. Pure
// statistics: torch-free, in graspbench_detector, so analyses of saved verdicts need no libtorch.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "graspbench/detector/grasp_rect.hpp"

namespace graspbench {

/// What one image got from each branch: the top grasp of every branch (unset when the branch proposed
/// none) and whether it matches a positive rectangle, and the switched selection.
struct DsgdImageOutcome {
  std::string id;  ///< Sample id of the dataset.
  std::optional<GraspRect> ggn, pgn, rgn;
  bool ggn_correct = false, pgn_correct = false, rgn_correct = false, dsgd_correct = false;
  /// Whether each branch alone is right with the placement check (its DsgdResult::*_checked_rank grasp); unset
  /// where the image was not checked (no intrinsics, or the check off), and then the top grasp's verdict holds.
  std::optional<bool> ggn_checked_correct, pgn_checked_correct, rgn_checked_correct;
  std::string selected_branch;  ///< "rgn", "pgn", "ggn" or "" (nothing proposed).
  int selected_rank = 0;        ///< DsgdResult::selected_rank: > 0 where the placement check passed over grasps.
  std::size_t positives = 0;    ///< Positive rectangles of the image.
  /// Every grasp a branch proposed, best first, and whether it matches a positive: what an analysis of the
  /// selection needs beyond the top grasps (`eval --per-image` writes them).
  struct Candidate {
    GraspRect grasp;
    bool correct = false;
  };
  std::vector<Candidate> ggn_candidates, pgn_candidates, rgn_candidates;
};

/// Selection thresholds chosen on a set of images.
struct DsgdThresholdChoice {
  double rgn_threshold = 0.95, pgn_threshold = 0.90;
  double accuracy = 0;            ///< DSGD accuracy on the images with the chosen thresholds, in [0, 1].
  double paper_accuracy = 0;      ///< The same with the paper's 0.95 / 0.90.
  double switching_accuracy = 0;  ///< The best grid pair's accuracy (whether or not it was kept).
  std::string best_branch;        ///< "rgn", "pgn" or "ggn": the most accurate branch alone (ties: rgn, pgn).
  double best_branch_accuracy = 0;
  /// Images the best grid pair gets right and the best branch alone wrong, and the reverse.
  int switching_gains = 0, switching_losses = 0;
  double sign_test_p = 1;  ///< One-sided sign test of gains against losses.
  bool switching = false;  ///< The best grid pair was kept (p < significance); else the best branch alone.
  std::size_t images = 0;
};

/// Chooses δ_rgn, δ_pgn on `images` (each branch's top grasp and verdict, as evaluateDsgd records them; a
/// branch's placement-checked verdict where the image has one, since that is the grasp it would execute), in
/// two steps. First the pair on a grid of `step` over [0, 1] that maximises the switched selection's
/// accuracy; among equally good pairs the one nearest (L1) to the paper's (0.95, 0.90). Then that pair is
/// compared with the most accurate branch alone, image by image: it is kept only when a one-sided sign test
/// of the images it gains against those it loses gives p < `significance`; otherwise the thresholds select
/// that branch (RGN: δ_rgn = 0 and δ_pgn = 0.90; PGN: 1 and 0; GGN: 1 and 1). The selection rule is
/// selectDsgdBranch's. Throws std::invalid_argument for a step outside (0, 1] or a significance outside [0, 1].
DsgdThresholdChoice calibrateDsgdThresholds(const std::vector<DsgdImageOutcome>& images, double step = 0.01,
                                            double significance = 0.05);

/// The threshold pair on a grid of `step` over [0, 1] whose switched selection beats the best branch alone
/// (as calibrateDsgdThresholds picks that branch) most significantly on `images` themselves: of the pairs that
/// gain more images than they lose, the smallest one-sided sign-test p, ties broken by the larger net gain, then
/// by nearness to the paper's pair; the branch alone (p = 1) where no pair gains more than it loses. Chosen on
/// the images it is scored on, so it bounds from above what any calibration of the paper's switching could show
/// there; it is not a calibration. Fills every field of DsgdThresholdChoice, with `switching` true when that p is
/// below `significance`. Throws std::invalid_argument as calibrateDsgdThresholds does.
DsgdThresholdChoice mostSignificantSwitching(const std::vector<DsgdImageOutcome>& images, double step = 0.01,
                                             double significance = 0.05);

/// Whether `branch` ("rgn", "pgn", "ggn") alone is right on the image as it would execute: its placement-checked
/// grasp's verdict where the image was checked, else its top grasp's. False for "" (nothing proposed).
bool branchCorrectAsExecuted(const DsgdImageOutcome& outcome, const std::string& branch);

/// What any switching could gain over one branch alone, on a set of images: the images where `branch`, as it would
/// execute (branchCorrectAsExecuted), is wrong, and how many of those some other branch gets right. A selection
/// that always picked a right branch where there is one would gain `recoverable` images and lose none; no rule
/// that chooses between the branches' grasps as they would execute can do better.
struct SwitchingHeadroom {
  int misses = 0;       ///< Images where `branch` alone is wrong.
  int recoverable = 0;  ///< Of those, the images where another branch alone is right.
};

/// SwitchingHeadroom of `branch` ("rgn", "pgn" or "ggn") on `images`. Throws std::invalid_argument for another
/// branch name.
SwitchingHeadroom switchingHeadroom(const std::vector<DsgdImageOutcome>& images, const std::string& branch);

/// One-sided sign test: P(X >= gains) for X ~ Binomial(gains + losses, 1/2), the chance of gaining at least this
/// many of the images that differ if gains and losses were equally likely; 1 when none differ. Throws
/// std::invalid_argument for a negative count.
double oneSidedSignTestP(int gains, int losses);

/// One line saying what the calibration chose and why (thresholds, accuracies, sign test).
std::string describeDsgdThresholdChoice(const DsgdThresholdChoice& choice);

}  // namespace graspbench
