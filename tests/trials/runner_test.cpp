// The batch runner on a 4-trial oracle run of the cube scene: outcomes do not depend on --jobs, a resumed
// run after a cut-off trials.jsonl ends with exactly N distinct trials equal to an uninterrupted run.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "graspbench/trials/runner.hpp"

#include "support/run_fixtures.hpp"

using namespace graspbench;
using namespace graspbench::trials;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const sim::Scene& cubeScene() { return graspbench_test::cubeCameraScene(); }

fs::path freshDir(const std::string& name) { return graspbench_test::freshRunDir(name); }

RunOptions oracleRun(const fs::path& dir, int jobs) {
  RunOptions o;
  o.detector = "oracle";
  o.trials = 4;
  o.seed = 11;
  o.jobs = jobs;
  o.out_dir = dir.string();
  return o;
}

/// Records by trial index with the timing (machine-dependent) fields removed.
std::map<int, json> outcomes(const fs::path& dir) {
  std::map<int, json> out;
  for (const std::string& line : readRecordLines((dir / "trials.jsonl").string())) {
    json j = json::parse(line);
    j.erase("times");
    j.erase("wall_seconds");
    const int t = j["trial"].get<int>();
    EXPECT_FALSE(out.count(t)) << "trial " << t << " recorded twice";
    out[t] = j;
  }
  return out;
}

/// Folder of the reference run (per process, see freshDir).
const fs::path& referenceDir() {
  static const fs::path dir = freshDir("jobs1");
  return dir;
}

/// One uninterrupted 4-trial run with one job, shared by the tests.
const std::map<int, json>& referenceRun() {
  static const std::map<int, json> ref = [] {
    const fs::path dir = referenceDir();
    runTrials(cubeScene(), oracleRun(dir, 1));
    return outcomes(dir);
  }();
  return ref;
}

}  // namespace

TEST(Runner, OracleLiftsTheCubeAndJobsDoNotChangeOutcomes) {
  const auto& one = referenceRun();
  ASSERT_EQ(one.size(), 4u);
  for (const auto& [t, j] : one) {
    // A 1 kg cube grasped by its ground-truth rectangle: held with both fingers pressing well above 1 N.
    EXPECT_EQ(j["outcome"], "success") << j.dump();
    EXPECT_EQ(j["seed"], 11);
    EXPECT_GT(j["finger_forces"]["after_hold"][0].get<double>(), 1.0);
    EXPECT_GT(j["finger_forces"]["after_hold"][1].get<double>(), 1.0);
    // The cube is 50 mm wide: the opening is its width plus the margins, within the 80 mm stroke.
    const double opening = j["grasp"]["pose"]["opening"].get<double>();
    EXPECT_GT(opening, 0.05);
    EXPECT_LE(opening, 0.08);
    EXPECT_EQ(j["grasp"]["tight"], false) << "a ground-truth grasp runs the planner's pose as it is";
  }
  const fs::path dir2 = freshDir("jobs2");
  const RunResult r2 = runTrials(cubeScene(), oracleRun(dir2, 2));
  EXPECT_EQ(r2.trials, 4);
  const auto two = outcomes(dir2);
  ASSERT_EQ(two.size(), 4u);
  for (const auto& [t, j] : one) EXPECT_EQ(j.dump(), two.at(t).dump()) << "trial " << t;

  // summary.json agrees with the records.
  std::ifstream in(dir2 / "summary.json");
  const json s = json::parse(in);
  EXPECT_EQ(s["trials"], 4);
  EXPECT_EQ(s["successes"], 4);
  EXPECT_DOUBLE_EQ(s["success_rate"].get<double>(), 1.0);
  EXPECT_NEAR(s["wilson95"][0].get<double>(), 0.5101, 1e-3);  // Wilson 4/4: 4 / (4 + z²)
  EXPECT_EQ(s["per_object"]["cube_1kg"]["trials"], 4);
  EXPECT_TRUE(s["ground_truth"].get<bool>());
  for (int t = 0; t < 4; ++t) {
    char name[32];
    std::snprintf(name, sizeof name, "thumbs/%04d.jpg", t);
    EXPECT_TRUE(fs::is_regular_file(dir2 / name)) << name;
  }
  std::ifstream html(dir2 / "report.html");
  std::stringstream ss;
  ss << html.rdbuf();
  EXPECT_NE(ss.str().find("<svg"), std::string::npos);
  EXPECT_NE(ss.str().find("thumbs/0003.jpg"), std::string::npos);
  EXPECT_EQ(ss.str().find("http"), ss.str().find("http://www.w3.org/2000/svg"));  // no external resources
}

