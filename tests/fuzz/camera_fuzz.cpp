// camera.json (docs/rendering.md, docs/datasets.md): readCameraFile() throws only std::invalid_argument naming
// the file and key, whether all intrinsics are required (frame sets) or not (datasets).
#include "fuzz_support.hpp"
#include "graspbench/common/camera_file.hpp"

using namespace graspbench_fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = writeInput("camera.json", data, size);
  for (const bool require : {true, false}) {
    graspbench::CameraFileOptions options;
    options.require_intrinsics = require;
    rejectsOnlyWith<std::invalid_argument>([&] { graspbench::readCameraFile(file, options); });
  }
  return 0;
}
