// Physics throughput: simulation steps per second of the default scene, at rest and during a grasp.
#include <benchmark/benchmark.h>

#include <thread>

#include "graspbench/sim/grasp_execution.hpp"
#include "graspbench/sim/grasp_planner.hpp"
#include "graspbench/sim/rng.hpp"
#include "graspbench/sim/world_renderer.hpp"

using namespace graspbench::sim;

namespace {

const Scene& defaultScene() {
  static const Scene scene = Scene::load(std::string(GRASPBENCH_SOURCE_DIR) + "/scenes/default.yaml");
  return scene;
}

// One object settled on the table, the arm holding its home posture.
void BM_StepDefaultScene(benchmark::State& state) {
  TrialWorld world(defaultScene());
  auto rng = trialRng(1, 0, "placement");
  world.placeObjects(rng);
  for (auto _ : state) world.step();
  state.counters["steps_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["real_time_factor"] =
      benchmark::Counter(double(state.iterations()) * defaultScene().physics.timestep, benchmark::Counter::kIsRate);
  state.counters["cores"] = std::thread::hardware_concurrency();
}
BENCHMARK(BM_StepDefaultScene)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The frame a trial renders: the default scene (arm, table, one object) through WorldRenderer, with the sensor
// noise model on (arg 1) or off (arg 0). Real time is the frame's latency; CPU time sums llvmpipe's threads.
void BM_RenderDefaultSceneFrame(benchmark::State& state) {
  Scene scene = defaultScene();
  scene.noise.enabled = state.range(0) != 0;
  TrialWorld world(scene);
  auto rng = trialRng(1, 0, "placement");
  world.placeObjects(rng);
  WorldRenderer renderer(scene);
  auto noise = trialRng(1, 0, "noise");
  for (auto _ : state) {
    Frame frame = renderer.render(world, noise);
    benchmark::DoNotOptimize(frame.depth.data);
  }
  state.counters["cores"] = std::thread::hardware_concurrency();
}
BENCHMARK(BM_RenderDefaultSceneFrame)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// A whole scripted pick (placement, settle, approach, close, lift, 3 s hold, removal), per seeded placement.
void BM_GeometricPick(benchmark::State& state) {
  long long steps = 0;
  double sim_seconds = 0;
  int trial = 0;
  for (auto _ : state) {
    TrialWorld world(defaultScene());
    auto rng = trialRng(1, trial++, "placement");
    world.placeObjects(rng);
    GraspPose grasp;
    if (geometricGrasp(world, 0, grasp)) executeGrasp(world, 0, grasp);
    sim_seconds += world.time();
    steps += static_cast<long long>(world.time() / defaultScene().physics.timestep + 0.5);
  }
  state.counters["steps_per_s"] = benchmark::Counter(double(steps), benchmark::Counter::kIsRate);
  state.counters["real_time_factor"] = benchmark::Counter(sim_seconds, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GeometricPick)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(8);

}  // namespace

BENCHMARK_MAIN();
