// A clutter round on two cubes with the oracle: both are grasped and removed one after the other, the
// round stops when the table is clear, and the records/summary count attempts and percent cleared.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "graspbench/trials/runner.hpp"

#include "support/test_scratch.hpp"

using namespace graspbench;
using namespace graspbench::trials;
namespace fs = std::filesystem;

TEST(Clutter, OracleClearsTwoCubesOneAttemptEach) {
  const sim::Scene scene =
      sim::Scene::load(std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/two_cubes_camera.yaml");
  ASSERT_EQ(scene.object_count_max, 2);
  registerAvailableDetectors();
  auto detector = DetectorRegistry::instance().create("oracle", {});
  sim::WorldRenderer renderer(scene);
  TrialOptions o;
  o.clutter = true;
  const TrialResult r = runTrial(scene, *detector, renderer, 5, 0, o);
  ASSERT_EQ(r.objects_placed, 2);
  ASSERT_EQ(r.attempts.size(), 2u) << sim::toString(r.attempts.back().reason) << ": " << r.attempts.back().detail;
  EXPECT_TRUE(r.attempts[0].success) << sim::toString(r.attempts[0].reason) << ": " << r.attempts[0].detail;
  EXPECT_TRUE(r.attempts[1].success) << sim::toString(r.attempts[1].reason) << ": " << r.attempts[1].detail;
  EXPECT_EQ(r.cleared, 2);
  // Each attempt took a different cube: the first left the world before the second was seen.
  EXPECT_NE(r.attempts[0].target, r.attempts[1].target);
  // The second frame shows one object: the oracle returns one rectangle.
  EXPECT_EQ(r.attempts[1].candidates.size(), 1u);
}

TEST(Clutter, RunnerReportsAttemptsAndPercentCleared) {
  const sim::Scene scene =
      sim::Scene::load(std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/two_cubes_camera.yaml");
  const graspbench_test::ScratchDir scratch;
  const fs::path dir = scratch / "run";
  RunOptions o;
  o.detector = "oracle";
  o.trials = 1;
  o.seed = 5;
  o.out_dir = dir.string();
  o.thumbnails = false;
  const RunResult r = runTrials(scene, o);  // clutter chosen automatically: the scene places two objects
  EXPECT_EQ(r.trials, 1);
  EXPECT_EQ(r.attempts, 2);
  EXPECT_EQ(r.successes, 2);
  EXPECT_DOUBLE_EQ(r.percent_cleared, 100.0);
  std::ifstream in(dir / "summary.json");
  const auto s = nlohmann::json::parse(in);
  EXPECT_TRUE(s["clutter"].get<bool>());
  EXPECT_EQ(s["objects_placed"], 2);
  EXPECT_EQ(s["rounds_cleared"], 1);
}
