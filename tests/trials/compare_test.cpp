// graspbench compare: rows read from real runs, pairwise tests and their Holm correction on constructed counts,
// the refusals that keep one protocol one protocol, and pages that stand alone.
#include "graspbench/trials/compare.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "graspbench/trials/runner.hpp"
#include "graspbench/trials/stats.hpp"
#include "support/run_fixtures.hpp"

using namespace graspbench;
using namespace graspbench::trials;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

ComparedRun constructed(const std::string& label, int successes, int attempts, const std::string& scene = "default",
                        bool clutter = false, int placed = 0, int cleared = 0) {
  ComparedRun r;
  r.label = r.detector = label;
  r.dir = "/runs/" + label;
  r.scene_name = scene;
  r.scene_hash = "hash-" + scene;
  r.clutter = clutter;
  r.trials = clutter ? 10 : attempts;
  r.attempts = attempts;
  r.successes = successes;
  r.objects_placed = clutter ? placed : attempts;
  r.objects_cleared = clutter ? cleared : successes;
  return r;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

TEST(Compare, PairwiseTestsAreHolmCorrectedWithinAProtocol) {
  // 45/50, 35/50, 30/50: z(A,B) = 2.5 (p 0.01242), z(A,C) = 3.4641 (p 0.000532), z(B,C) = 1.048 (p 0.2945).
  const auto tables = buildComparison({constructed("A", 45, 50), constructed("B", 35, 50), constructed("C", 30, 50)});
  ASSERT_EQ(tables.size(), 1u);
  const ProtocolTable& t = tables[0];
  ASSERT_EQ(t.tests.size(), 3u);  // single-object protocol: success rate only
  const PairwiseTest &ab = t.tests[0], &ac = t.tests[1], &bc = t.tests[2];
  EXPECT_EQ(ab.metric, "success rate");
  EXPECT_NEAR(ab.z, 2.5, 1e-9);
  EXPECT_NEAR(ab.p, 0.0124193, 1e-6);
  EXPECT_NEAR(ac.p, twoProportionPValue(45, 50, 30, 50), 1e-15);
  // Holm: smallest p × 3, next × 2, largest × 1 (kept monotone).
  EXPECT_NEAR(ac.p_holm, 3 * ac.p, 1e-12);
  EXPECT_NEAR(ab.p_holm, 2 * ab.p, 1e-12);
  EXPECT_NEAR(bc.p_holm, bc.p, 1e-12);
  EXPECT_TRUE(ac.significant);
  EXPECT_TRUE(ab.significant);   // 0.0248 < 0.05
  EXPECT_FALSE(bc.significant);  // 0.29

  const std::string md = comparisonMarkdown(tables);
  EXPECT_NE(md.find("| success rate | A | C | 90.0% | 60.0% |"), std::string::npos) << md;
  EXPECT_NE(md.find("A > C"), std::string::npos);
  EXPECT_NE(md.find("no significant difference"), std::string::npos);
  // A stricter family-wise rate turns A vs B (adjusted 0.0248) into no claim.
  CompareOptions strict;
  strict.alpha = 0.01;
  EXPECT_FALSE(
      buildComparison({constructed("A", 45, 50), constructed("B", 35, 50), constructed("C", 30, 50)}, strict)[0]
          .tests[0]
          .significant);
}

TEST(Compare, ClutterProtocolsAlsoTestPercentClearedAndScenesStayApart) {
  const auto tables = buildComparison({constructed("A", 90, 100), constructed("A", 40, 50, "packed", true, 50, 45),
                                       constructed("B", 20, 50, "packed", true, 50, 25), constructed("B", 70, 100)});
  ASSERT_EQ(tables.size(), 2u);
  EXPECT_EQ(tables[0].scene_name, "default");
  EXPECT_EQ(tables[0].runs.size(), 2u);
  EXPECT_EQ(tables[0].tests.size(), 1u);
  const ProtocolTable& packed = tables[1];
  ASSERT_EQ(packed.tests.size(), 2u);
  EXPECT_EQ(packed.tests[1].metric, "percent cleared");
  EXPECT_NEAR(packed.tests[1].rate_a, 0.9, 1e-12);
  EXPECT_NEAR(packed.tests[1].rate_b, 0.5, 1e-12);
  // One test per metric: each is its own family of one, so Holm leaves it as it is.
  EXPECT_DOUBLE_EQ(packed.tests[1].p_holm, packed.tests[1].p);
  const json j = comparisonJson(tables);
  EXPECT_EQ(j["protocols"][1]["runs"][0]["objects_cleared"], 45);
  EXPECT_NEAR(j["protocols"][1]["runs"][0]["percent_cleared"].get<double>(), 90.0, 1e-12);
}

TEST(Compare, RefusesWhatIsNotOneProtocol) {
  ComparedRun other_file = constructed("B", 30, 50);
  other_file.scene_hash = "something-else";
  EXPECT_NE(messageOf([&] {
              buildComparison({constructed("A", 40, 50), other_file});
            }).find("has hash something-else"),
            std::string::npos);
  EXPECT_NE(messageOf([&] {
              buildComparison({constructed("A", 40, 50), constructed("A", 30, 50)});
            }).find("give them different labels"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { buildComparison({}); }).find("at least one run"), std::string::npos);
}

TEST(Compare, ReadsRealRunsAndNamesTheBadKey) {
  const sim::Scene& scene = graspbench_test::cubeCameraScene();
  RunOptions o;
  o.detector = "oracle";
  o.trials = 3;
  o.jobs = 1;
  o.thumbnails = false;
  o.out_dir = graspbench_test::freshRunDir("compare-oracle").string();
  const RunResult oracle = runTrials(scene, o);
  o.detector = "random";
  o.out_dir = graspbench_test::freshRunDir("compare-random").string();
  const RunResult random = runTrials(scene, o);

  const ComparedRun a = readComparedRun(fs::path(oracle.summary_path).parent_path());
  const ComparedRun b = readComparedRun(fs::path(random.summary_path).parent_path(), "uniform random");
  EXPECT_EQ(a.label, "oracle");
  EXPECT_TRUE(a.ground_truth);
  EXPECT_EQ(b.label, "uniform random");
  EXPECT_EQ(a.successes, oracle.successes);
  EXPECT_EQ(b.successes, random.successes);
  EXPECT_EQ(a.attempts, 3);
  EXPECT_EQ(a.scene_name, scene.name);
  EXPECT_EQ(a.scene_hash, b.scene_hash);
  EXPECT_EQ(a.objects_cleared, a.successes);  // one object per trial
  int failed = 0;
  for (const auto& [code, n] : b.reasons) failed += n;
  EXPECT_EQ(failed, b.attempts - b.successes);

  const auto tables = buildComparison({a, b});
  const std::string html = comparisonHtml(tables);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("oracle (ground truth: upper bound)"), std::string::npos);

  // A summary with a broken count names the file and the key.
  const fs::path broken = graspbench_test::freshRunDir("compare-broken");
  fs::create_directories(broken);
  std::ifstream in(oracle.summary_path);
  json s = json::parse(in);
  s["successes"] = "three";
  std::ofstream(broken / "summary.json") << s.dump();
  const std::string msg = messageOf([&] { readComparedRun(broken); });
  EXPECT_NE(
      msg.find((broken / "summary.json").string() + ": successes: expected a non-negative integer, got \"three\""),
      std::string::npos)
      << msg;
  EXPECT_NE(messageOf([&] { readComparedRun(broken / "nowhere"); }).find("no such file"), std::string::npos);
}

}  // namespace
