// graspbench render: one frame set of a seeded placement.
#include <iostream>

#include "command_helpers.hpp"
#include "graspbench/render/frame_io.hpp"
#include "graspbench/sim/rng.hpp"
#include "graspbench/sim/world_renderer.hpp"

namespace graspbench::cli {

void addRenderCommand(CLI::App& app) {
  struct Args {
    std::string scene, out;
    unsigned long long seed = 1;
    unsigned long long trial = 0;
  };
  auto args = std::make_shared<Args>();
  auto* render = app.add_subcommand("render", "Render the RGB-D frame set of a seeded placement");
  render->add_option("--scene", args->scene, "Scene YAML file")->required();
  auto* seed_opt = render->add_option("--seed", args->seed, "Run seed (default: the scene's seed)");
  render->add_option("--trial", args->trial, "Trial index within the run (default 0)");
  render->add_option("--out", args->out, "Output folder")->required();
  render->callback([args, seed_opt] {
    const sim::Scene scene = loadSceneOrThrow(args->scene);
    ensureWritableDirectory(args->out);
    const unsigned long long seed = seed_opt->count() ? args->seed : scene.seed;
    sim::TrialWorld world(scene);
    auto placement = sim::trialRng(seed, args->trial, "placement");
    world.placeObjects(placement);
    sim::WorldRenderer renderer(scene);
    auto noise = sim::trialRng(seed, args->trial, "noise");
    const sim::Frame frame = renderer.render(world, noise);
    sim::writeFrameSet(args->out, frame);
    std::cout << "wrote rgb.png, depth.png, depth.tiff, mask.png, camera.json, depth_preview.png to " << args->out
              << "\n";
  });
}

}  // namespace graspbench::cli
