// mergeRuns on shard folders written here (records in the runner's format, no physics): trial order, the
// summary of the whole, and the refusals — records of different runs, overlapping and missing indices — with
// messages that name the key, both values and both places; --allow-partial records what is missing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspbench/trials/merge.hpp"
#include "graspbench/trials/runner.hpp"

#include "support/run_fixtures.hpp"

using namespace graspbench::trials;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path testRoot() {
  return graspbench_test::freshRunDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
}

/// A record as the runner writes it (the keys summarize() reads); successes on even trials.
json record(int t) {
  const bool ok = t % 2 == 0;
  return {{"trial", t},
          {"seed", 7},
          {"objects_placed", {"cube"}},
          {"object", t % 3 == 0 ? "cube" : "mug"},
          {"object_tags", {"fits"}},
          {"outcome", ok ? "success" : "failure"},
          {"reason", ok ? "none" : "slipped_during_hold"},
          {"detail", ""},
          {"candidates_tried", 1},
          {"times",
           {{"reset", 0.1},
            {"render", 0.01},
            {"detect", 0.02},
            {"execute", 0.5},
            {"execute_sim", 6.0},
            {"reset_sim", 1.0}}},
          {"wall_seconds", 0.63},
          {"provenance",
           {{"scene", "scenes/default.yaml"},
            {"scene_name", "default"},
            {"scene_hash", "00000000000000aa"},
            {"detector", "analytic"},
            {"model", ""},
            {"model_hash", ""},
            {"git_commit", std::string(40, 'c')},
            {"policy", "most-confident"},
            {"clutter", false},
            {"pose", {{"grasp_depth", 0.015}, {"opening_margin", 0.01}, {"reject_wide", false}}}}}};
}

class Merge : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testRoot();
    fs::remove_all(root_);
    fs::create_directories(root_);
  }

  /// Writes shard `i` of `count` of an `n`-trial run: its records (last index first, as completion order
  /// may be) and, unless `summary` is false, its summary.json. `edit` changes a record before it is written.
  std::string shard(int i, int count, int n, std::function<void(json&)> edit = {}, bool summary = true) {
    const fs::path d = root_ / ("shard" + std::to_string(i) + "of" + std::to_string(count));
    fs::create_directories(d);
    std::vector<int> ts;
    for (int t = i; t < n; t += count) ts.insert(ts.begin(), t);
    std::ofstream out(d / "trials.jsonl");
    for (int t : ts) {
      json r = record(t);
      if (edit) edit(r);
      out << r.dump() << '\n';
    }
    if (summary)
      std::ofstream(d / "summary.json") << json{
          {"shard", {{"index", i}, {"count", count}, {"run_trials", n}}},
          {"wall_seconds", 10.0 + i},
          {"ground_truth", false}}.dump();
    return d.string();
  }

  MergeOptions options(std::vector<std::string> dirs) {
    MergeOptions o;
    o.shard_dirs = std::move(dirs);
    o.out_dir = (root_ / "merged").string();
    return o;
  }

  /// The message of the std::invalid_argument mergeRuns throws (fails the test when it does not).
  std::string refusal(const MergeOptions& o) {
    try {
      mergeRuns(o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    ADD_FAILURE() << "expected mergeRuns to refuse";
    return "";
  }

  json mergedSummary() {
    std::ifstream in(root_ / "merged" / "summary.json");
    return json::parse(in);
  }

  fs::path root_;
};

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

}  // namespace

