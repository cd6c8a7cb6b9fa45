// Trial throughput: N trials of the default scene with the analytic detector, by number of jobs.
// Counters: trials per second of wall time, the physics real-time factor and the share of wall time per
// stage (reset, render, detect, execute), read back from the run's summary.json.
// Datagen throughput: physics-tested grasps per second of wall time for images of the training scene.
// RectToPose: one rectangle -> grasp pose conversion on a synthetic frame (a box 5 cm above the table under the
// default camera) whose pads the opening must be widened to clear, with and without the pads' side clearance.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "graspbench/trials/datagen.hpp"
#include "graspbench/trials/perception.hpp"
#include "graspbench/trials/runner.hpp"

namespace {

const graspbench::sim::Scene& defaultScene() {
  static const graspbench::sim::Scene scene =
      graspbench::sim::Scene::load(std::string(GRASPBENCH_SOURCE_DIR) + "/scenes/default.yaml");
  return scene;
}

void BM_AnalyticTrials(benchmark::State& state) {
  const auto& scene = defaultScene();
  const auto dir = std::filesystem::temp_directory_path() / "graspbench_trials_bench";
  graspbench::trials::RunOptions o;
  o.detector = "analytic";
  o.trials = static_cast<int>(state.range(0));
  o.jobs = static_cast<int>(state.range(1));
  o.seed = 1;
  o.out_dir = dir.string();
  o.overwrite = true;
  o.thumbnails = false;
  graspbench::trials::RunResult r;
  for (auto _ : state) r = graspbench::trials::runTrials(scene, o);
  std::ifstream in(r.summary_path);
  const auto s = nlohmann::json::parse(in);
  state.counters["trials_per_s"] = r.trials / r.wall_seconds;
  state.counters["success_rate"] = r.success_rate;
  state.counters["real_time_factor"] = s["real_time_factor"].get<double>();
  for (const char* stage : {"reset", "render", "detect", "execute"})
    state.counters[std::string("share_") + stage] = s["stage_share"][stage].get<double>();
}

void BM_Datagen(benchmark::State& state) {
  static const graspbench::sim::Scene scene =
      graspbench::sim::Scene::load(std::string(GRASPBENCH_SOURCE_DIR) + "/scenes/train_single.yaml");
  const auto dir = std::filesystem::temp_directory_path() / "graspbench_datagen_bench";
  graspbench::trials::DatagenOptions o;
  o.images = static_cast<int>(state.range(0));
  o.jobs = static_cast<int>(state.range(1));
  o.seed = 1;
  graspbench::trials::DatagenSummary r;
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    r = graspbench::trials::runDatagen(scene, nullptr, dir, o);
  }
  std::filesystem::remove_all(dir);
  state.counters["grasps_tested"] = static_cast<double>(r.tested);
  state.counters["grasps_tested_per_s"] = r.tested_per_second;
}

void BM_RectToPose(benchmark::State& state) {
  graspbench::sim::PinholeCamera camera;  // the default scene's: 0.85 m above the table top, looking down
  camera.world_from_camera = graspbench::sim::PinholeCamera::lookAt({0.55, 0.0, 1.25}, {0.55, 0.0, 0.4}, {1, 0, 0});
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.85f));
  depth(cv::Rect(380, 280, 41, 41)).setTo(0.80f);
  graspbench::GraspRect rect;
  rect.x = 400, rect.y = 300, rect.width = 28.515, rect.height = 10, rect.angle = 0;  // 50 mm: widened to clear
  graspbench::trials::RectToPoseOptions o;
  o.pad_side_clearance = 0.001 * static_cast<double>(state.range(0));
  double opening = 0;
  for (auto _ : state) {
    const auto rp = graspbench::trials::rectToPose(rect, camera, depth, 0.4, {}, o);
    benchmark::DoNotOptimize(rp);
    opening = rp.pose ? rp.pose->opening : 0;
  }
  state.counters["opening_mm"] = 1000 * opening;
}

}  // namespace

BENCHMARK(BM_RectToPose)->ArgName("side_clearance_mm")->Arg(0)->Arg(3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Datagen)->Args({8, 2})->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_AnalyticTrials)->Args({20, 1})->Args({20, 2})->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_MAIN();
