#pragma once
// Scratch folders for tests: unique per process, test and call (ctest -j runs a fixture's tests as parallel
// processes), created empty, and removed with their contents when the object goes out of scope. Set
// GRASPBENCH_KEEP_TEST_OUTPUT=1 to keep them for inspection.

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace graspbench_test {

class ScratchDir {
 public:
  /// A new empty folder under gtest's temp dir named after the running test and `label`.
  explicit ScratchDir(const std::string& label = "") {
    static std::atomic<int> counter{0};
    std::string test = "notest";
    if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info())
      test = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : test)
      if (c == '/') c = '_';  // parameterised test names
    path_ =
        std::filesystem::path(::testing::TempDir()) / ("graspbench-" + test + (label.empty() ? "" : "-" + label) + "-" +
                                                       std::to_string(::getpid()) + "-" + std::to_string(++counter));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    const char* keep = std::getenv("GRASPBENCH_KEEP_TEST_OUTPUT");
    std::error_code ignored;
    if (!(keep && std::string(keep) == "1")) std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace graspbench_test
