// `graspbench trials --shake` end to end: the records and the summary say the run shook, the summary and the
// report have the "survived shake" figures, a run without it has none of them, and merge, compare, check and
// --resume refuse to mix runs with and without the shake.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/test_scratch.hpp"
#include "support/cli_run.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kScene = std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/cube_scene_camera.yaml";
const auto run = graspbench_test::runGraspbench;

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json summaryOf(const fs::path& dir) { return json::parse(slurp(dir / "summary.json")); }

std::vector<json> recordsOf(const fs::path& dir) {
  std::vector<json> out;
  std::ifstream in(dir / "trials.jsonl");
  for (std::string line; std::getline(in, line);) out.push_back(json::parse(line));
  return out;
}

/// Two shards of a 2-trial oracle run of the cube scene: shard 0 with the shake, shard 1 without.
class CliShake : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new graspbench_test::ScratchDir("shake");
    shaken_ = scratch_->path() / "shaken";
    still_ = scratch_->path() / "still";
    const std::string common = "trials --scene " + kScene + " --detector oracle --trials 2 --seed 11 --no-thumbnails ";
    shaken_run_ = new graspbench_test::CliResult(run(common + "--shard 0/2 --shake --out " + shaken_.string()));
    still_run_ = new graspbench_test::CliResult(run(common + "--shard 1/2 --out " + still_.string()));
  }
  static void TearDownTestSuite() {
    delete shaken_run_;
    delete still_run_;
    delete scratch_;
  }
  static graspbench_test::ScratchDir* scratch_;
  static fs::path shaken_, still_;
  static graspbench_test::CliResult *shaken_run_, *still_run_;
};

graspbench_test::ScratchDir* CliShake::scratch_ = nullptr;
fs::path CliShake::shaken_, CliShake::still_;
graspbench_test::CliResult *CliShake::shaken_run_ = nullptr, *CliShake::still_run_ = nullptr;

}  // namespace

TEST_F(CliShake, RecordsAndSummaryOfAShakenRunSaySoAndCountTheSurvivors) {
  ASSERT_EQ(shaken_run_->code, 0) << shaken_run_->output;
  EXPECT_NE(shaken_run_->output.find("survived shake: 1 of 1 held (100.0%)"), std::string::npos) << shaken_run_->output;
  const std::vector<json> records = recordsOf(shaken_);
  ASSERT_EQ(records.size(), 1u);
  const json& rec = records.front();
  ASSERT_TRUE(rec["provenance"].contains("shake")) << rec.dump(2);
  EXPECT_DOUBLE_EQ(rec["provenance"]["shake"]["translation_amplitude"].get<double>(), 0.04);
  EXPECT_DOUBLE_EQ(rec["provenance"]["shake"]["rotation_amplitude"].get<double>(), 0.15);
  EXPECT_EQ(rec["outcome"], "success") << rec.dump(2);
  EXPECT_TRUE(rec["stages"]["shaken"].get<bool>());
  ASSERT_EQ(rec["shake"].size(), 3u);
  // The oracle's cube is shaken along its approach (vertical) with 4 cm at up to 1.25 Hz: the object goes 8 cm.
  EXPECT_EQ(rec["shake"][0]["axis"], "approach");
  EXPECT_NEAR(rec["shake"][0]["object_peak_displacement"].get<double>(), 0.08, 0.008);

  const json s = summaryOf(shaken_);
  ASSERT_TRUE(s.contains("shake_survival")) << s.dump(2);
  EXPECT_EQ(s["shake_survival"]["held"], 1);
  EXPECT_EQ(s["shake_survival"]["survived"], 1);
  EXPECT_TRUE(s.contains("shake"));
  EXPECT_EQ(s["reasons"]["dropped_during_shake"], 0);
  for (const auto& [name, o] : s["per_object"].items()) {
    EXPECT_EQ(o["held"], 1) << name;
    EXPECT_EQ(o["survived_shake"], 1) << name;
  }
  const std::string html = slurp(shaken_ / "report.html");
  EXPECT_NE(html.find("<th>survived shake</th><td>1 of 1 held (100.0%)</td>"), std::string::npos);
  EXPECT_NE(html.find("<th>survived shake</th></tr>"), std::string::npos) << "the per-object table's column";
}

TEST_F(CliShake, ARunWithoutTheShakeWritesNoneOfItsKeys) {
  ASSERT_EQ(still_run_->code, 0) << still_run_->output;
  EXPECT_EQ(still_run_->output.find("survived shake"), std::string::npos) << still_run_->output;
  const std::vector<json> records = recordsOf(still_);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_FALSE(records.front()["provenance"].contains("shake"));
  EXPECT_FALSE(records.front().contains("shake"));
  EXPECT_FALSE(records.front()["stages"].contains("shaken"));
  EXPECT_FALSE(records.front()["finger_forces"].contains("after_shake"));
  const json s = summaryOf(still_);
  EXPECT_FALSE(s.contains("shake"));
  EXPECT_FALSE(s.contains("shake_survival"));
  EXPECT_FALSE(s["reasons"].contains("dropped_during_shake"));
  EXPECT_EQ(slurp(still_ / "report.html").find("survived shake"), std::string::npos);
}

TEST_F(CliShake, MergeCompareCheckAndResumeRefuseToMixShakenAndUnshakenRuns) {
  ASSERT_EQ(shaken_run_->code, 0) << shaken_run_->output;
  ASSERT_EQ(still_run_->code, 0) << still_run_->output;
  const fs::path out = scratch_->path() / "out";

  const auto merged = run("merge " + shaken_.string() + " " + still_.string() + " --out " + (out / "merged").string());
  EXPECT_EQ(merged.code, 2) << merged.output;
  EXPECT_NE(merged.output.find("provenance.shake"), std::string::npos) << merged.output;

  const auto compared =
      run("compare a=" + shaken_.string() + " b=" + still_.string() + " --out " + (out / "compared").string());
  EXPECT_EQ(compared.code, 2) << compared.output;
  EXPECT_NE(compared.output.find("shaken"), std::string::npos) << compared.output;

  const auto checked =
      run("check " + (shaken_ / "summary.json").string() + " --baseline " + (still_ / "summary.json").string());
  EXPECT_EQ(checked.code, 2) << checked.output;
  EXPECT_NE(checked.output.find("--shake"), std::string::npos) << checked.output;

  // Resuming the unshaken shard with --shake would append shaken records to it.
  const auto resumed = run("trials --scene " + kScene +
                           " --detector oracle --trials 2 --seed 11 --no-thumbnails --shard 1/2 "
                           "--shake --resume --out " +
                           still_.string());
  EXPECT_EQ(resumed.code, 2) << resumed.output;
  EXPECT_NE(resumed.output.find("provenance.shake"), std::string::npos) << resumed.output;

  // Merging the shaken shard alone works, and the merged summary keeps the shake's figures.
  const auto alone = run("merge " + shaken_.string() + " --allow-partial --trials 2 --out " + (out / "alone").string());
  ASSERT_EQ(alone.code, 0) << alone.output;
  const json s = summaryOf(out / "alone");
  ASSERT_TRUE(s.contains("shake_survival")) << s.dump(2);
  EXPECT_EQ(s["shake_survival"]["survived"], 1);
}
