// Jacquard grasp files (docs/datasets.md, `<prefix>_grasps.txt`): readJacquardGrasps() throws only
// std::runtime_error naming the file and line.
#include "fuzz_support.hpp"
#include "graspbench/detector/dataset.hpp"

using namespace graspbench_fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = writeInput("0_a_grasps.txt", data, size);
  rejectsOnlyWith<std::runtime_error>([&] { graspbench::readJacquardGrasps(file, [](const std::string&) {}); });
  return 0;
}
