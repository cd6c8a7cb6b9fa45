#include "graspbench/common/fnv1a.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace graspbench {

std::string Fnv1a64::hex() const { return hex64(state_); }

std::string hex64(std::uint64_t value) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(value));
  return buf;
}

void addFileBytes(Fnv1a64& hash, const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read the file to hash it");
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    hash.add(buf, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw std::runtime_error(file.string() + ": read failed while hashing it");
}

std::string fileFnv1a64(const std::filesystem::path& file) {
  Fnv1a64 h;
  addFileBytes(h, file);
  return h.hex();
}

}  // namespace graspbench
