// Selection thresholds on a grid: calibrateDsgdThresholds, mostSignificantSwitching, and the line that
// reports a choice. docs/training.md says why switching must pass a sign test.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "graspbench/detector/dsgd.hpp"
#include "graspbench/detector/switching_stats.hpp"

namespace graspbench {

namespace {
void checkGridArguments(const char* where, double step, double significance) {
  if (!(step > 0 && step <= 1))
    throw std::invalid_argument(std::string(where) + ": step: expected in (0, 1], got " + std::to_string(step));
  if (!(significance >= 0 && significance <= 1))
    throw std::invalid_argument(std::string(where) + ": significance: expected in [0, 1], got " +
                                std::to_string(significance));
}

/// The paper's switching rule (selectDsgdBranch) on each image's top grasps, scored as each branch would execute,
/// for any threshold pair; and the best branch alone as the pair that always selects it.
class SwitchingGrid {
 public:
  struct Single {
    const char* name;
    double dr, dp;
  };

  explicit SwitchingGrid(const std::vector<DsgdImageOutcome>& images) : images_(images) {
    // Each image's top grasps as the one-element lists selectDsgdBranch takes, built once for the whole grid.
    auto one = [](const std::optional<GraspRect>& g) {
      return g ? std::vector<GraspRect>{*g} : std::vector<GraspRect>{};
    };
    for (const auto& o : images) tops_.push_back({one(o.ggn), one(o.pgn), one(o.rgn)});
  }

  bool right(std::size_t k, double dr, double dp) const {
    const std::string b = selectDsgdBranch(tops_[k].ggn, tops_[k].pgn, tops_[k].rgn, dr, dp);
    return branchCorrectAsExecuted(images_[k], b);
  }

  double accuracy(double dr, double dp) const {
    std::size_t correct = 0;
    for (std::size_t k = 0; k < images_.size(); ++k) correct += right(k, dr, dp);
    return images_.empty() ? 0.0 : double(correct) / double(images_.size());
  }

  /// The most accurate branch alone, as thresholds: RGN whenever it proposes a grasp, PGN whenever it does, or
  /// the GGN. Ties prefer the RGN, then the PGN.
  Single bestSingle() const {
    const double paper_pgn = DsgdConfig{}.pgn_threshold;
    const Single singles[] = {{"rgn", 0.0, paper_pgn}, {"pgn", 1.0, 0.0}, {"ggn", 1.0, 1.0}};
    Single best = singles[0];
    for (const Single& c : singles)
      if (accuracy(c.dr, c.dp) > accuracy(best.dr, best.dp) + 1e-12) best = c;
    return best;
  }

  /// Per image, whether `single` is right: the baseline gainsAndLosses compares with.
  std::vector<char> verdicts(const Single& single) const {
    std::vector<char> v(images_.size());
    for (std::size_t k = 0; k < images_.size(); ++k) v[k] = right(k, single.dr, single.dp);
    return v;
  }

  /// Images the pair gets right and the baseline (verdicts()) wrong, and the reverse.
  std::pair<int, int> gainsAndLosses(double dr, double dp, const std::vector<char>& baseline) const {
    int gains = 0, losses = 0;
    for (std::size_t k = 0; k < images_.size(); ++k) {
      const bool s = right(k, dr, dp), b = baseline[k];
      gains += s && !b, losses += b && !s;
    }
    return {gains, losses};
  }

 private:
  struct Tops {
    std::vector<GraspRect> ggn, pgn, rgn;
  };
  const std::vector<DsgdImageOutcome>& images_;
  std::vector<Tops> tops_;
};

/// Every pair of a grid of `step` over [0, 1], in order (δ_rgn outer).
template <typename Visit>
void forEachThresholdPair(double step, Visit visit) {
  const int n = int(std::floor(1.0 / step + 1e-9));
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) visit(std::min(1.0, i * step), std::min(1.0, j * step));
}

double distanceToThePapersPair(double dr, double dp) {
  const DsgdConfig paper;
  return std::abs(dr - paper.rgn_threshold) + std::abs(dp - paper.pgn_threshold);
}
}  // namespace

