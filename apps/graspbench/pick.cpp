// graspbench pick: the scripted ground-truth pick (geometry grasp) on seeded placements.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "command_helpers.hpp"
#include "graspbench/sim/grasp_execution.hpp"
#include "graspbench/sim/grasp_planner.hpp"
#include "graspbench/sim/rng.hpp"

namespace graspbench::cli {

void addPickCommand(CLI::App& app) {
  struct Args {
    std::string scene;
    unsigned long long seed = 1;
    int count = 1;
    bool seed_given = false;
  };
  auto args = std::make_shared<Args>();
  auto* pick =
      app.add_subcommand("pick", "Place objects from a seed and pick one with a grasp computed from its geometry");
  pick->add_option("--scene", args->scene, "Scene YAML file")->required();
  auto* seed_opt = pick->add_option("--seed", args->seed, "Run seed (default: the scene's seed)");
  pick->add_option("--count", args->count, "Number of seeded placements (trial indices 0..count-1)")
      ->check(CLI::Range(1, 100000));
  pick->callback([args, seed_opt] {
    const sim::Scene scene = loadSceneOrThrow(args->scene);
    const unsigned long long seed = seed_opt->count() ? args->seed : scene.seed;
    int held = 0;
    const auto start = std::chrono::steady_clock::now();
    for (int trial = 0; trial < args->count; ++trial) {
      sim::TrialWorld world(scene);
      auto rng = sim::trialRng(seed, trial, "placement");
      world.placeObjects(rng);
      const int target = 0;
      sim::GraspPose grasp;
      std::string outcome;
      bool ok = false;
      if (!sim::geometricGrasp(world, target, grasp)) {
        outcome = "no geometric grasp fits the gripper";
      } else {
        const sim::ExecutionReport r = sim::executeGrasp(world, target, grasp);
        ok = r.held;
        char forces[96];
        std::snprintf(forces, sizeof forces, " (finger forces %.1f N / %.1f N)", r.after_close.left_n,
                      r.after_close.right_n);
        outcome =
            std::string(r.held ? "lifted and held 3.0 s" : "not held: " + sim::toString(r.reason) + ", " + r.detail) +
            forces;
      }
      held += ok;
      std::cout << "placement " << trial << " (seed " << seed << "), object " << world.objectAsset(target).spec.name
                << ": " << outcome << "\n";
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("held %d of %d (%.1f%%) in %.1f s\n", held, args->count, 100.0 * held / args->count, wall);
  });
}

}  // namespace graspbench::cli
