#pragma once
// Statistics of success rates: the Wilson score interval for reports and the one-sided tests of the CI
// regression gate (`graspbench check`).

#include <string>
#include <utility>
#include <vector>

namespace graspbench::trials {

/// Wilson score interval [low, high] for `successes` out of `trials` at normal quantile z (1.959964 for 95%).
/// Returns [0, 1] when trials == 0. Throws std::invalid_argument unless 0 <= successes <= trials.
std::pair<double, double> wilsonInterval(int successes, int trials, double z = 1.959963984540054);

/// Standard normal cumulative distribution Φ(x).
double normalCdf(double x);

/// P(K <= k) for K ~ Binomial(n, p), summed exactly in log space.
double binomialCdf(int k, int n, double p);

/// The pooled two-proportion z statistic of s1/n1 against s2/n2: z = (p1 − p2) / sqrt(p̂(1 − p̂)(1/n1 + 1/n2)),
/// p̂ = (s1 + s2) / (n1 + n2); 0 when p̂ is 0 or 1 (both runs agree exactly). Throws std::invalid_argument for
/// counts outside 0 <= s <= n or an empty run.
double twoProportionZ(int s1, int n1, int s2, int n2);

/// Two-sided p-value of the pooled two-proportion z-test, 2·Φ(−|z|): H0 p1 = p2.
double twoProportionPValue(int s1, int n1, int s2, int n2);

/// Holm's step-down adjustment of a family of p-values (controls the family-wise error rate): sorted ascending,
/// the i-th smallest (i = 0 ..) becomes min(1, max over j <= i of (m − j)·p_(j)). Returned in the input order.
/// Throws std::invalid_argument for a p-value outside [0, 1].
std::vector<double> holmAdjust(const std::vector<double>& p_values);

/// The decision of the regression gate.
struct CheckResult {
  bool regression = false;  ///< true when the rate is significantly below the reference (exit 1)
  double rate = 0;          ///< successes / trials of the checked run
  double reference = 0;     ///< the baseline's rate or the required minimum
  double statistic = 0;     ///< z for the two-proportion test; the observed successes for the binomial test
  double p_value = 1;       ///< one-sided
  double alpha = 0.05;
  std::string method;       ///< "two-proportion z-test (pooled, one-sided)" or "exact binomial test (one-sided)"
  std::string explanation;  ///< a sentence with the numbers
};

/// Two runs: H0 p_run >= p_baseline against H1 p_run < p_baseline, pooled two-proportion z statistic
/// z = (p1 − p0) / sqrt(p̂(1 − p̂)(1/n1 + 1/n0)), p-value Φ(z); a regression when p-value < alpha.
/// When the pooled rate is 0 or 1 both runs agree exactly and the p-value is 1.
CheckResult checkAgainstBaseline(int successes, int trials, int baseline_successes, int baseline_trials,
                                 double alpha = 0.05);

/// A fixed minimum rate: H0 p >= min_rate against H1 p < min_rate, exact binomial p-value P(K <= k | n, min_rate);
/// a regression when p-value < alpha.
CheckResult checkAgainstMinimum(int successes, int trials, double min_rate, double alpha = 0.05);

}  // namespace graspbench::trials
