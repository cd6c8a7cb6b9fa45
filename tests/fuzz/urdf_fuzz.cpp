// URDF loader (docs/robots.md): RobotModel::parseUrdf() throws only std::runtime_error naming the source. Mesh
// paths resolve beside <scratch>/robots/arm7/input.urdf, which links the shipped arm's files.
#include "fuzz_support.hpp"
#include "graspbench/sim/robot_model.hpp"

using namespace graspbench_fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string source = [] {
    linkFilesInScratch("robots/arm7", sourceDir() / "assets" / "robots" / "arm7");
    return (scratchDir() / "robots" / "arm7" / "input.urdf").string();
  }();
  const std::string xml(reinterpret_cast<const char*>(data), size);
  rejectsOnlyWith<std::runtime_error>([&] { graspbench::sim::RobotModel::parseUrdf(xml, source); });
  return 0;
}