TEST(Runner, ResumeAfterACutOffLastLineEndsWithExactlyNDistinctTrials) {
  const auto& ref = referenceRun();
  const fs::path dir = freshDir("resume");
  fs::create_directories(dir);
  // A run killed while writing its third record: two whole lines and half of the third.
  std::ifstream in(referenceDir() / "trials.jsonl");
  std::string l1, l2, l3;
  std::getline(in, l1), std::getline(in, l2), std::getline(in, l3);
  {
    std::ofstream out(dir / "trials.jsonl");
    out << l1 << '\n' << l2 << '\n' << l3.substr(0, l3.size() / 2);
  }
  // Without --resume the existing file is not overwritten.
  RunOptions o = oracleRun(dir, 2);
  EXPECT_THROW(runTrials(cubeScene(), o), std::invalid_argument);
  // A different detector cannot continue it.
  o.resume = true;
  o.detector = "analytic";
  EXPECT_THROW(runTrials(cubeScene(), o), std::invalid_argument);

  o.detector = "oracle";
  const RunResult r = runTrials(cubeScene(), o);
  EXPECT_EQ(r.ran, 2);  // the cut-off trial and the missing one
  EXPECT_EQ(r.trials, 4);
  const auto got = outcomes(dir);
  ASSERT_EQ(got.size(), 4u);
  for (const auto& [t, j] : ref) EXPECT_EQ(j.dump(), got.at(t).dump()) << "trial " << t;
  EXPECT_EQ(readRecordLines((dir / "trials.jsonl").string()).size(), 4u);

  // Resuming a finished run runs nothing and keeps the four.
  const RunResult again = runTrials(cubeScene(), o);
  EXPECT_EQ(again.ran, 0);
  EXPECT_EQ(again.trials, 4);
}

// Records are read back as sim::FailureReason: a reason that is not a code is refused, naming the line.
TEST(Runner, ResumeRefusesARecordWhoseReasonIsNotACode) {
  referenceRun();
  const fs::path dir = freshDir("resume_reason");
  fs::create_directories(dir);
  std::ifstream in(referenceDir() / "trials.jsonl");
  std::string l1, l2;
  std::getline(in, l1), std::getline(in, l2);
  nlohmann::json bad = nlohmann::json::parse(l2);
  bad["reason"] = "slipped";
  std::ofstream(dir / "trials.jsonl") << l1 << '\n' << bad.dump() << '\n';
  RunOptions o = oracleRun(dir, 2);
  o.resume = true;
  try {
    runTrials(cubeScene(), o);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("line 2: reason: expected a reason code (docs/trials.md), got \"slipped\""),
              std::string::npos)
        << e.what();
  }
}

TEST(Runner, BadOptionsNameTheOption) {
  RunOptions o = oracleRun(freshDir("bad"), 1);
  o.trials = 0;
  try {
    runTrials(cubeScene(), o);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--trials"), std::string::npos) << e.what();
  }
  o.trials = 1;
  o.detector = "no-such-detector";
  try {
    runTrials(cubeScene(), o);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-detector"), std::string::npos) << e.what();
  }
  // A parameter the detector rejects fails before the run folder is written, so the same folder takes
  // the corrected run without --overwrite.
  o = oracleRun(freshDir("bad_param"), 1);
  o.detector = "analytic";
  o.detector_params["no_such_key"] = "1";
  EXPECT_THROW(runTrials(cubeScene(), o), std::invalid_argument);
  EXPECT_FALSE(fs::exists(fs::path(o.out_dir) / "trials.jsonl"));
  o.detector_params.clear();
  EXPECT_NO_THROW(runTrials(cubeScene(), o));
  EXPECT_THROW(SelectionPolicy::parse("random-above:1.5"), std::invalid_argument);
  EXPECT_THROW(SelectionPolicy::parse("best"), std::invalid_argument);
  EXPECT_EQ(SelectionPolicy::parse("random-above:0.9").toString(), "random-above:0.9");
}
