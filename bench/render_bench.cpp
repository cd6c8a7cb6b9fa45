// Frames per second of RGB + depth + mask rendering at 640×480 for a tabletop-like scene:
// a table, a ~20k-triangle arm made of primitives and 1–5 objects of ~2k triangles each.
// llvmpipe's rasteriser threads follow LP_NUM_THREADS (default: the number of cores).
#include <benchmark/benchmark.h>

#include <random>

#include "graspbench/render/frame_io.hpp"
#include "graspbench/render/renderer.hpp"
#include "graspbench/render/sensor_noise.hpp"

using namespace graspbench::sim;

namespace {

Eigen::Isometry3d pose(const Eigen::Vector3d& t, double yaw = 0, double pitch = 0) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translate(t);
  p.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  return p;
}

struct Scene {
  std::vector<DrawItem> items;
  size_t triangles = 0;
  PinholeCamera camera;
};

Scene buildScene(Renderer& renderer, int objects) {
  Scene s;
  std::vector<size_t> tris;
  auto add = [&](const RenderMesh& m) {
    tris.push_back(m.indices.size() / 3);
    return renderer.addMesh(m);
  };
  auto draw = [&](MeshId id, const Eigen::Isometry3d& p, uint16_t instance) {
    s.items.push_back({id, p, Eigen::Vector3d::Ones(), instance});
    s.triangles += tris[id];
  };
  const MeshId table = add(makeBoxMesh({1.2f, 0.8f, 0.05f}, {0.55f, 0.45f, 0.35f, 1.f}));
  const MeshId link = add(makeCylinderMesh(0.06f, 0.3f, 160, {0.9f, 0.9f, 0.92f, 1.f}));  // 640 triangles
  const MeshId joint = add(makeSphereMesh(0.07f, 48, 24, {0.2f, 0.2f, 0.25f, 1.f}));      // 2208 triangles
  const MeshId finger = add(makeBoxMesh({0.02f, 0.02f, 0.05f}, {0.2f, 0.2f, 0.2f, 1.f}));
  const MeshId object_meshes[3] = {add(makeSphereMesh(0.04f, 32, 32, {0.8f, 0.2f, 0.2f, 1.f})),        // 1984
                                   add(makeCylinderMesh(0.03f, 0.12f, 500, {0.2f, 0.6f, 0.9f, 1.f})),  // 2000
                                   add(makeSphereMesh(0.05f, 32, 32, {0.3f, 0.8f, 0.3f, 1.f}))};
  draw(table, pose({0, 0, -0.025}), 1);
  // An arm standing at the table's far edge and reaching over it: 7 links (0.21 m: scaled cylinders) and 8 joints.
  const double pitches[7] = {0.0, 0.2, 1.2, 1.7, 2.2, 2.5, 2.9};
  const Eigen::Vector3d link_scale(1.0, 1.0, 0.7);
  Eigen::Vector3d p(-0.5, 0.0, 0.0);
  for (int i = 0; i < 8; ++i) {
    draw(joint, pose(p), 2);
    if (i == 7) break;
    const Eigen::Isometry3d l = pose(p, 0.1 * i, pitches[i]) * pose({0, 0, 0.105});
    s.items.push_back({link, l, link_scale, 2});
    s.triangles += tris[link];
    p = l * Eigen::Vector3d(0, 0, 0.105);
  }
  draw(finger, pose(p + Eigen::Vector3d(0, 0.03, -0.06)), 2);
  draw(finger, pose(p + Eigen::Vector3d(0, -0.03, -0.06)), 2);
  for (int k = 0; k < objects; ++k)
    draw(object_meshes[k % 3], pose({0.05 + 0.1 * (k % 3), -0.2 + 0.12 * k, 0.06}), static_cast<uint16_t>(10 + k));
  s.camera.world_from_camera = PinholeCamera::lookAt({0.75, 0.0, 0.75}, {0.05, 0.0, 0.0}, {0, 0, 1});
  return s;
}

void renderTabletop(benchmark::State& state, bool cull) {
  RendererOptions options;
  options.cull_back_faces = cull;  // closed meshes only
  Renderer renderer(options);
  const Scene scene = buildScene(renderer, static_cast<int>(state.range(0)));
  size_t arm_px = 0;
  int drawn = 0;
  Frame f;
  for (auto _ : state) {
    renderer.render(scene.camera, scene.items, f);
    benchmark::DoNotOptimize(f.depth.data);
    state.PauseTiming();
    arm_px = static_cast<size_t>(cv::countNonZero(f.mask == 2));
    drawn = renderer.lastDrawnItemCount();
    state.ResumeTiming();
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["triangles"] = static_cast<double>(scene.triangles);
  state.counters["arm_px"] = static_cast<double>(arm_px);
  state.counters["drawn_items"] = drawn;
  int closed = 0;
  for (int id = 0; id < renderer.meshCount(); ++id) closed += renderer.meshIsClosed(id);
  state.counters["closed_meshes"] = closed;
}

// Default options: back faces of closed meshes culled, items outside the view skipped.
void BM_RenderTabletop(benchmark::State& state) { renderTabletop(state, true); }
// Every triangle rasterised from both sides, for comparison.
void BM_RenderTabletopTwoSided(benchmark::State& state) { renderTabletop(state, false); }

// A fresh Frame per call (allocation and first-touch page faults included), as Renderer::render(camera, items).
void BM_RenderTabletopNewFrame(benchmark::State& state) {
  Renderer renderer;
  const Scene scene = buildScene(renderer, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    Frame f = renderer.render(scene.camera, scene.items);
    benchmark::DoNotOptimize(f.depth.data);
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_DepthNoise(benchmark::State& state) {
  Renderer renderer;
  const Scene scene = buildScene(renderer, 3);
  const Frame clean = renderer.render(scene.camera, scene.items);
  DepthNoiseOptions noise;
  noise.enabled = true;
  std::mt19937_64 rng(1);
  for (auto _ : state) {
    Frame f = clean;
    f.depth = clean.depth.clone();
    applyDepthNoise(f, noise, rng);
    benchmark::DoNotOptimize(f.depth.data);
  }
}

}  // namespace

// Real time gives the frame rate; process CPU time (all llvmpipe threads) shows the work per frame.
BENCHMARK(BM_RenderTabletop)->Arg(1)->Arg(5)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderTabletopTwoSided)
    ->Arg(1)
    ->Arg(5)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderTabletopNewFrame)->Arg(5)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DepthNoise)->UseRealTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
