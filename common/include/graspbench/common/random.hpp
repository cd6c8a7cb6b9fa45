#pragma once
/// \file random.hpp
/// Random variates computed from raw std::mt19937_64 draws. The engine's output sequence is fixed by the C++
/// standard; the std:: distributions' outputs are implementation-defined (libstdc++ and libc++ differ), so
/// graspbench draws only through these transforms and a seeded run gives the same numbers with any standard
/// library. standardNormal() also calls std::log and std::sqrt: sqrt is exact under IEEE 754; log is what the
/// platform's libm gives (correctly rounded for these arguments in glibc, not guaranteed by the standard).

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>

namespace graspbench::random {

/// Uniform double in [0, 1) from the top 53 bits of one draw.
inline double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Uniform double in [lo, hi).
inline double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * unit(rng); }

/// Uniform integer in [lo, hi] (one draw, reduced modulo the span: a bias below span / 2^64).
inline int uniformInt(std::mt19937_64& rng, int lo, int hi) {
  const std::uint64_t span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
  return static_cast<int>(lo + static_cast<std::int64_t>(rng() % span));
}

/// Uniform index in [0, n) for n > 0 (one draw, modulo n).
inline std::size_t uniformIndex(std::mt19937_64& rng, std::size_t n) { return static_cast<std::size_t>(rng() % n); }

/// Standard normal variate by Marsaglia's polar method: pairs of uniforms in (-1, 1)² are drawn until one falls
/// inside the unit disc (π/4 of the time); the first coordinate is transformed and the second discarded, so
/// each call depends only on the engine's state, not on earlier calls.
inline double standardNormal(std::mt19937_64& rng) {
  for (;;) {
    const double u = 2.0 * unit(rng) - 1.0;
    const double v = 2.0 * unit(rng) - 1.0;
    const double s = u * u + v * v;
    if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * std::log(s) / s);
  }
}

/// Normal variate with mean `mean` and standard deviation `sigma` (>= 0).
inline double normal(std::mt19937_64& rng, double mean, double sigma) { return mean + sigma * standardNormal(rng); }

/// True with probability `p` (one draw; p <= 0 never, p >= 1 always).
inline bool bernoulli(std::mt19937_64& rng, double p) { return unit(rng) < p; }

/// A rotation drawn uniformly from SO(3) by Shoemake's method: three uniforms u1, u2, u3 give the unit quaternion
/// (w, x, y, z) = (√u1 cos 2πu3, √(1−u1) sin 2πu2, √(1−u1) cos 2πu2, √u1 sin 2πu3).
inline std::array<double, 4> uniformQuaternion(std::mt19937_64& rng) {
  constexpr double kTwoPi = 6.283185307179586;
  const double u1 = unit(rng), u2 = unit(rng), u3 = unit(rng);
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return {b * std::cos(kTwoPi * u3), a * std::sin(kTwoPi * u2), a * std::cos(kTwoPi * u2), b * std::sin(kTwoPi * u3)};
}

/// Fisher–Yates shuffle of [first, last) with uniformIndex(): std::shuffle's order is implementation-defined.
template <class RandomIt>
void shuffle(RandomIt first, RandomIt last, std::mt19937_64& rng) {
  for (auto i = last - first; i > 1; --i)
    std::swap(first[i - 1], first[uniformIndex(rng, static_cast<std::size_t>(i))]);
}

}  // namespace graspbench::random
