// Sharded trial runs (--shard i/n): the shards partition the indices, a shard's records are the unsharded run's
// records of those indices, the shards merge back into the unsharded run, and --resume keeps to its shard.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>

#include "graspbench/trials/merge.hpp"
#include "graspbench/trials/runner.hpp"

#include "support/run_fixtures.hpp"

using namespace graspbench;
using namespace graspbench::trials;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

RunOptions oracleRun(const fs::path& dir, int trials, int shard_index, int shard_count) {
  RunOptions o;
  o.detector = "oracle";
  o.trials = trials;
  o.seed = 11;
  o.jobs = 2;
  o.out_dir = dir.string();
  o.shard_index = shard_index;
  o.shard_count = shard_count;
  o.thumbnails = false;
  return o;
}

/// Records by trial index with the wall-time fields (machine-dependent) removed.
std::map<int, json> outcomes(const fs::path& file) {
  std::map<int, json> out;
  for (const std::string& line : readRecordLines(file.string())) {
    json j = json::parse(line);
    j.erase("wall_seconds");
    for (const char* k : {"reset", "render", "detect", "execute"}) j["times"].erase(k);  // simulated seconds stay
    const int t = j["trial"].get<int>();
    EXPECT_FALSE(out.count(t)) << "trial " << t << " recorded twice in " << file;
    out[t] = j;
  }
  return out;
}

json readJson(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in);
}

}  // namespace

TEST(ShardTrials, ShardsPartitionTheIndices) {
  for (int n_trials : {1, 2, 5, 40, 199, 200}) {
    for (int count : {1, 2, 3, 4, 7, 200}) {
      if (count > n_trials) continue;
      std::multiset<int> all;
      size_t smallest = SIZE_MAX, largest = 0;
      for (int i = 0; i < count; ++i) {
        const std::vector<int> s = shardTrials(n_trials, i, count);
        EXPECT_TRUE(std::is_sorted(s.begin(), s.end()));
        for (int t : s) EXPECT_EQ(t % count, i) << "trial " << t << " in shard " << i << "/" << count;
        all.insert(s.begin(), s.end());
        smallest = std::min(smallest, s.size());
        largest = std::max(largest, s.size());
      }
      ASSERT_EQ(all.size(), size_t(n_trials)) << n_trials << " trials, " << count << " shards";
      for (int t = 0; t < n_trials; ++t)
        EXPECT_EQ(all.count(t), 1u) << "trial " << t << " of " << n_trials << ", " << count << " shards";
      EXPECT_LE(largest - smallest, 1u) << "shards of " << n_trials << " trials by " << count
                                        << " differ by more than one trial";
    }
  }
  EXPECT_EQ(shardTrials(10, 1, 4), (std::vector<int>{1, 5, 9}));
  EXPECT_EQ(shardTrials(10, 0, 1).size(), 10u);
}

TEST(ShardTrials, BadShardsNameTheOption) {
  for (auto [trials, i, n] : {std::tuple{10, 4, 4}, {10, -1, 4}, {10, 0, 0}, {3, 0, 4}}) {
    try {
      shardTrials(trials, i, n);
      ADD_FAILURE() << "expected an exception for " << i << "/" << n << " of " << trials;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--shard: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(std::to_string(i) + "/" + std::to_string(n)), std::string::npos) << e.what();
    }
  }
}

