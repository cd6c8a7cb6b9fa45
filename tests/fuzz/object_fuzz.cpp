// Object asset YAML (docs/objects.md): loadObjectSpec() throws only InputError, loadObjectAsset() only
// InputError or std::runtime_error naming the files. The input is written beside links to every shipped object
// file and the test cube, so a seed's "mesh: banana_01.obj" loads the real mesh.
#include "fuzz_support.hpp"
#include "graspbench/sim/diagnostics.hpp"
#include "graspbench/sim/object_asset.hpp"

using namespace graspbench_fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool linked = [] {
    linkFilesInScratch("objects", sourceDir() / "assets" / "objects");
    linkFilesInScratch("objects", sourceDir() / "tests" / "data" / "objects");
    return true;
  }();
  (void)linked;
  const std::string file = writeInput("objects/input.yaml", data, size).string();
  bool spec_ok = false;
  rejectsOnlyWith<graspbench::sim::InputError>([&] {
    graspbench::sim::loadObjectSpec(file);
    spec_ok = true;
  });
  if (spec_ok) rejectsOnlyWith<std::runtime_error>([&] { graspbench::sim::loadObjectAsset(file); });
  return 0;
}
