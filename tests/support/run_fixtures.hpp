#pragma once
// Shared by the runner, shard and merge tests: the cube scene with a camera (cube_scenes.hpp), and per-process
// output folders.
#include <filesystem>
#include <string>

#include "support/cube_scenes.hpp"
#include "support/test_scratch.hpp"

namespace graspbench_test {

/// An empty folder `name` for one run. ctest runs each test in its own process, in parallel: the scratch folder
/// is per process (removed at exit), so runs never collide and nothing is left behind.
inline std::filesystem::path freshRunDir(const std::string& name) {
  static const ScratchDir scratch("runs");
  const std::filesystem::path d = scratch / name;
  std::filesystem::remove_all(d);
  return d;
}

}  // namespace graspbench_test
