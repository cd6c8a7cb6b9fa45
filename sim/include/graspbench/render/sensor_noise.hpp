#pragma once
/// \file sensor_noise.hpp
/// A seeded Kinect-like depth sensor model applied to a rendered (noise-free) frame.

#include <optional>
#include <random>

#include "graspbench/render/frame.hpp"

namespace graspbench::sim {

/// Depth noise after Nguyen, Izadi and Lovell (2012) for surfaces facing the camera, plus the artefacts of a
/// structured-light sensor: projector shadows, holes along depth discontinuities and disparity quantisation. The
/// steps run in this order: shadows and discontinuity holes (both judged on the noise-free depth), lateral jitter,
/// axial noise, quantisation, range limits. Only Frame::depth changes. docs/rendering.md gives the sources.
struct DepthNoiseOptions {
  bool enabled = false;  ///< when false, applyDepthNoise leaves the frame untouched and draws nothing

  /// Axial (along the optical axis) Gaussian noise σ_z(z) = axial_base_m + axial_quadratic_per_m·(z − axial_z0_m)²,
  /// in metres; the defaults give 1.2 mm at 0.4 m, 2.9 mm at 1.35 m, 6.1 mm at 2 m.
  double axial_base_m = 0.0012;
  double axial_quadratic_per_m = 0.0019;  ///< coefficient of (z − z0)², 1/m
  double axial_z0_m = 0.4;                ///< distance of least noise, m

  /// Lateral noise: each pixel takes the depth of the pixel at a Gaussian offset with this σ (pixels, per axis,
  /// rounded to the nearest pixel), which frays edges the way a real sensor does. 0 disables it.
  double lateral_sigma_px = 0.8;

  /// Disparity-like quantisation: depth is mapped to disparity d = fx·baseline / z (pixels), rounded to multiples of
  /// disparity_step_px, and mapped back, so the step between depth levels grows as z² (about 2.9 mm at 1 m and 11.7 mm
  /// at 2 m with the defaults and fx = 570.3). std::nullopt disables quantisation.
  std::optional<double> disparity_step_px = 1.0 / 8.0;
  double baseline_m = 0.075;  ///< projector–camera baseline used for the disparity and the shadows, m

  /// Shadows of the projector: a surface the projector's pattern cannot reach, because something nearer stands
  /// between it and the projector, has no depth. The projector sits baseline_m from the camera along the image's
  /// +u axis (projector_side = +1) or −u axis (−1), so a shadow of about fx·b·(1/z_near − 1/z_far) pixels falls on
  /// the far side of each nearer edge facing away from the projector (4.7 px beside a 5 cm box seen from 0.7 m).
  bool projector_shadows = true;
  int projector_side = 1;

  /// A pixel is dropped (depth 0) when its depth differs from a 4-neighbour's by more than this fraction of its own
  /// depth (a jump of 2 cm at 1 m with the default). std::nullopt disables holes.
  std::optional<double> discontinuity_relative_jump = 0.02;
  /// Holes are grown by this many pixels (a square dilation) around each discontinuity pixel; 0 keeps only the
  /// pixels at the jump itself.
  int discontinuity_dilation_px = 1;
  /// Probability in [0, 1] that a pixel marked at a discontinuity is actually dropped.
  double discontinuity_drop_probability = 1.0;

  /// Depth outside [min_range_m, max_range_m] is reported missing (0). std::nullopt: no limit on that side.
  std::optional<double> min_range_m = 0.4;
  std::optional<double> max_range_m = 4.5;

  /// Throws std::invalid_argument naming the option and its value (negative σ, step <= 0, probability outside
  /// [0, 1], max < min, ...).
  void validate() const;
};

/// The axial σ (metres) of the model at depth z (metres).
double axialDepthSigma(const DepthNoiseOptions& options, double z_m);

/// Applies the model to frame.depth in place (CV_32FC1, metres, 0 = missing; missing pixels stay missing). Takes
/// exactly one 64-bit draw from `rng` (none when disabled) and derives every pixel's draws from it and the pixel's
/// position with integer arithmetic only, so equal seeds give equal frames on any platform. Gaussian draws are a
/// standard normal quantised to 65536 equiprobable levels. Uses frame.camera.fx for the disparity.
void applyDepthNoise(Frame& frame, const DepthNoiseOptions& options, std::mt19937_64& rng);

}  // namespace graspbench::sim
