// Physics-labelled data generation: labels agree with the arm's execution, rectangles lie on the object,
// shards combine into one readable Cornell dataset equal to an unsharded run's, and the same seed gives the
// same labels.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "graspbench/detector/dataset.hpp"
#include "graspbench/sim/grasp_execution.hpp"
#include "graspbench/trials/datagen.hpp"

#include "support/test_scratch.hpp"
#include "support/cube_scenes.hpp"

using namespace graspbench;
namespace fs = std::filesystem;

namespace {

const sim::Scene& cubeScene() { return graspbench_test::cubeCameraScene(); }

trials::DatagenOptions smallOptions() {
  trials::DatagenOptions o;
  o.images = 2;
  o.seed = 7;
  o.grasps_per_object = 6;
  o.perturbed_fraction = 1.0 / 3.0;  // 4 antipodal + 2 perturbed
  return o;
}

}  // namespace

TEST(Datagen, PositivesAreConfirmedByTheArmWhenReplayed) {
  const sim::Scene& scene = cubeScene();
  const sim::FreeGripper gripper(scene);
  sim::WorldRenderer renderer(scene);
  const trials::GeneratedImage img = trials::generateImage(scene, gripper, renderer, smallOptions(), 0);
  ASSERT_EQ(img.objects.size(), 1u);
  ASSERT_EQ(img.grasps.size(), 6u);
  int replayed = 0, confirmed = 0;
  for (const trials::TestedGrasp& g : img.grasps) {
    if (!g.success) continue;
    // An antipodal positive's centre is on the cube in the instance mask (a perturbed one, moved up to 30 mm
    // along the jaw, may hold the cube by its edge with its centre beside it).
    const int u = static_cast<int>(std::lround(g.rect.x)), v = static_cast<int>(std::lround(g.rect.y));
    if (!g.perturbed) {
      EXPECT_EQ(img.frame.mask.at<uint16_t>(v, u), sim::mask_id::kFirstObject) << "rect centre " << u << "," << v;
    }
    // The same grasp executed by the arm, on the cube where datagen saw it.
    sim::TrialWorld world(scene);
    world.addObject(img.objects[0].asset_index, img.objects[0].pose);
    const sim::ExecutionReport report = sim::executeGrasp(world, 0, g.pose);
    ++replayed;
    confirmed += report.success;
    EXPECT_TRUE(report.success) << "datagen positive failed on the arm: " << report.detail;
  }
  EXPECT_GE(replayed, 3) << "the cube's antipodal candidates should mostly hold";
  EXPECT_EQ(confirmed, replayed);
}

TEST(Datagen, PerturbedCandidatesAcrossTheCubeAreMostlyNegatives) {
  const sim::Scene& scene = cubeScene();
  const sim::FreeGripper gripper(scene);
  sim::WorldRenderer renderer(scene);
  trials::DatagenOptions o = smallOptions();
  o.grasps_per_object = 6;
  o.perturbed_fraction = 1.0;
  const trials::GeneratedImage img = trials::generateImage(scene, gripper, renderer, o, 1);
  ASSERT_EQ(img.grasps.size(), 6u);
  int failures = 0;
  for (const auto& g : img.grasps) {
    EXPECT_TRUE(g.perturbed);
    failures += !g.success;
    if (!g.success) {
      EXPECT_NE(g.reasonCode(), "none");
      EXPECT_EQ(g.reason == sim::FailureReason::None, !g.executable);
      EXPECT_EQ(g.reasonCode(),
                g.executable ? sim::toString(g.reason) : "not_executable: " + trials::toString(g.rejection));
    }
  }
  // Turned 30–90° off a face normal, or moved 15–30 mm off the centre of a 50 mm cube: most cannot hold.
  EXPECT_GE(failures, 3);
}

TEST(Datagen, SameSeedSameLabels) {
  const sim::Scene& scene = cubeScene();
  const sim::FreeGripper gripper(scene);
  sim::WorldRenderer renderer(scene);
  const auto a = trials::generateImage(scene, gripper, renderer, smallOptions(), 1);
  const auto b = trials::generateImage(scene, gripper, renderer, smallOptions(), 1);
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_EQ(a.grasps[i].rect.x, b.grasps[i].rect.x);
    EXPECT_EQ(a.grasps[i].rect.angle, b.grasps[i].rect.angle);
    EXPECT_EQ(a.grasps[i].success, b.grasps[i].success);
  }
}

