#pragma once
// Sets ROS_PACKAGE_PATH for a test's scope (the package:// search reads it), restoring what was there.
#include <cstdlib>
#include <optional>
#include <string>

namespace graspbench_test {

/// Sets ROS_PACKAGE_PATH (or unsets it for nullptr) for the scope, restoring what was there.
class RosPackagePath {
 public:
  explicit RosPackagePath(const char* value) {
    if (const char* old = std::getenv("ROS_PACKAGE_PATH")) old_ = old;
    if (value)
      setenv("ROS_PACKAGE_PATH", value, 1);
    else
      unsetenv("ROS_PACKAGE_PATH");
  }
  ~RosPackagePath() {
    if (old_)
      setenv("ROS_PACKAGE_PATH", old_->c_str(), 1);
    else
      unsetenv("ROS_PACKAGE_PATH");
  }
  RosPackagePath(const RosPackagePath&) = delete;
  RosPackagePath& operator=(const RosPackagePath&) = delete;

 private:
  std::optional<std::string> old_;
};

}  // namespace graspbench_test
