// URDF objects (docs/objects.md, "URDF objects"): loadUrdfObjectAsset() throws only InputError naming the file.
// The input is written as <scratch>/urdf_objects/input.urdf beside links to tests/data/objects/urdf_set, so a
// seed's meshes (step_block.obj, soap_bar.obj) load the real files.
#include "fuzz_support.hpp"
#include "graspbench/sim/diagnostics.hpp"
#include "graspbench/sim/object_asset.hpp"

using namespace graspbench_fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool linked = [] {
    linkFilesInScratch("urdf_objects", sourceDir() / "tests" / "data" / "objects" / "urdf_set");
    return true;
  }();
  (void)linked;
  const std::string file = writeInput("urdf_objects/input.urdf", data, size).string();
  rejectsOnlyWith<graspbench::sim::InputError>([&] { graspbench::sim::loadUrdfObjectAsset(file); });
  return 0;
}