TEST(Datagen, ShardsCombineIntoOneCornellDataset) {
  const graspbench_test::ScratchDir scratch;
  const fs::path out = scratch / "shards";
  const sim::Scene& scene = cubeScene();
  trials::DatagenOptions o = smallOptions();
  o.images = 2;
  o.test_images = 1;
  o.grasps_per_object = 3;
  o.test_grasps_per_object = 5;  // denser labels on the test image
  o.perturbed_fraction = 0.0;
  o.shard_count = 2;
  o.shard_index = 0;
  EXPECT_FALSE(trials::runDatagen(scene, &scene, out, o).combined);  // shard 1 is not made yet
  EXPECT_FALSE(fs::exists(out / "splits.json"));
  o.shard_index = 1;
  const auto s1 = trials::runDatagen(scene, &scene, out, o);
  EXPECT_TRUE(s1.combined);
  EXPECT_EQ(s1.images, 1);  // image 1 of 0..2

  const Dataset data = readCornell(out);
  ASSERT_EQ(data.size(), 3u);
  EXPECT_EQ(data.samples[0].id, "pcd0000");
  EXPECT_EQ(data.samples[2].id, "pcd0002");
  for (const auto& s : data.samples) {
    EXPECT_EQ(s.object, "cube_1kg");
    EXPECT_EQ(s.positives.size() + s.negatives.size(), s.id == "pcd0002" ? 5u : 3u) << s.id;
  }
  const Splits splits = readSplits(out / "splits.json");
  ASSERT_TRUE(splits.ids.count("test"));
  EXPECT_EQ(splits.ids.at("test"), std::vector<std::string>{"pcd0002"});
  std::ifstream in(out / "datagen.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["images_made"], 3);
  EXPECT_EQ(summary["test_grasps_per_object"], 5);
  EXPECT_GT(summary["grasps_tested_per_second"].get<double>(), 0.0);
  // The depth written is range; converted back to axial it matches the table plane under the camera (0.85 m).
  const CameraIntrinsics k{320, 240, 285.15, 285.15, 159.5, 119.5};
  const cv::Mat axial = data.loadAxialDepth(0, k);
  EXPECT_NEAR(axial.at<float>(5, 5), 0.85, 1e-3);

  // One unsharded run labels every image exactly as the two shards did: an image's draws depend only on
  // the seed and its number, so the recipe may be run in shards.
  const fs::path single_out = scratch / "single";
  o.shard_count = 1;
  o.shard_index = 0;
  EXPECT_TRUE(trials::runDatagen(scene, &scene, single_out, o).combined);
  const Dataset single = readCornell(single_out);
  ASSERT_EQ(single.size(), data.size());
  auto same = [](const std::vector<GraspRect>& a, const std::vector<GraspRect>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].angle != b[i].angle || a[i].width != b[i].width ||
          a[i].height != b[i].height)
        return false;
    return true;
  };
  for (std::size_t i = 0; i < data.size(); ++i) {
    EXPECT_EQ(single.samples[i].id, data.samples[i].id);
    EXPECT_TRUE(same(single.samples[i].positives, data.samples[i].positives)) << data.samples[i].id;
    EXPECT_TRUE(same(single.samples[i].negatives, data.samples[i].negatives)) << data.samples[i].id;
  }
}

TEST(Datagen, RejectsBadOptions) {
  const sim::Scene& scene = cubeScene();
  const graspbench_test::ScratchDir scratch;
  trials::DatagenOptions o = smallOptions();
  o.test_images = 1;
  EXPECT_THROW(trials::runDatagen(scene, nullptr, scratch.path(), o), std::invalid_argument);
  o = smallOptions();
  o.shard_index = 2;
  o.shard_count = 2;
  EXPECT_THROW(trials::runDatagen(scene, nullptr, scratch.path(), o), std::invalid_argument);
  o = smallOptions();
  o.test_grasps_per_object = -1;
  EXPECT_THROW(trials::validateDatagenOptions(o, false), std::invalid_argument);
  o = smallOptions();
  o.val_fraction = 1.01;
  EXPECT_THROW(trials::validateDatagenOptions(o, false), std::invalid_argument);
}

TEST(Datagen, ValFractionOnePutsEveryTrainingSceneImageInVal) {
  // A calibration set (scenes/val_single.yaml with --val-fraction 1) is all val; test images stay test.
  trials::DatagenOptions o = smallOptions();
  o.images = 200, o.test_images = 3, o.val_fraction = 1;
  EXPECT_NO_THROW(trials::validateDatagenOptions(o, true));
  for (int n = 0; n < o.images; ++n) EXPECT_EQ(trials::datagenSplit(o, n), "val") << n;
  for (int n = o.images; n < o.images + o.test_images; ++n) EXPECT_EQ(trials::datagenSplit(o, n), "test") << n;
  // At 0.1 about a tenth goes to val (binomial, 200 draws: 20 ± 4.2).
  o.val_fraction = 0.1;
  int val = 0;
  for (int n = 0; n < o.images; ++n) val += trials::datagenSplit(o, n) == "val";
  EXPECT_GT(val, 5);
  EXPECT_LT(val, 40);
}

