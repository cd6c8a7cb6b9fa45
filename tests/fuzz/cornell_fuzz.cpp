// Cornell readers (docs/datasets.md): the rectangle files (pcdNNNNcpos.txt, cneg) and the ASCII point clouds
// (pcdNNNN.txt) throw only std::runtime_error naming the file and line. Every input goes to both readers.
#include "fuzz_support.hpp"
#include "graspbench/detector/dataset.hpp"

using namespace graspbench_fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto rectangles = writeInput("pcd0100cpos.txt", data, size);
  rejectsOnlyWith<std::runtime_error>(
      [&] { graspbench::readCornellRectangles(rectangles, [](const std::string&) {}); });
  const auto cloud = writeInput("pcd0100.txt", data, size);
  rejectsOnlyWith<std::runtime_error>([&] { graspbench::readCornellPointCloud(cloud, 640, 480); });
  return 0;
}