TEST_F(Merge, JoinsShardsInTrialOrderWithTheWholeRunsSummary) {
  const int n = 7;
  const MergeResult r = mergeRuns(options({shard(1, 3, n), shard(0, 3, n), shard(2, 3, n)}));
  std::vector<std::string> lines = readRecordLines((root_ / "merged" / "trials.jsonl").string());
  ASSERT_EQ(lines.size(), size_t(n));
  for (int t = 0; t < n; ++t)
    EXPECT_EQ(lines[size_t(t)], record(t).dump()) << "line " << t + 1 << " is not trial " << t << " verbatim";
  EXPECT_EQ(r.run_trials, n);
  EXPECT_TRUE(r.missing.empty());
  EXPECT_EQ(r.run.trials, n);
  EXPECT_EQ(r.run.successes, 4);  // trials 0, 2, 4, 6
  EXPECT_EQ(r.run.reasons.at(graspbench::sim::FailureReason::SlippedDuringHold), 3);
  EXPECT_EQ(r.git_commits, std::vector<std::string>{std::string(40, 'c')});

  const json s = mergedSummary();
  EXPECT_EQ(s["trials"], n);
  EXPECT_EQ(s["successes"], 4);
  EXPECT_EQ(s["per_object"]["cube"]["trials"], 3);  // 0, 3, 6
  EXPECT_EQ(s["shard"], (json{{"index", 0}, {"count", 1}, {"run_trials", n}}));
  EXPECT_EQ(s["seed"], 7);
  EXPECT_EQ(s["detector"], "analytic");
  EXPECT_EQ(s["scene"]["hash"], "00000000000000aa");
  EXPECT_DOUBLE_EQ(s["wall_seconds"].get<double>(), 12.0);  // the longest shard's
  EXPECT_DOUBLE_EQ(s["merge"]["wall_seconds_sum"].get<double>(), 33.0);
  EXPECT_FALSE(s["merge"]["partial"].get<bool>());
  EXPECT_EQ(s["merge"]["missing"], json::array());
  std::ifstream html(root_ / "merged" / "report.html");
  std::stringstream ss;
  ss << html.rdbuf();
  EXPECT_CONTAINS(ss.str(), "merged from");
  EXPECT_CONTAINS(ss.str(), "trial 6");

  // A second merge into the same folder needs --overwrite.
  MergeOptions again =
      options({(root_ / "shard0of3").string(), (root_ / "shard1of3").string(), (root_ / "shard2of3").string()});
  EXPECT_CONTAINS(refusal(again), "pass --overwrite");
  again.overwrite = true;
  EXPECT_NO_THROW(mergeRuns(again));
}

TEST_F(Merge, RefusesRecordsOfDifferentRunsNamingKeyValuesAndPlaces) {
  struct Case {
    std::string key;  // as named in the message
    std::function<void(json&)> edit;
    std::string theirs, ours;
  };
  const std::vector<Case> cases = {
      {"provenance.scene_hash", [](json& r) { r["provenance"]["scene_hash"] = "00000000000000bb"; },
       "\"00000000000000bb\"", "\"00000000000000aa\""},
      {"provenance.detector", [](json& r) { r["provenance"]["detector"] = "oracle"; }, "\"oracle\"", "\"analytic\""},
      {"provenance.model_hash", [](json& r) { r["provenance"]["model_hash"] = "1234"; }, "\"1234\"", "\"\""},
      {"provenance.policy", [](json& r) { r["provenance"]["policy"] = "random-above:0.9"; }, "\"random-above:0.9\"",
       "\"most-confident\""},
      {"provenance.clutter", [](json& r) { r["provenance"]["clutter"] = true; }, "true", "false"},
      {"provenance.pose", [](json& r) { r["provenance"]["pose"]["grasp_depth"] = 0.02; }, "{\"grasp_depth\":0.02",
       "{\"grasp_depth\":0.015"},
      {"seed", [](json& r) { r["seed"] = 8; }, "8", "7"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key);
    SetUp();
    const std::string a = shard(0, 2, 6), b = shard(1, 2, 6, c.edit);
    const std::string msg = refusal(options({a, b}));
    EXPECT_CONTAINS(msg, c.key + ": " + c.theirs);
    EXPECT_CONTAINS(msg, "has " + c.ours);
    EXPECT_CONTAINS(msg, b + "/trials.jsonl: line 1");
    EXPECT_CONTAINS(msg, a + "/trials.jsonl: line 1");
    EXPECT_FALSE(fs::exists(root_ / "merged" / "trials.jsonl")) << "a refused merge writes nothing";
  }
  // The commit, the scene's and the model's paths may differ (another checkout, another cluster path).
  SetUp();
  const std::string a = shard(0, 2, 6), b = shard(1, 2, 6, [](json&r) {
                                          r["provenance"]["git_commit"] = std::string(40, 'd');
                                          r["provenance"]["scene"] = "/cluster/scenes/default.yaml";
                                        });
  const MergeResult r = mergeRuns(options({a, b}));
  EXPECT_EQ(r.git_commits.size(), 2u);
  EXPECT_EQ(mergedSummary()["merge"]["git_commits"].size(), 2u);
}

TEST_F(Merge, RefusesOverlappingShardsEvenWithAllowPartial) {
  // 0, 2, 4 (written 4, 2, 0) and 0, 3 (written 3, 0): trial 0 is in both.
  const std::string a = shard(0, 2, 6), b = shard(0, 3, 6);
  MergeOptions o = options({a, b});
  std::string msg = refusal(o);
  EXPECT_CONTAINS(msg, b + "/trials.jsonl: line 2: trial 0 is also in " + a + "/trials.jsonl: line 3");
  o.allow_partial = true;
  EXPECT_CONTAINS(refusal(o), "overlapping shards");
  // The same folder twice is an overlap too.
  EXPECT_CONTAINS(refusal(options({a, a})), "overlapping shards");
}