DsgdThresholdChoice calibrateDsgdThresholds(const std::vector<DsgdImageOutcome>& images, double step,
                                            double significance) {
  checkGridArguments("calibrateDsgdThresholds", step, significance);
  const SwitchingGrid grid(images);
  const DsgdConfig paper;
  DsgdThresholdChoice best;
  best.images = images.size();
  best.paper_accuracy = best.accuracy = grid.accuracy(paper.rgn_threshold, paper.pgn_threshold);
  best.rgn_threshold = paper.rgn_threshold, best.pgn_threshold = paper.pgn_threshold;
  double best_distance = 0;
  forEachThresholdPair(step, [&](double dr, double dp) {
    const double a = grid.accuracy(dr, dp);
    const double distance = distanceToThePapersPair(dr, dp);
    if (a > best.accuracy + 1e-12 || (std::abs(a - best.accuracy) <= 1e-12 && distance < best_distance - 1e-12)) {
      best.accuracy = a, best.rgn_threshold = dr, best.pgn_threshold = dp, best_distance = distance;
    }
  });
  best.switching_accuracy = best.accuracy;

  const SwitchingGrid::Single single = grid.bestSingle();
  best.best_branch = single.name;
  best.best_branch_accuracy = grid.accuracy(single.dr, single.dp);
  // Switching is kept only when it beats that branch on significantly more images than it loses (one-sided sign
  // test): on a few hundred images the best grid point is otherwise mostly noise, and a noisy switch away from
  // the strongest branch costs more on new objects than it gains (docs/training.md).
  std::tie(best.switching_gains, best.switching_losses) =
      grid.gainsAndLosses(best.rgn_threshold, best.pgn_threshold, grid.verdicts(single));
  best.sign_test_p = oneSidedSignTestP(best.switching_gains, best.switching_losses);
  best.switching = best.sign_test_p < significance;
  if (!best.switching) {
    best.rgn_threshold = single.dr, best.pgn_threshold = single.dp;
    best.accuracy = best.best_branch_accuracy;
  }
  return best;
}

DsgdThresholdChoice mostSignificantSwitching(const std::vector<DsgdImageOutcome>& images, double step,
                                             double significance) {
  checkGridArguments("mostSignificantSwitching", step, significance);
  const SwitchingGrid grid(images);
  const SwitchingGrid::Single single = grid.bestSingle();
  const DsgdConfig paper;
  DsgdThresholdChoice best;
  best.images = images.size();
  best.paper_accuracy = grid.accuracy(paper.rgn_threshold, paper.pgn_threshold);
  best.best_branch = single.name;
  best.best_branch_accuracy = grid.accuracy(single.dr, single.dp);
  best.rgn_threshold = single.dr, best.pgn_threshold = single.dp;  // no pair differs from the branch: p = 1
  double best_distance = distanceToThePapersPair(single.dr, single.dp);
  const std::vector<char> baseline = grid.verdicts(single);
  forEachThresholdPair(step, [&](double dr, double dp) {
    const auto [gains, losses] = grid.gainsAndLosses(dr, dp, baseline);
    const double p = oneSidedSignTestP(gains, losses), distance = distanceToThePapersPair(dr, dp);
    const int net = gains - losses, best_net = best.switching_gains - best.switching_losses;
    // Only a pair that gains more images than it loses can show switching earns its keep; where none does,
    // the branch alone stays the answer.
    const bool better = net > 0 && (p < best.sign_test_p - 1e-12 ||
                                    (std::abs(p - best.sign_test_p) <= 1e-12 &&
                                     (net > best_net || (net == best_net && distance < best_distance - 1e-12))));
    if (better) {
      best.sign_test_p = p, best.switching_gains = gains, best.switching_losses = losses;
      best.rgn_threshold = dr, best.pgn_threshold = dp, best_distance = distance;
    }
  });
  best.accuracy = best.switching_accuracy = grid.accuracy(best.rgn_threshold, best.pgn_threshold);
  best.switching = best.sign_test_p < significance;
  return best;
}

std::string describeDsgdThresholdChoice(const DsgdThresholdChoice& c) {
  char line[512];
  std::snprintf(
      line, sizeof line,
      "selection thresholds: rgn %.2f, pgn %.2f (dsgd %.1f%%). Best switching %.1f%% (%.1f%% with the paper's "
      "0.95 / 0.90), %s alone %.1f%%: switching right on %d images where the %s is wrong and wrong on %d, "
      "sign test p = %.3f, %s",
      c.rgn_threshold, c.pgn_threshold, 100 * c.accuracy, 100 * c.switching_accuracy, 100 * c.paper_accuracy,
      c.best_branch.c_str(), 100 * c.best_branch_accuracy, c.switching_gains, c.best_branch.c_str(), c.switching_losses,
      c.sign_test_p, c.switching ? "switching kept" : ("not significant, so the " + c.best_branch + " alone").c_str());
  return line;
}

}  // namespace graspbench
