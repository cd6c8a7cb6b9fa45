#pragma once
// Every random draw in graspbench comes from a generator seeded by (run seed, trial index, purpose), so a
// trial can be re-run alone from its record and results do not depend on how trials are spread over jobs.

#include <cstdint>
#include <random>
#include <string_view>

namespace graspbench::sim {

/// SplitMix64 finaliser: decorrelates nearby seeds.
constexpr std::uint64_t mixSeed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr std::uint64_t hashPurpose(std::string_view purpose) {
  std::uint64_t h = 1469598103934665603ULL;
  for (char c : purpose) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  return h;
}

/// The seed of one purpose ("placement", "detector", "noise", ...) of one trial of a run.
constexpr std::uint64_t trialSeed(std::uint64_t run_seed, std::uint64_t trial_index, std::string_view purpose) {
  return mixSeed(mixSeed(run_seed) ^ mixSeed(trial_index + 0x632be59bd9b4e019ULL) ^ hashPurpose(purpose));
}

inline std::mt19937_64 trialRng(std::uint64_t run_seed, std::uint64_t trial_index, std::string_view purpose) {
  return std::mt19937_64(trialSeed(run_seed, trial_index, purpose));
}

/// Uniform double in [lo, hi) computed from raw 64-bit draws: std::uniform_real_distribution's output is
/// implementation-defined, this is not.
inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return lo + (hi - lo) * u;
}
/// Uniform integer in [lo, hi].
inline int uniformInt(std::mt19937_64& rng, int lo, int hi) {
  const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
  return lo + static_cast<int>(rng() % span);
}

}  // namespace graspbench::sim
