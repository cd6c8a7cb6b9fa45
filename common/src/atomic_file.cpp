#include "graspbench/common/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <stdexcept>
#include <string>

namespace graspbench {
namespace fs = std::filesystem;

fs::path temporaryPathBeside(const fs::path& target) {
  static std::atomic<unsigned long long> counter{0};
  return target.string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(++counter);
}

void replaceFileAtomically(const fs::path& target, const std::function<void(const fs::path& temporary)>& write) {
  const fs::path tmp = temporaryPathBeside(target);
  std::error_code ignored;
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ignored);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ignored);
    throw std::runtime_error(target.string() + ": cannot replace it with " + tmp.string() + ": " + ec.message());
  }
}

void writeFileAtomically(const fs::path& target, std::string_view contents) {
  replaceFileAtomically(target, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp.string() + ": cannot open for writing");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) throw std::runtime_error(tmp.string() + ": write failed");
  });
}

}  // namespace graspbench
