#pragma once
/// \file object_yaml.hpp
/// The object asset YAML written beside each mesh (the keys the harness's loader reads, docs/objects.md), and
/// the check of a written file read back.

#include "make_objects/families.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace make_objects {

/// Writes the object YAML of `b` to `file`: `mesh_file` (and `collision_file` when not empty) named relative to
/// it, the physical properties rounded to short numbers, and the tags: the family, the class of `spec` and
/// `fits_every_pose` when set. The header comment names `seed`. Throws std::runtime_error naming the file when
/// it cannot be written.
void write_yaml(const std::filesystem::path& file, const std::string& name, const std::string& mesh_file,
                const std::string& collision_file, const Spec& spec, const Built& b, bool fits_every_pose,
                std::uint64_t seed);

/// Parses a written object YAML back and checks it holds exactly the loader's keys with the intended values,
/// files that exist beside it, one class tag and `fits_every_pose` right after `fits` exactly when
/// `fits_every_pose`. Throws CheckError (checks.hpp) naming the file and the key.
void check_yaml(const std::filesystem::path& file, const std::string& name, const Built& b, bool fits_every_pose);

}  // namespace make_objects
