// The loss primitives of dsgd_loss (public, so that they can be checked against hand-computed values):
// the tensor losses of dsgd/networks.hpp on single rows, and the orientation bins and targets.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "dsgd/networks.hpp"
#include "graspbench/detector/dsgd.hpp"
#include "graspbench/detector/metric.hpp"

namespace graspbench {
using namespace dsgd;

namespace dsgd_loss {
int angleBin(double angle, int bins) {
  const double pi = std::numbers::pi;
  double a = std::fmod(angle + pi / 2, pi);
  if (a < 0) a += pi;
  return std::min(bins - 1, int(std::floor(a / pi * bins)));
}

double binAngle(int bin, int bins) { return -std::numbers::pi / 2 + (bin + 0.5) * std::numbers::pi / bins; }

std::vector<float> angleDistribution(double angle, int bins, double sigma) {
  if (bins < 2)
    throw std::invalid_argument("dsgd_loss::angleDistribution: bins: expected >= 2, got " + std::to_string(bins));
  if (!(sigma >= 0 && std::isfinite(sigma)))
    throw std::invalid_argument("dsgd_loss::angleDistribution: sigma: expected a finite value >= 0, got " +
                                std::to_string(sigma));
  const int centre = angleBin(angle, bins);
  std::vector<float> p(size_t(bins), 0.0f);
  if (sigma == 0) {
    p[size_t(centre)] = 1.0f;
    return p;
  }
  double sum = 0;
  for (int b = 0; b < bins; ++b) {
    const int d = std::min(std::abs(b - centre), bins - std::abs(b - centre));
    const double v = std::exp(-0.5 * (d / sigma) * (d / sigma));
    p[size_t(b)] = float(v), sum += v;
  }
  for (auto& v : p) v = float(v / sum);
  return p;
}

static torch::Tensor row(const std::vector<float>& v) { return torch::tensor(v).view({1, int64_t(v.size())}); }

double regression(const std::vector<float>& pred, const std::vector<float>& target) {
  if (pred.size() != target.size() || pred.empty())
    throw std::invalid_argument("dsgd_loss::regression: expected equal non-empty sizes, got " +
                                std::to_string(pred.size()) + " and " + std::to_string(target.size()));
  return regLoss(row(pred), row(target)).item<double>();
}

double classification(const std::vector<float>& logits, int label) {
  if (label < 0 || label >= int(logits.size()))
    throw std::invalid_argument("dsgd_loss::classification: label: expected 0.." +
                                std::to_string(int(logits.size()) - 1) + ", got " + std::to_string(label));
  return clsLoss(row(logits), torch::tensor(std::vector<int64_t>{label}, torch::kLong)).item<double>();
}

double softClassification(const std::vector<float>& logits, const std::vector<float>& target) {
  if (logits.size() != target.size() || logits.empty())
    throw std::invalid_argument("dsgd_loss::softClassification: expected equal non-empty sizes, got " +
                                std::to_string(logits.size()) + " and " + std::to_string(target.size()));
  return softClsLoss(row(logits), row(target)).item<double>();
}

double segmentation(const std::vector<float>& logits, const std::vector<float>& target) {
  if (logits.size() != target.size() || logits.empty())
    throw std::invalid_argument("dsgd_loss::segmentation: expected equal non-empty sizes");
  return segLoss(row(logits), row(target)).item<double>();
}

std::vector<int> graspConfidenceLabels(const std::vector<GraspRect>& predicted, const std::vector<bool>& over_grasp_box,
                                       const std::vector<GraspRect>& positives) {
  if (predicted.size() != over_grasp_box.size())
    throw std::invalid_argument("dsgd_loss::graspConfidenceLabels: expected one flag per region, got " +
                                std::to_string(predicted.size()) + " grasps and " +
                                std::to_string(over_grasp_box.size()) + " flags");
  std::vector<int> labels(predicted.size(), 0);
  for (size_t k = 0; k < predicted.size(); ++k)
    labels[k] = over_grasp_box[k] && graspCorrect(predicted[k], positives) ? 1 : 0;
  return labels;
}

double ggpn(const std::vector<float>& box, const std::vector<float>& box_target, const std::vector<float>& theta_logits,
            int theta_bin, double lambda1) {
  return (1 - lambda1) * regression(box, box_target) + lambda1 * classification(theta_logits, theta_bin);
}
}  // namespace dsgd_loss

}  // namespace graspbench