TEST(ShardedRun, ShardRecordsEqualTheUnshardedRunAndMergeBackIntoIt) {
  const int n = 4;
  const fs::path whole = graspbench_test::freshRunDir("whole");
  runTrials(graspbench_test::cubeCameraScene(), oracleRun(whole, n, 0, 1));
  const auto ref = outcomes(whole / "trials.jsonl");
  ASSERT_EQ(ref.size(), size_t(n));
  EXPECT_EQ(readJson(whole / "summary.json")["shard"], (json{{"index", 0}, {"count", 1}, {"run_trials", n}}));

  // Three shards of four trials: {0, 3}, {1}, {2}.
  std::vector<std::string> dirs;
  for (int i = 0; i < 3; ++i) {
    const fs::path d = graspbench_test::freshRunDir("shard" + std::to_string(i));
    const RunResult r = runTrials(graspbench_test::cubeCameraScene(), oracleRun(d, n, i, 3));
    EXPECT_EQ(r.trials, i == 0 ? 2 : 1);
    const auto got = outcomes(d / "trials.jsonl");
    for (const auto& [t, j] : got) {
      EXPECT_EQ(t % 3, i);
      EXPECT_EQ(j.dump(), ref.at(t).dump()) << "trial " << t << " of shard " << i << "/3";
    }
    const json s = readJson(d / "summary.json");
    EXPECT_EQ(s["shard"], (json{{"index", i}, {"count", 3}, {"run_trials", n}}));
    EXPECT_EQ(s["trials"], got.size());
    dirs.push_back(d.string());
  }

  MergeOptions m;
  m.shard_dirs = {dirs[2], dirs[0], dirs[1]};  // the order given does not matter
  m.out_dir = graspbench_test::freshRunDir("merged").string();
  const MergeResult res = mergeRuns(m);
  EXPECT_TRUE(res.missing.empty());
  EXPECT_EQ(res.run_trials, n);
  const auto merged = outcomes(fs::path(m.out_dir) / "trials.jsonl");
  ASSERT_EQ(merged.size(), ref.size());
  for (const auto& [t, j] : ref) EXPECT_EQ(merged.at(t).dump(), j.dump()) << "trial " << t;
  std::vector<int> order;
  for (const std::string& line : readRecordLines(m.out_dir + "/trials.jsonl"))
    order.push_back(json::parse(line)["trial"].get<int>());
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));

  // The merged summary has the unsharded run's figures; only the timings and the merge bookkeeping differ.
  const json a = readJson(whole / "summary.json"), b = readJson(fs::path(m.out_dir) / "summary.json");
  for (const char* key :
       {"trials", "successes", "success_rate", "wilson95", "reasons", "per_object", "per_tag", "sim_seconds",
        "candidates_tried_mean", "detector", "ground_truth", "scene", "seed", "policy", "clutter", "shard"})
    EXPECT_EQ(a[key], b[key]) << key;
  EXPECT_FALSE(b["merge"]["partial"].get<bool>());
  EXPECT_EQ(b["merge"]["shards"].size(), 3u);
}

TEST(ShardedRun, ResumeContinuesItsShardAndRefusesAnother) {
  const int n = 4;
  const fs::path d = graspbench_test::freshRunDir("resume");
  runTrials(graspbench_test::cubeCameraScene(), oracleRun(d, n, 0, 2));  // trials 0 and 2
  const auto full = outcomes(d / "trials.jsonl");
  ASSERT_EQ(full.size(), 2u);
  // Killed while writing its second record: the first line and half of the second.
  std::ifstream in(d / "trials.jsonl");
  std::string l1, l2;
  std::getline(in, l1), std::getline(in, l2);
  in.close();
  std::ofstream(d / "trials.jsonl", std::ios::trunc) << l1 << '\n' << l2.substr(0, l2.size() / 2);

  RunOptions o = oracleRun(d, n, 1, 2);
  o.resume = true;
  try {
    runTrials(graspbench_test::cubeCameraScene(), o);
    FAIL() << "resuming shard 0/2's folder as shard 1/2 should be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("line 1: trial " + std::to_string(json::parse(l1)["trial"].get<int>()) +
                                         " is not in --shard 1/2"),
              std::string::npos)
        << e.what();
  }
  o.shard_index = 0;
  const RunResult r = runTrials(graspbench_test::cubeCameraScene(), o);
  EXPECT_EQ(r.ran, 1);  // the cut-off trial
  EXPECT_EQ(r.trials, 2);
  const auto got = outcomes(d / "trials.jsonl");
  ASSERT_EQ(got.size(), 2u);
  for (const auto& [t, j] : full) EXPECT_EQ(got.at(t).dump(), j.dump()) << "trial " << t;
}
