// Scene YAML (docs/scenes.md): Scene::validate() never throws for bad input and Scene::load() throws only
// InputError, and the two agree. The input is written to <scratch>/scenes/input.yaml beside links to the
// project's assets/ and tests/, so the seeds' "../assets/..." references load the real robot and objects.
#include <cstdlib>

#include "fuzz_support.hpp"
#include "graspbench/sim/scene.hpp"

using namespace graspbench_fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool linked = [] {
    linkInScratch("assets", sourceDir() / "assets");
    linkInScratch("tests", sourceDir() / "tests");
    return true;
  }();
  (void)linked;
  const std::string file = writeInput("scenes/input.yaml", data, size).string();
  std::size_t problems = 0;
  rejectsOnlyWith<>([&] { problems = graspbench::sim::Scene::validate(file).size(); });
  bool loaded = false;
  rejectsOnlyWith<graspbench::sim::InputError>([&] {
    graspbench::sim::Scene::load(file);
    loaded = true;
  });
  if (loaded != (problems == 0)) {
    std::fprintf(stderr, "fuzz: validate() found %zu problem(s) but load() %s\n", problems,
                 loaded ? "succeeded" : "failed");
    std::abort();
  }
  return 0;
}
