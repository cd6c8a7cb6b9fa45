#pragma once
// Problems found in input files, each naming the file, the key path and (when known) the line.

#include <stdexcept>
#include <string>
#include <vector>

namespace graspbench::sim {

struct Diagnostic {
  std::string file;     ///< the file the problem is in
  std::string key;      ///< key path such as "objects.pool[2]" or "camera.fx"; empty for whole-file problems
  int line = 0;         ///< 1-based line, 0 when unknown
  std::string message;  ///< what was expected and what was found

  /// "scene.yaml:12: camera.fx: expected > 0, got -3"
  std::string str() const;
};

/// Thrown by loaders with every problem they found (not only the first).
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace graspbench::sim
