#include "graspbench/trials/stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace graspbench::trials {
namespace {
void checkCounts(int successes, int trials, const char* what) {
  if (trials < 0 || successes < 0 || successes > trials)
    throw std::invalid_argument(std::string(what) + ": expected 0 <= successes <= trials, got " +
                                std::to_string(successes) + " of " + std::to_string(trials));
}
std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}
}  // namespace

std::pair<double, double> wilsonInterval(int successes, int trials, double z) {
  checkCounts(successes, trials, "wilson interval");
  if (trials == 0) return {0.0, 1.0};
  const double n = trials, p = successes / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double binomialCdf(int k, int n, double p) {
  if (n < 0) throw std::invalid_argument("binomial cdf: n must be >= 0, got " + std::to_string(n));
  if (k < 0) return 0.0;
  if (k >= n) return 1.0;
  if (p <= 0) return 1.0;
  if (p >= 1) return 0.0;
  double sum = 0;
  for (int i = 0; i <= k; ++i) {
    const double log_term = std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) + i * std::log(p) +
                            (n - i) * std::log1p(-p);
    sum += std::exp(log_term);
  }
  return std::min(1.0, sum);
}

double twoProportionZ(int s1, int n1, int s2, int n2) {
  checkCounts(s1, n1, "first run");
  checkCounts(s2, n2, "second run");
  if (n1 == 0 || n2 == 0) throw std::invalid_argument("two-proportion test: both runs need at least one trial");
  const double pooled = double(s1 + s2) / (n1 + n2);
  const double se = std::sqrt(pooled * (1 - pooled) * (1.0 / n1 + 1.0 / n2));
  return se > 0 ? (double(s1) / n1 - double(s2) / n2) / se : 0.0;
}

double twoProportionPValue(int s1, int n1, int s2, int n2) {
  const double z = twoProportionZ(s1, n1, s2, n2);
  return std::min(1.0, 2 * normalCdf(-std::abs(z)));
}

std::vector<double> holmAdjust(const std::vector<double>& p) {
  for (double v : p)
    if (!(v >= 0 && v <= 1))
      throw std::invalid_argument("Holm adjustment: p-value: expected [0, 1], got " + std::to_string(v));
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adjusted(p.size());
  double running = 0;
  const std::size_t m = p.size();
  for (std::size_t j = 0; j < m; ++j) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - j) * p[order[j]]));
    adjusted[order[j]] = running;
  }
  return adjusted;
}

CheckResult checkAgainstBaseline(int s1, int n1, int s0, int n0, double alpha) {
  checkCounts(s1, n1, "checked run");
  checkCounts(s0, n0, "baseline");
  if (n1 == 0 || n0 == 0) throw std::invalid_argument("two-proportion test: both runs need at least one trial");
  CheckResult r;
  r.alpha = alpha;
  r.method = "two-proportion z-test (pooled, one-sided)";
  r.rate = double(s1) / n1;
  r.reference = double(s0) / n0;
  r.statistic = twoProportionZ(s1, n1, s0, n0);
  const bool rates_agree_exactly = s1 + s0 == 0 || s1 + s0 == n1 + n0;  // no variance: nothing to test
  r.p_value = rates_agree_exactly ? 1.0 : normalCdf(r.statistic);
  r.regression = r.p_value < alpha;
  r.explanation = fmt("success rate %.4f vs baseline %.4f: z = %.3f, one-sided p = %.4f", r.rate, r.reference,
                      r.statistic, r.p_value) +
                  (r.regression ? fmt(" < alpha %.3g: significantly below the baseline", alpha)
                                : fmt(" >= alpha %.3g: not significantly below the baseline", alpha));
  return r;
}

CheckResult checkAgainstMinimum(int s, int n, double min_rate, double alpha) {
  checkCounts(s, n, "checked run");
  if (n == 0) throw std::invalid_argument("binomial test: the run has no trials");
  if (!(min_rate >= 0 && min_rate <= 1))
    throw std::invalid_argument("--min-success: expected a rate in [0, 1], got " + std::to_string(min_rate));
  CheckResult r;
  r.alpha = alpha;
  r.method = "exact binomial test (one-sided)";
  r.rate = double(s) / n;
  r.reference = min_rate;
  r.statistic = s;
  r.p_value = binomialCdf(s, n, min_rate);
  r.regression = r.p_value < alpha;
  r.explanation = fmt("success rate %.4f (%g of %g) vs minimum %.4f: ", r.rate, s, n, min_rate) +
                  fmt("one-sided p = P(K <= %g | n, minimum) = %.4f", s, r.p_value) +
                  (r.regression ? fmt(" < alpha %.3g: significantly below the minimum", alpha)
                                : fmt(" >= alpha %.3g: not significantly below the minimum", alpha));
  return r;
}

}  // namespace graspbench::trials