TEST_F(Merge, RefusesMissingIndicesUnlessAllowPartialThenListsThem) {
  const int n = 10;
  const std::string a = shard(0, 4, n), c = shard(2, 4, n);  // shards 1 and 3 (1, 5, 9 and 3, 7) not given
  MergeOptions o = options({a, c});
  const std::string msg = refusal(o);
  EXPECT_CONTAINS(msg, "missing trial indices 1, 3, 5, 7, 9 (5 of 10)");
  EXPECT_CONTAINS(msg, "--allow-partial");
  EXPECT_FALSE(fs::exists(root_ / "merged" / "trials.jsonl"));

  o.allow_partial = true;
  const MergeResult r = mergeRuns(o);
  EXPECT_EQ(r.missing, (std::vector<int>{1, 3, 5, 7, 9}));
  EXPECT_EQ(r.run.trials, 5);
  EXPECT_EQ(r.run.successes, 5);  // 0, 2, 4, 6, 8
  const json s = mergedSummary();
  EXPECT_EQ(s["trials"], 5);
  EXPECT_EQ(s["shard"]["run_trials"], n);
  EXPECT_TRUE(s["merge"]["partial"].get<bool>());
  EXPECT_EQ(s["merge"]["missing"], (json{1, 3, 5, 7, 9}));
  std::ifstream html(root_ / "merged" / "report.html");
  std::stringstream ss;
  ss << html.rdbuf();
  EXPECT_CONTAINS(ss.str(), "missing trials");
}

TEST_F(Merge, TheRunsLengthComesFromTheSummariesOrTrials) {
  // Shards that disagree on N.
  {
    const std::string a = shard(0, 2, 6), b = shard(1, 2, 8);
    const std::string msg = refusal(options({a, b}));
    EXPECT_CONTAINS(msg, b + "/summary.json: shard.run_trials: 8, but " + a + "/summary.json says 6");
  }
  // A shard killed before writing its summary: its records still count; N from the other's summary.
  SetUp();
  {
    const std::string a = shard(0, 2, 6), b = shard(1, 2, 6, {}, /*summary=*/false);
    const MergeResult r = mergeRuns(options({a, b}));
    EXPECT_EQ(r.run.trials, 6);
    EXPECT_DOUBLE_EQ(mergedSummary()["wall_seconds"].get<double>(), 10.0);
  }
  // No summary at all: --trials is needed, and an index beyond it is refused.
  SetUp();
  {
    const std::string a = shard(0, 2, 6, {}, false), b = shard(1, 2, 6, {}, false);
    EXPECT_CONTAINS(refusal(options({a, b})), "--trials N");
    MergeOptions o = options({a, b});
    o.trials = 5;
    EXPECT_CONTAINS(refusal(o), "trial: expected 0..4 (--trials: 5 trials), got 5");
    o.trials = 6;
    EXPECT_EQ(mergeRuns(o).run.trials, 6);
  }
}

TEST_F(Merge, BadFoldersAreNamed) {
  EXPECT_CONTAINS(refusal(options({(root_ / "nowhere").string()})),
                  (root_ / "nowhere").string() + ": shard folder not found");
  fs::create_directories(root_ / "empty");
  EXPECT_CONTAINS(refusal(options({(root_ / "empty").string()})),
                  (root_ / "empty" / "trials.jsonl").string() + ": not found");
  const std::string a = shard(0, 1, 3);
  std::ofstream(fs::path(a) / "trials.jsonl", std::ios::app) << "{not json\n" << record(9).dump() << '\n';
  EXPECT_CONTAINS(refusal(options({a})), a + "/trials.jsonl: line 4: not a trial record");
  const std::string b = shard(0, 2, 4);
  MergeOptions into_shard = options({b});
  into_shard.out_dir = b;
  into_shard.allow_partial = true;
  EXPECT_CONTAINS(refusal(into_shard), "is the shard folder");
}

TEST(FormatIndexRanges, JoinsRunsOfConsecutiveIndices) {
  EXPECT_EQ(formatIndexRanges({}), "");
  EXPECT_EQ(formatIndexRanges({4}), "4");
  EXPECT_EQ(formatIndexRanges({1, 2, 3, 5, 7, 8}), "1-3, 5, 7-8");
}
