#include "graspbench/sim/sensor_noise.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

namespace graspbench::sim {
namespace {

[[noreturn]] void fail(const std::string& key, const std::string& expected, double got) {
  std::ostringstream s;
  s << "depth noise: " << key << ": expected " << expected << ", got " << got;
  throw std::invalid_argument(s.str());
}

}  // namespace

void DepthNoiseOptions::validate() const {
  if (!std::isfinite(axial_base_m) || axial_base_m < 0) fail("axial_base_m", ">= 0", axial_base_m);
  if (!std::isfinite(axial_quadratic_per_m) || axial_quadratic_per_m < 0)
    fail("axial_quadratic_per_m", ">= 0", axial_quadratic_per_m);
  if (!std::isfinite(axial_z0_m)) fail("axial_z0_m", "finite", axial_z0_m);
  if (!std::isfinite(lateral_sigma_px) || lateral_sigma_px < 0) fail("lateral_sigma_px", ">= 0", lateral_sigma_px);
  if (disparity_step_px && (!std::isfinite(*disparity_step_px) || *disparity_step_px <= 0))
    fail("disparity_step_px", "> 0", *disparity_step_px);
  if (disparity_step_px && (!std::isfinite(baseline_m) || baseline_m <= 0)) fail("baseline_m", "> 0", baseline_m);
  if (discontinuity_relative_jump && (!std::isfinite(*discontinuity_relative_jump) || *discontinuity_relative_jump <= 0))
    fail("discontinuity_relative_jump", "> 0", *discontinuity_relative_jump);
  if (discontinuity_dilation_px < 0) fail("discontinuity_dilation_px", ">= 0", discontinuity_dilation_px);
  if (!(discontinuity_drop_probability >= 0 && discontinuity_drop_probability <= 1))
    fail("discontinuity_drop_probability", "within [0, 1]", discontinuity_drop_probability);
  if (min_range_m && (!std::isfinite(*min_range_m) || *min_range_m < 0)) fail("min_range_m", ">= 0", *min_range_m);
  if (max_range_m && (!std::isfinite(*max_range_m) || *max_range_m <= 0)) fail("max_range_m", "> 0", *max_range_m);
  if (min_range_m && max_range_m && *max_range_m <= *min_range_m)
    fail("max_range_m", "> min_range_m (" + std::to_string(*min_range_m) + ")", *max_range_m);
}

double axialDepthSigma(const DepthNoiseOptions& o, double z_m) {
  const double dz = z_m - o.axial_z0_m;
  return o.axial_base_m + o.axial_quadratic_per_m * dz * dz;
}

void applyDepthNoise(Frame& frame, const DepthNoiseOptions& options, std::mt19937_64& rng) {
  if (!options.enabled) return;
  options.validate();
  if (frame.depth.type() != CV_32FC1 || frame.depth.empty())
    throw std::invalid_argument("depth noise: frame.depth: expected a non-empty CV_32FC1 image, got OpenCV type " +
                                std::to_string(frame.depth.type()));
  const int rows = frame.depth.rows, cols = frame.depth.cols;
  cv::Mat depth = frame.depth.clone();

  // 1. Holes along depth discontinuities (judged on the noise-free depth; a missing neighbour counts as a jump).
  cv::Mat holes = cv::Mat::zeros(rows, cols, CV_8UC1);
  if (options.discontinuity_relative_jump) {
    const float rel = static_cast<float>(*options.discontinuity_relative_jump);
    for (int v = 0; v < rows; ++v) {
      const float* row = depth.ptr<float>(v);
      uint8_t* hole = holes.ptr<uint8_t>(v);
      for (int u = 0; u < cols; ++u) {
        const float z = row[u];
        if (z <= 0.f) continue;
        const float limit = rel * z;
        auto jump = [&](int uu, int vv) {
          if (uu < 0 || vv < 0 || uu >= cols || vv >= rows) return false;
          const float zn = depth.at<float>(vv, uu);
          return zn <= 0.f || std::abs(zn - z) > limit;
        };
        if (jump(u - 1, v) || jump(u + 1, v) || jump(u, v - 1) || jump(u, v + 1)) hole[u] = 255;
      }
    }
    if (options.discontinuity_dilation_px > 0) {
      const int k = 2 * options.discontinuity_dilation_px + 1;
      cv::dilate(holes, holes, cv::getStructuringElement(cv::MORPH_RECT, {k, k}));
    }
    std::bernoulli_distribution drop(options.discontinuity_drop_probability);
    for (int v = 0; v < rows; ++v) {
      uint8_t* hole = holes.ptr<uint8_t>(v);
      for (int u = 0; u < cols; ++u)
        if (hole[u] && !drop(rng)) hole[u] = 0;
    }
  }

  // 2. Lateral jitter: each pixel takes the depth at an offset of round(N(0, σ)) pixels per axis, clamped at the
  // border. The rounded Gaussian is sampled by inverting its cumulative table (|offset| <= 6σ) with one 32-bit
  // uniform per axis, both taken from one 64-bit draw: the same distribution as rounding normal draws, ~10× faster.
  if (options.lateral_sigma_px > 0) {
    const double sigma = options.lateral_sigma_px;
    const int reach = static_cast<int>(std::ceil(6.0 * sigma));
    std::vector<double> cdf;  // cdf[i] = P(offset <= i - reach)
    for (int k = -reach; k <= reach; ++k) cdf.push_back(0.5 * std::erfc(-(k + 0.5) / (sigma * std::sqrt(2.0))));
    cdf.back() = 1.0;
    auto offset = [&](uint32_t bits) {
      const double u = bits * 0x1p-32;
      return static_cast<int>(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin()) - reach;
    };
    cv::Mat shifted(rows, cols, CV_32FC1);
    for (int v = 0; v < rows; ++v) {
      float* out = shifted.ptr<float>(v);
      for (int u = 0; u < cols; ++u) {
        const uint64_t bits = rng();
        const int su = std::clamp(u + offset(static_cast<uint32_t>(bits)), 0, cols - 1);
        const int sv = std::clamp(v + offset(static_cast<uint32_t>(bits >> 32)), 0, rows - 1);
        out[u] = depth.at<float>(sv, su);
      }
    }
    depth = shifted;
  }
  depth.setTo(0.f, holes);

  // 3.–5. Axial noise, disparity quantisation and range limits, per valid pixel.
  std::normal_distribution<double> unit(0.0, 1.0);
  const double fx_b = options.disparity_step_px ? frame.camera.fx * options.baseline_m : 0.0;
  for (int v = 0; v < rows; ++v) {
    float* row = depth.ptr<float>(v);
    for (int u = 0; u < cols; ++u) {
      double z = row[u];
      if (z <= 0.0) continue;
      z += axialDepthSigma(options, z) * unit(rng);
      if (options.disparity_step_px && z > 0.0) {
        const double step = *options.disparity_step_px;
        const double disparity = std::round(fx_b / z / step) * step;
        z = disparity > 0.0 ? fx_b / disparity : 0.0;
      }
      if (z <= 0.0 || (options.min_range_m && z < *options.min_range_m) ||
          (options.max_range_m && z > *options.max_range_m))
        z = 0.0;
      row[u] = static_cast<float>(z);
    }
  }
  frame.depth = depth;
}

}  // namespace graspbench::sim
