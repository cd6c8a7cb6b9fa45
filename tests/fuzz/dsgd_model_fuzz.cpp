// DSGD model file container (docs/dsgd.md): readDsgdModelFile() throws only std::runtime_error naming the file.
// The weights themselves are a libtorch pickle behind a checksum, decoded by libtorch's own reader, so this
// target covers the project's part (magic, header, configuration, sizes, checksum) without libtorch.
#include "fuzz_support.hpp"
#include "graspbench/detector/dsgd_model_file.hpp"

using namespace graspbench_fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = writeInput("model.dsgd", data, size).string();
  rejectsOnlyWith<std::runtime_error>([&] { graspbench::readDsgdModelFile(file); });
  return 0;
}
