// `graspbench trials --detector exec` end to end: the shipped Python example (tools/detectors) drives real
// trials of the default scene, and a detector that crashes on every frame gives `detector_error` records while
// the run still completes every trial (the process is restarted for each).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspbench/detector/exec_detector.hpp"
#include "support/test_scratch.hpp"
#include "support/cli_run.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kSource = GRASPBENCH_SOURCE_DIR;
// Debian's interpreter, the one python3-numpy and python3-opencv install into (scripts/install-deps.sh); a
// python3 found first on PATH (a virtualenv, pyenv) may lack them.
const std::string kPython = "/usr/bin/python3";

using graspbench_test::CliResult;
using graspbench_test::runGraspbench;

std::vector<json> records(const fs::path& dir) {
  std::vector<json> out;
  std::ifstream in(dir / "trials.jsonl");
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

}  // namespace

TEST(ExecDetectorTrials, PythonExampleAnswersARequestByHand) {
  // docs/bring-your-own.md: one exchange with a frame that `render` wrote.
  graspbench_test::ScratchDir dir;
  const CliResult rendered =
      runGraspbench("render --scene " + kSource + "/scenes/default.yaml --seed 1 --out " + dir.str());
  ASSERT_EQ(rendered.code, 0) << rendered.output;
  const json request = {{"id", "1"},
                        {"rgb", (dir / "rgb.png").string()},
                        {"depth", (dir / "depth.tiff").string()},
                        {"camera", (dir / "camera.json").string()}};
  const CliResult r = graspbench_test::runCommand("echo '" + request.dump() + "' | " + kPython + " " + kSource +
                                                  "/tools/detectors/depth_peak_detector.py");
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_FALSE(r.output.empty());
  EXPECT_EQ(r.output.back(), '\n');
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1);  // exactly one line
  const std::vector<graspbench::GraspRect> grasps =
      graspbench::parseExecReply(r.output.substr(0, r.output.size() - 1), "1");
  ASSERT_FALSE(grasps.empty());
  // The object stands about 0.85 m below the camera (fx 570.3): no rectangle opens wider than the 80 mm stroke.
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    EXPECT_EQ(grasps[i].branch, "depth_peak");
    EXPECT_LE(grasps[i].width, 0.08 * 570.3 / 0.7);
    if (i > 0) {
      EXPECT_LE(grasps[i].confidence, grasps[i - 1].confidence);  // best first
    }
  }
}

TEST(ExecDetectorTrials, PythonExampleDrivesRealTrials) {
  // The command of docs/bring-your-own.md's worked example.
  graspbench_test::ScratchDir dir;
  const CliResult r = runGraspbench("trials --scene " + kSource +
                                    "/scenes/default.yaml --detector exec --param command='" + kPython + " " + kSource +
                                    "/tools/detectors/depth_peak_detector.py' --trials 4 --seed 1 --jobs 1 "
                                    "--no-thumbnails --out " +
                                    dir.str());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<json> recs = records(dir.path());
  ASSERT_EQ(recs.size(), 4u) << r.output;
  // Outcomes decided by physics: a rectangle was executed and simulated, whatever the result.
  const std::set<std::string> physical = {"none", "collision_on_approach", "no_contact", "slipped_during_hold",
                                          "dropped_during_removal"};
  int successes = 0;
  for (const json& rec : recs) {
    SCOPED_TRACE(rec.dump());
    EXPECT_TRUE(physical.count(rec.at("reason").get<std::string>()));
    ASSERT_FALSE(rec.at("grasp").is_null());
    EXPECT_EQ(rec["grasp"]["rect"].at("branch"), "depth_peak");
    EXPECT_GT(rec["times"].at("execute_sim").get<double>(), 0.0);
    if (rec.at("outcome") == "success") {
      ++successes;
      EXPECT_TRUE(rec["stages"].at("held").get<bool>());
      for (const json& f : rec["finger_forces"].at("after_hold")) EXPECT_GT(f.get<double>(), 1.0);
    }
  }
  // Measured: 4 of 4 with seed 1 (can, banana, bowl, hammer), 36 of 40 over trials 0-39.
  EXPECT_GE(successes, 1);
}

TEST(ExecDetectorTrials, CrashingDetectorGivesDetectorErrorAndTheRunCompletes) {
  graspbench_test::ScratchDir dir;
  // Reads its request, says why on stderr and exits 3 without replying: every frame, in every new process.
  const CliResult r =
      runGraspbench("trials --scene " + kSource +
                    "/scenes/default.yaml --detector exec --param "
                    "command='read -r request; echo \"model file not found\" >&2; exit 3' --trials 3 --seed 1 "
                    "--jobs 2 --no-thumbnails --out " +
                    dir.str());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<json> recs = records(dir.path());
  ASSERT_EQ(recs.size(), 3u) << r.output;
  std::set<int> trials;
  for (const json& rec : recs) {
    SCOPED_TRACE(rec.dump());
    trials.insert(rec.at("trial").get<int>());
    EXPECT_EQ(rec.at("outcome"), "failure");
    EXPECT_EQ(rec.at("reason"), "detector_error");
    const std::string detail = rec.at("detail");
    EXPECT_NE(detail.find("exited with status 3"), std::string::npos);
    EXPECT_NE(detail.find("model file not found"), std::string::npos);  // the stderr tail
    EXPECT_TRUE(rec.at("grasp").is_null());
  }
  EXPECT_EQ(trials, (std::set<int>{0, 1, 2}));
  const json summary = json::parse(std::ifstream(dir / "summary.json"));
  EXPECT_EQ(summary.at("reasons").at("detector_error"), 3);
  EXPECT_EQ(summary.at("reasons").at("error"), 0);
}

TEST(ExecDetectorTrials, BadParamsExitTwoBeforeAnyTrial) {
  graspbench_test::ScratchDir dir;
  const std::string base =
      "trials --scene " + kSource + "/scenes/default.yaml --detector exec --trials 2 --out " + dir.str();
  CliResult r = runGraspbench(base);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("params.command: missing"), std::string::npos) << r.output;
  r = runGraspbench(base + " --param command=true --param timeout_s=0");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("params.timeout_s: expected a value in [0.001, 3600], got '0'"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "trials.jsonl"));
}
