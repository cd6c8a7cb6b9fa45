// DSGD inference cost per configuration: ms per 640×480 frame (RGD conversion, crop/resize, all four
// networks, proposals, peak finding, mapping back), parameter counts, and the FLOP rate of the base
// networks against the machine's ~200 GFLOP/s fp32 ceiling.
//   build/bench/dsgd_bench                      (all configurations; the large ones run 2 iterations)
//   build/bench/dsgd_bench --benchmark_filter=cpu-small
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include <opencv2/imgproc.hpp>

#include "graspbench/common/cores.hpp"
#include "graspbench/detector/dsgd.hpp"

namespace {
using namespace graspbench;

constexpr double kMachineGflops = 200.0;  // OpenBLAS sgemm ceiling measured on the 2-core machine

RgbdImage scene() {
  RgbdImage im;
  im.intrinsics = {640, 480, 570.3, 570.3, 319.5, 239.5};
  im.rgb = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  im.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(0.7f));
  const cv::RotatedRect block({330.f, 250.f}, {180.f, 60.f}, 25.f);
  cv::Point2f p[4];
  block.points(p);
  std::vector<cv::Point> poly(p, p + 4);
  cv::fillConvexPoly(im.rgb, poly, cv::Scalar(200, 60, 40));
  cv::fillConvexPoly(im.depth, poly, cv::Scalar(0.65f));
  return im;
}

// state.range(0) = intra-op threads.
void detectFrame(benchmark::State& state, const std::string& name) {
  DsgdOptions options;
  options.threads = int(state.range(0));
  DsgdDetector detector(DsgdModel::create(DsgdConfig::named(name), 1), options);
  const RgbdImage im = scene();
  detector.detectAll(im);  // warm-up (allocations, oneDNN primitive caches)
  for (auto _ : state) benchmark::DoNotOptimize(detector.detectAll(im));
  const auto& m = detector.model();
  state.counters["input"] = m.config().input_size;
  state.counters["params_M"] = double(m.parameterCount()) / 1e6;
  state.counters["ggpn_M"] = double(m.parameterCount("ggpn")) / 1e6;
  state.counters["gen_M"] = double(m.parameterCount("gen")) / 1e6;
  state.counters["pgn_M"] = double(m.parameterCount("pgn")) / 1e6;
  state.counters["rgn_M"] = double(m.parameterCount("rgn")) / 1e6;
  state.counters["threads"] = options.threads;
}

// The shipped model (assets/models/dsgd-cpu-small.dsgd) through DsgdDetector::detect, the call a trial makes,
// on one intra-op thread as each of `--jobs 2` workers has: state.range(0) = DsgdOptions::cascade, state.range(1) = 0
// turns the placement check off.
void shippedModel(benchmark::State& state) {
  const std::string path = std::string(GRASPBENCH_SOURCE_DIR) + "/assets/models/dsgd-cpu-small.dsgd";
  DsgdOptions options;
  options.threads = 1;
  options.cascade = state.range(0) != 0;
  if (state.range(1) == 0) options.placement_candidates = 0;
  DsgdDetector detector(DsgdModel::load(path), options);
  RgbdImage im = scene();
  im.table_depth = 0.7;  // as a trial's frame has it (the placement check reads heights from it)
  detector.detect(im);
  std::size_t candidates = 0;
  for (auto _ : state) candidates = detector.detect(im).size();
  state.counters["candidates"] = double(candidates);
}

// What DSGD's placement check adds to a frame: heights above the table, the object mask, the regions and one
// grasp's place along its object. state.range(0) = 1: the table's depth is given (a trial's frame), 0: RANSAC.
void placementCheck(benchmark::State& state) {
  RgbdImage im = scene();
  if (state.range(0)) im.table_depth = 0.7;
  GraspPlacement placement;
  for (auto _ : state) {
    const ObjectRegions regions(objectMask(heightAboveSupport(im), 0.005));
    placement = regions.placement(400, 280, 15);
    // (Not DoNotOptimize on the double: this libbenchmark's "+m,r" constraint garbled it.)
    benchmark::ClobberMemory();
  }
  state.counters["end_offset"] = placement.end_offset;  // 0.84: near the block's end
}

void baseNetworks(benchmark::State& state, const std::string& name) {
  DsgdOptions options;
  options.threads = int(state.range(0));
  DsgdDetector detector(DsgdModel::create(DsgdConfig::named(name), 1), options);  // sets the thread count
  auto& model = const_cast<DsgdModel&>(detector.model());
  model.timeBaseForwardMs(1);  // warm-up
  double total_ms = 0;
  for (auto _ : state) {
    const double ms = model.timeBaseForwardMs(1);
    total_ms += ms;
    state.SetIterationTime(ms / 1000.0);
  }
  const double gflop = 2.0 * model.baseNetworkMacs() / 1e9;  // four base networks, one frame
  const double per_frame_s = total_ms / 1000.0 / double(state.iterations());
  state.counters["base_GFLOP"] = gflop;
  state.counters["GFLOP_per_s"] = gflop / per_frame_s;
  state.counters["fraction_of_200"] = gflop / per_frame_s / kMachineGflops;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const int cores = usableCores();
  for (const auto& name : DsgdConfig::names()) {
    const bool big = name != "cpu-small";
    auto* d = benchmark::RegisterBenchmark(("DetectFrame/" + name).c_str(), detectFrame, name)
                  ->Unit(benchmark::kMillisecond)
                  ->ArgName("threads");
    auto* b = benchmark::RegisterBenchmark(("BaseNetworks/" + name).c_str(), baseNetworks, name)
                  ->Unit(benchmark::kMillisecond)
                  ->ArgName("threads")
                  ->UseManualTime();
    // One thread and all cores: on a shared machine, per-op thread barriers can cost more than they gain.
    for (int t : {1, cores}) {
      d->Arg(t), b->Arg(t);
      if (cores == 1) break;
    }
    if (big) d->Iterations(2), b->Iterations(2);
  }
  benchmark::RegisterBenchmark("PlacementCheck", placementCheck)
      ->ArgName("table_depth")
      ->Arg(0)
      ->Arg(1)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("ShippedModel", shippedModel)
      ->ArgNames({"cascade", "placement"})
      ->Args({0, 1})
      ->Args({1, 1})
      ->Args({1, 0})
      ->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
