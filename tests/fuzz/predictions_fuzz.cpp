// Predictions file (docs/training.md, `eval --predictions`): readPredictions() throws only std::runtime_error
// naming the file, line and key.
#include "fuzz_support.hpp"
#include "graspbench/detector/predictions.hpp"

using namespace graspbench_fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = writeInput("predictions.jsonl", data, size);
  rejectsOnlyWith<std::runtime_error>([&] { graspbench::readPredictions(file); });
  return 0;
}
