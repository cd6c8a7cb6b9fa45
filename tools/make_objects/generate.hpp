#pragma once
/// \file generate.hpp
/// Writing the whole object set: every object of object_set() drawn from the seed, written as mesh, collision
/// parts and YAML, and checked as read back; then manifest.csv.

#include <cstdint>
#include <filesystem>

namespace make_objects {

/// Generates the object set of `seed` under `out_dir` (train/, test/ and val/, which it creates, and
/// manifest.csv) and prints one table row per object to std::cout. Object i draws from std::mt19937_64 seeded
/// with seed_seq{seed_low32, seed_high32, i}, so the same seed writes the same bytes. Throws CheckError
/// (checks.hpp) on the first failed check and std::runtime_error on a failed write, both naming the file.
void generate_object_set(const std::filesystem::path& out_dir, std::uint64_t seed);

}  // namespace make_objects
