#include "graspbench/render/sensor_noise.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "graspbench/sim/rng.hpp"

namespace graspbench::sim {

namespace {

[[noreturn]] void fail(const std::string& key, const std::string& expected, double got) {
  std::ostringstream s;
  s << "depth noise: " << key << ": expected " << expected << ", got " << got;
  throw std::invalid_argument(s.str());
}

/// Φ⁻¹(p) of the standard normal: a rational first guess (Abramowitz & Stegun 26.2.23, |error| < 4.5e-4) polished
/// by two Newton steps on erfc, which leaves it at double precision for the p the table below asks for.
double normalQuantile(double p) {
  const double q = p < 0.5 ? p : 1.0 - p;
  const double t = std::sqrt(-2.0 * std::log(q));
  double x =
      t - (2.515517 + 0.802853 * t + 0.010328 * t * t) / (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
  if (p < 0.5) x = -x;
  for (int k = 0; k < 2; ++k) {
    const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
    const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI);
    x -= (cdf - p) / pdf;
  }
  return x;
}

/// The noise model's Gaussian draws come from 16-bit uniforms: entry i is Φ⁻¹((i + ½) / 65536), so a lookup is a
/// standard normal quantised to 65536 equiprobable levels (|value| ≤ 4.17, variance 0.9998). One table lookup per
/// draw instead of a transcendental call is what keeps a 640×480 frame within a few milliseconds.
const std::array<float, 65536>& normalTable() {
  static const std::array<float, 65536> table = [] {
    std::array<float, 65536> t{};
    for (size_t i = 0; i < t.size() / 2; ++i) {
      const float x = static_cast<float>(normalQuantile((static_cast<double>(i) + 0.5) / 65536.0));
      t[i] = x;
      t[t.size() - 1 - i] = -x;  // exactly symmetric: the noise has no bias
    }
    return t;
  }();
  return table;
}

/// 64 random bits for pixel `index` of a frame: SplitMix64's finaliser over a seed and the index. Counter-based,
/// so a pixel's draws depend only on the frame's seed and its position, never on the order pixels are visited.
inline std::uint64_t pixelBits(std::uint64_t seed, std::uint64_t index) {
  return mixSeed(seed ^ (index * 0xd1b54a32d192ed03ULL));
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
  if (discontinuity_relative_jump &&
      (!std::isfinite(*discontinuity_relative_jump) || *discontinuity_relative_jump <= 0))
    fail("discontinuity_relative_jump", "> 0", *discontinuity_relative_jump);
  if (projector_shadows && (!std::isfinite(baseline_m) || baseline_m <= 0)) fail("baseline_m", "> 0", baseline_m);
  if (projector_side != 1 && projector_side != -1) fail("projector_side", "+1 or -1", projector_side);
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

namespace {

/// Step 1: marks in `holes` (CV_8UC1, 255 = no return) the pixels next to a depth discontinuity of the noise-free
/// depth `clean` (a missing neighbour counts as a jump), widened by the dilation and thinned by the drop
/// probability, whose 16-bit uniform is word [0] of pixelBits(seed, ·).
void markDiscontinuityHoles(const cv::Mat& clean, const DepthNoiseOptions& options, std::uint64_t seed,
                            cv::Mat& holes) {
  const int rows = clean.rows, cols = clean.cols;
  const float rel = static_cast<float>(*options.discontinuity_relative_jump);
  for (int v = 0; v < rows; ++v) {
    const float* up = clean.ptr<float>(std::max(v - 1, 0));
    const float* row = clean.ptr<float>(v);
    const float* down = clean.ptr<float>(std::min(v + 1, rows - 1));
    uint8_t* hole = holes.ptr<uint8_t>(v);
    for (int u = 0; u < cols; ++u) {
      const float z = row[u];
      if (z <= 0.f) continue;
      const float limit = rel * z;
      // Outside the image is no neighbour (clamping to the pixel itself never counts as a jump).
      auto jump = [&](float zn) { return zn <= 0.f || std::abs(zn - z) > limit; };
      if (jump(row[std::max(u - 1, 0)]) || jump(row[std::min(u + 1, cols - 1)]) || jump(up[u]) || jump(down[u]))
        hole[u] = 255;
    }
  }
  if (options.discontinuity_dilation_px > 0) {
    const int k = 2 * options.discontinuity_dilation_px + 1;
    cv::dilate(holes, holes, cv::getStructuringElement(cv::MORPH_RECT, {k, k}));
  }
  if (options.discontinuity_drop_probability < 1.0) {
    // Dropped when the 16-bit uniform falls below p·65536: probability p, to within 1/65536.
    const auto keep_from = static_cast<std::uint32_t>(std::lround(options.discontinuity_drop_probability * 65536.0));
    for (int v = 0; v < rows; ++v) {
      uint8_t* hole = holes.ptr<uint8_t>(v);
      for (int u = 0; u < cols; ++u)
        if (hole[u] && (pixelBits(seed, std::uint64_t(v) * cols + u) & 0xffff) >= keep_from) hole[u] = 0;
    }
  }
}

/// Step 1b: marks in `holes` the pixels of `clean` that the projector, `options.baseline_m` to the
/// `options.projector_side` of a camera with focal length `fx` (pixels), cannot light.
///
/// A surface point at pixel u and depth z is lit by the projector at projector column u_p = u − side·fx·b/z; the
/// projector sees the points of a row in the order of u_p. Walking the row from the projector's side, a point
/// whose u_p lies beyond the least u_p seen so far is hidden behind a nearer surface.
void markProjectorShadows(const cv::Mat& clean, double fx, const DepthNoiseOptions& options, cv::Mat& holes) {
  const int rows = clean.rows, cols = clean.cols;
  const double fx_b = fx * options.baseline_m;
  const int side = options.projector_side;
  constexpr double kToleranceColumns = 0.5;  // half a column: a slanted surface never shadows itself
  for (int v = 0; v < rows; ++v) {
    const float* row = clean.ptr<float>(v);
    uint8_t* hole = holes.ptr<uint8_t>(v);
    double least = std::numeric_limits<double>::infinity();
    for (int k = 0; k < cols; ++k) {
      const int u = side > 0 ? cols - 1 - k : k;
      const float z = row[u];
      if (!(z > 0.f)) continue;  // no surface: casts nothing, receives nothing
      // In the walking direction, u_p·side decreases for points the projector reaches in turn.
      const double column = side * (u - side * fx_b / z);
      if (column > least + kToleranceColumns)
        hole[u] = 255;
      else
        least = std::min(least, column);
    }
  }
}

/// Steps 2.–5., per output pixel: lateral jitter (the depth of the pixel at an offset of round(N(0, σ)) pixels per
/// axis, clamped at the border), the `holes`, then axial noise, disparity quantisation (focal length `fx`, pixels)
/// and range limits. Words [1], [2] and [3] of pixelBits(seed, ·) index `gauss`. Returns the noisy depth, metres.
cv::Mat noisyDepth(const cv::Mat& clean, const cv::Mat& holes, double fx, const DepthNoiseOptions& options,
                   std::uint64_t seed, const std::array<float, 65536>& gauss) {
  const int rows = clean.rows, cols = clean.cols;
  cv::Mat depth(rows, cols, CV_32FC1);
  // round(σ·N(0, 1)) for every 16-bit uniform, once per frame: the per-pixel offset is then one lookup.
  const bool lateral = options.lateral_sigma_px > 0;
  std::vector<int> offset(lateral ? gauss.size() : 0);
  for (size_t i = 0; i < offset.size(); ++i)
    offset[i] = static_cast<int>(std::lround(options.lateral_sigma_px * gauss[i]));
  const double fx_b = options.disparity_step_px ? fx * options.baseline_m : 0.0;
  const double step = options.disparity_step_px.value_or(1.0);
  for (int v = 0; v < rows; ++v) {
    const uint8_t* hole = holes.ptr<uint8_t>(v);
    float* out = depth.ptr<float>(v);
    for (int u = 0; u < cols; ++u) {
      const std::uint64_t bits = pixelBits(seed, std::uint64_t(v) * cols + u);
      int su = u, sv = v;
      if (lateral) {
        su = std::clamp(u + offset[(bits >> 16) & 0xffff], 0, cols - 1);
        sv = std::clamp(v + offset[(bits >> 32) & 0xffff], 0, rows - 1);
      }
      double z = hole[u] ? 0.0 : clean.ptr<float>(sv)[su];
      if (z > 0.0) {
        z += axialDepthSigma(options, z) * gauss[bits >> 48];
        if (options.disparity_step_px && z > 0.0) {
          const double disparity = std::round(fx_b / z / step) * step;
          z = disparity > 0.0 ? fx_b / disparity : 0.0;
        }
        if (z <= 0.0 || (options.min_range_m && z < *options.min_range_m) ||
            (options.max_range_m && z > *options.max_range_m))
          z = 0.0;
      }
      out[u] = static_cast<float>(z);
    }
  }
  return depth;
}

}  // namespace

void applyDepthNoise(Frame& frame, const DepthNoiseOptions& options, std::mt19937_64& rng) {
  if (!options.enabled) return;
  options.validate();
  if (frame.depth.type() != CV_32FC1 || frame.depth.empty())
    throw std::invalid_argument("depth noise: frame.depth: expected a non-empty CV_32FC1 image, got OpenCV type " +
                                std::to_string(frame.depth.type()));
  const int rows = frame.depth.rows, cols = frame.depth.cols;
  const cv::Mat clean = frame.depth.isContinuous() ? frame.depth : frame.depth.clone();
  // One draw from the caller's generator seeds the whole frame; each pixel's 64 bits (pixelBits) hold four 16-bit
  // uniforms: [0] the hole draw, [1] and [2] the lateral offsets along u and v, [3] the axial noise.
  const std::uint64_t seed = rng();
  const std::array<float, 65536>& gauss = normalTable();

  cv::Mat holes = cv::Mat::zeros(rows, cols, CV_8UC1);
  if (options.discontinuity_relative_jump) markDiscontinuityHoles(clean, options, seed, holes);
  if (options.projector_shadows) markProjectorShadows(clean, frame.camera.fx, options, holes);
  frame.depth = noisyDepth(clean, holes, frame.camera.fx, options, seed, gauss);
}

}  // namespace graspbench::sim