TEST(Datagen, SeveralTrainingScenesMakeTheirImagesInOrder) {
  // Images 0–1 of the one-cube scene, image 2 of the two-cube scene: each image is drawn by its own scene
  // from the seed and its number alone, so images 0–1 equal a one-scene run's.
  const sim::Scene& one = cubeScene();
  const sim::Scene two =
      sim::Scene::load(std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/two_cubes_camera.yaml");
  const graspbench_test::ScratchDir scratch;
  trials::DatagenOptions o = smallOptions();
  o.images = 3;
  o.scene_images = {2, 1};
  EXPECT_EQ(trials::datagenTrainingScene(o, 0), 0);
  EXPECT_EQ(trials::datagenTrainingScene(o, 1), 0);
  EXPECT_EQ(trials::datagenTrainingScene(o, 2), 1);
  const fs::path mixed = scratch.path() / "mixed";
  ASSERT_TRUE(trials::runDatagen({&one, &two}, nullptr, mixed, o).combined);
  std::vector<nlohmann::json> records;
  std::ifstream lines(mixed / "shard-0-of-1" / "grasps.jsonl");
  for (std::string line; std::getline(lines, line);) records.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0]["scene"], one.path);
  EXPECT_EQ(records[1]["scene"], one.path);
  EXPECT_EQ(records[2]["scene"], two.path);
  EXPECT_EQ(records[0]["objects"].size(), 1u);
  EXPECT_EQ(records[2]["objects"].size(), 2u);
  // Both cubes of image 2 get candidates, each labelled with its own object index.
  std::set<int> labelled;
  for (const auto& g : records[2]["grasps"]) labelled.insert(g["object_index"].get<int>());
  EXPECT_EQ(labelled, (std::set<int>{0, 1}));
  std::ifstream datagen_json(mixed / "datagen.json");
  const auto summary = nlohmann::json::parse(datagen_json);
  ASSERT_EQ(summary["train_scenes"].size(), 2u);
  EXPECT_EQ(summary["train_scenes"][1]["images"], 1);

  trials::DatagenOptions single = smallOptions();
  single.images = 2;
  const fs::path alone = scratch.path() / "alone";
  ASSERT_TRUE(trials::runDatagen(one, nullptr, alone, single).combined);
  const auto a = readCornell(mixed);
  const auto b = readCornell(alone);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 2u);
  for (std::size_t i = 0; i < b.size(); ++i) {
    ASSERT_EQ(a.samples[i].positives.size(), b.samples[i].positives.size()) << i;
    for (std::size_t k = 0; k < b.samples[i].positives.size(); ++k)
      EXPECT_EQ(a.samples[i].positives[k].x, b.samples[i].positives[k].x) << i;
  }
}

TEST(Datagen, TrainingScenesMustShareTheCamera) {
  const sim::Scene& one = cubeScene();
  sim::Scene wider = cubeScene();
  wider.camera.width = 640;
  wider.path = "wider.yaml";
  const graspbench_test::ScratchDir scratch;
  trials::DatagenOptions o = smallOptions();
  o.images = 2;
  o.scene_images = {1, 1};
  try {
    trials::runDatagen({&one, &wider}, nullptr, scratch.path(), o);
    FAIL() << "expected the camera mismatch to be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wider.yaml"), std::string::npos) << e.what();
  }
  o.scene_images = {1, 2};  // sums to 3, not images = 2
  EXPECT_THROW(trials::validateDatagenOptions(o, false), std::invalid_argument);
  o.scene_images = {2};
  EXPECT_THROW(trials::runDatagen({&one, &one}, nullptr, scratch.path(), o), std::invalid_argument);
}

TEST(Datagen, ObjectsPlacementRemovedAreNotLabelled) {
  // Two cubes piled into a box whose far half lies outside the workspace: when the walls go, a cube whose
  // centre ends up beyond it is removed. The image then lists the cube that stayed, and every candidate is
  // drawn on and labelled with it, at its own index.
  sim::Scene scene = sim::Scene::load(std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/two_cubes_camera.yaml");
  scene.placement.mode = sim::PlacementMode::Pile;
  scene.placement.region_min = {0.48, -0.12};
  scene.placement.region_max = {0.62, 0.12};
  scene.workspace.max.y() = 0.0;
  const sim::FreeGripper gripper(scene);
  sim::WorldRenderer renderer(scene);
  trials::DatagenOptions o = smallOptions();
  o.grasps_per_object = 3;
  o.perturbed_fraction = 0;
  int checked = 0;
  for (int number = 0; number < 12 && checked == 0; ++number) {
    const auto img = trials::generateImage(scene, gripper, renderer, o, number);
    ASSERT_EQ(img.objects.size(), img.object_names.size()) << number;
    if (img.objects.size() != 1) continue;
    EXPECT_LE(img.objects[0].pose.translation().y(), 0.0) << number;  // the one left is inside the workspace
    ASSERT_FALSE(img.grasps.empty()) << number;
    for (const auto& g : img.grasps) EXPECT_EQ(g.object, 0) << number;
    ++checked;
  }
  EXPECT_EQ(checked, 1) << "no image of 12 left exactly one of the two cubes";
}
