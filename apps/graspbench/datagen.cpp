// `graspbench datagen`: physics-labelled grasp datasets in the Cornell layout (docs/datasets.md).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numeric>
#include <optional>
#include <tuple>

#include "command_helpers.hpp"
#include "graspbench/trials/datagen.hpp"

namespace graspbench::cli {
namespace {

struct DatagenArgs {
  std::vector<std::string> scenes;
  std::vector<int> scene_images;
  std::string test_scene, out, shard = "0/1";
  trials::DatagenOptions options;
  bool overwrite = false;
};

void runDatagenCommand(const DatagenArgs& a) {
  trials::DatagenOptions o = a.options;
  std::tie(o.shard_index, o.shard_count) = parseShard(a.shard);
  if (a.scene_images.size() != a.scenes.size())
    throw UsageError("--images: expected one count per --scene (" + std::to_string(a.scenes.size()) + "), got " +
                     std::to_string(a.scene_images.size()));
  o.images = std::accumulate(a.scene_images.begin(), a.scene_images.end(), 0);
  if (a.scenes.size() > 1) o.scene_images = a.scene_images;
  try {  // before the scenes load (seconds); negative counts are refused here too
    trials::validateDatagenOptions(o, !a.test_scene.empty());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }

  std::vector<sim::Scene> train;
  for (const auto& file : a.scenes) train.push_back(loadSceneOrThrow(file));
  std::vector<const sim::Scene*> train_scenes;
  for (const auto& s : train) train_scenes.push_back(&s);
  std::optional<sim::Scene> test;
  if (o.test_images > 0) test = loadSceneOrThrow(a.test_scene);
  ensureWritableDirectory(a.out);
  const auto shard_dir = std::filesystem::path(a.out) /
                         ("shard-" + std::to_string(o.shard_index) + "-of-" + std::to_string(o.shard_count));
  if (std::filesystem::exists(shard_dir / "shard.json") && !a.overwrite)
    throw UsageError(shard_dir.string() + ": this shard is already made (use --overwrite to make it again)");
  if (a.overwrite) std::filesystem::remove_all(shard_dir);

  trials::DatagenSummary s;
  try {
    s = trials::runDatagen(train_scenes, test ? &*test : nullptr, a.out, o, &std::cerr, isatty(fileno(stderr)));
  } catch (const std::invalid_argument& e) {  // scenes that cannot share a dataset (their cameras)
    throw UsageError(e.what());
  }
  std::printf(
      "made %d images in %.1f s wall: %ld grasps tested (%.2f per second), %ld positive (%.1f%%), %ld not "
      "executable\n",
      s.images, s.wall_seconds, s.tested, s.tested_per_second, s.positives,
      s.tested ? 100.0 * double(s.positives) / double(s.tested) : 0.0, s.not_executable);
  if (!s.reasons.empty()) {
    std::printf("failure reasons:");
    for (const auto& [reason, count] : s.reasons) std::printf(" %s %ld", sim::toString(reason).c_str(), count);
    std::printf("\n");
  }
  if (s.combined)
    std::printf("dataset complete: %s (objects.json, splits.json, camera.json, datagen.json)\n", a.out.c_str());
  else
    std::printf("shard %d/%d done; the dataset's root files are written when the last shard finishes\n", o.shard_index,
                o.shard_count);
}

}  // namespace

void addDatagenCommand(CLI::App& app) {
  auto a = std::make_shared<DatagenArgs>();
  CLI::App* c = app.add_subcommand("datagen", "Make a physics-labelled grasp dataset (Cornell layout)");
  c->add_option("--scene", a->scenes,
                "Scene of the training images (its object pool: the training objects); repeat it to mix scenes, "
                "each with its --images count")
      ->required()
      ->check(CLI::ExistingFile)
      ->take_all();
  c->add_option("--images", a->scene_images,
                "Images of each training scene, in --scene order (split into train and val)")
      ->required()
      ->take_all();
  c->add_option("--test-scene", a->test_scene, "Scene of the test images (its pool: the held-out objects)")
      ->check(CLI::ExistingFile);
  c->add_option("--test-images", a->options.test_images, "Images of the test scene (split test)")
      ->capture_default_str();
  c->add_option("--seed", a->options.seed, "Run seed")->capture_default_str();
  c->add_option("--out", a->out, "Dataset folder")->required();
  c->add_option("--shard", a->shard, "Make only images N with N % n == i (i/n); shards combine in --out")
      ->capture_default_str();
  c->add_option("--jobs", a->options.jobs, "Worker threads")->capture_default_str();
  c->add_option("--grasps-per-object", a->options.grasps_per_object, "Candidates tested per object and image")
      ->capture_default_str();
  c->add_option("--test-grasps-per-object", a->options.test_grasps_per_object,
                "Candidates tested per object in test images (0 = --grasps-per-object)")
      ->capture_default_str();
  c->add_option("--perturbed", a->options.perturbed_fraction, "Share of perturbed (mostly failing) candidates")
      ->capture_default_str();
  c->add_option("--val-fraction", a->options.val_fraction, "Share of training-scene images held out as val")
      ->capture_default_str();
  c->add_flag("--point-cloud", a->options.write_point_cloud, "Also write Cornell's ASCII point clouds (15 MB each)");
  c->add_flag("--overwrite", a->overwrite, "Make this shard again if it exists");
  c->callback([a] { runDatagenCommand(*a); });
}

}  // namespace graspbench::cli
