// An external detector's reply line (`--detector exec`, docs/bring-your-own.md): parseExecReply() throws only
// DetectorFailure (the trial then records detector_error), whatever the process printed.
#include "fuzz_support.hpp"
#include "graspbench/detector/exec_detector.hpp"

using namespace graspbench_fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string line(reinterpret_cast<const char*>(data), size);
  rejectsOnlyWith<graspbench::DetectorFailure>([&] { graspbench::parseExecReply(line, "7"); });
  return 0;
}
