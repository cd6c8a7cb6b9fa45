// Switching statistics over per-image verdicts: each branch as it would execute, the headroom switching
// could win over one branch, and the one-sided sign test.
#include "graspbench/detector/switching_stats.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

namespace graspbench {

bool branchCorrectAsExecuted(const DsgdImageOutcome& o, const std::string& branch) {
  if (branch == "rgn") return o.rgn_checked_correct.value_or(o.rgn_correct);
  if (branch == "pgn") return o.pgn_checked_correct.value_or(o.pgn_correct);
  if (branch == "ggn") return o.ggn_checked_correct.value_or(o.ggn_correct);
  return false;  // "": nothing proposed
}

SwitchingHeadroom switchingHeadroom(const std::vector<DsgdImageOutcome>& images, const std::string& branch) {
  const std::string names[] = {"rgn", "pgn", "ggn"};
  if (std::find(std::begin(names), std::end(names), branch) == std::end(names))
    throw std::invalid_argument("switchingHeadroom: branch: expected rgn, pgn or ggn, got '" + branch + "'");
  SwitchingHeadroom h;
  for (const auto& o : images) {
    if (branchCorrectAsExecuted(o, branch)) continue;
    ++h.misses;
    h.recoverable += std::any_of(std::begin(names), std::end(names), [&](const std::string& other) {
      return other != branch && branchCorrectAsExecuted(o, other);
    });
  }
  return h;
}

double oneSidedSignTestP(int gains, int losses) {
  if (gains < 0 || losses < 0)
    throw std::invalid_argument("oneSidedSignTestP: expected counts >= 0, got " + std::to_string(gains) + " and " +
                                std::to_string(losses));
  const int trials = gains + losses;
  if (trials == 0) return 1.0;
  double p = 0.0;  // P(X >= gains) for X ~ Binomial(trials, 1/2)
  for (int x = gains; x <= trials; ++x)
    p += std::exp(std::lgamma(trials + 1.0) - std::lgamma(x + 1.0) - std::lgamma(trials - x + 1.0) -
                  trials * std::log(2.0));
  return std::min(1.0, p);
}

}  // namespace graspbench
