#pragma once
// Every random draw in graspbench comes from a generator seeded by (run seed, trial index, purpose), so a
// trial can be re-run alone from its record and results do not depend on how trials are spread over jobs.
// The variates themselves come from graspbench/common/random.hpp, whose outputs do not depend on the
// standard library.

#include <cstdint>
#include <random>
#include <string_view>

#include "graspbench/common/fnv1a.hpp"
#include "graspbench/common/random.hpp"

namespace graspbench::sim {

/// SplitMix64 finaliser: decorrelates nearby seeds.
constexpr std::uint64_t mixSeed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr std::uint64_t hashPurpose(std::string_view purpose) { return fnv1a64(purpose); }

/// The seed of one purpose ("placement", "detector", "noise", ...) of one trial of a run.
constexpr std::uint64_t trialSeed(std::uint64_t run_seed, std::uint64_t trial_index, std::string_view purpose) {
  return mixSeed(mixSeed(run_seed) ^ mixSeed(trial_index + 0x632be59bd9b4e019ULL) ^ hashPurpose(purpose));
}

inline std::mt19937_64 trialRng(std::uint64_t run_seed, std::uint64_t trial_index, std::string_view purpose) {
  return std::mt19937_64(trialSeed(run_seed, trial_index, purpose));
}

using random::bernoulli;
using random::normal;
using random::standardNormal;
using random::uniform;
using random::uniformIndex;
using random::uniformInt;
using random::uniformQuaternion;
using random::unit;

}  // namespace graspbench::sim
