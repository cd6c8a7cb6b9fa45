#include "cli_common.hpp"

#include <fstream>

namespace graspbench::cli {

void ensureWritableDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw UsageError(dir + ": cannot create output folder: " + ec.message());
  const auto probe = std::filesystem::path(dir) / ".graspbench_write_test";
  {
    std::ofstream out(probe);
    if (!out) throw UsageError(dir + ": output folder is not writable");
  }
  std::filesystem::remove(probe, ec);
}

}  // namespace graspbench::cli
