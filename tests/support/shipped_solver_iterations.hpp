#pragma once
// The solver iteration counts the shipped scenes (scenes/*.yaml) run at: the friction-law tests hold at each of
// them, so lowering a scene's count for speed is guarded by the same tests as the default.
#include <filesystem>
#include <set>
#include <string>

#include <vector>

#include <yaml-cpp/yaml.h>

#include "graspbench/sim/scene.hpp"

inline std::set<int> shippedSolverIterations() {
  std::set<int> counts;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(GRASPBENCH_SOURCE_DIR) + "/scenes"))
    if (entry.path().extension() == ".yaml")
      if (const YAML::Node n = YAML::LoadFile(entry.path().string())["physics"]["solver_iterations"])
        counts.insert(n.as<int>());
  return counts;
}

/// `base` once per count of shippedSolverIterations(), with that count.
inline std::vector<graspbench::sim::Scene> atShippedSolverIterations(const graspbench::sim::Scene& base) {
  std::vector<graspbench::sim::Scene> scenes;
  for (const int n : shippedSolverIterations()) {
    scenes.push_back(base);
    scenes.back().physics.solver_iterations = n;
  }
  return scenes;
}
