#pragma once
/// \file compare.hpp
/// `graspbench compare`: several finished runs (their output folders) side by side, one table per protocol
/// (scene), with 95% intervals and pairwise two-proportion tests corrected for multiple comparisons (Holm), so
/// that "A beats B" is a claim the page supports. docs/compare.md.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace graspbench::trials {

/// One run as read from its summary.json.
struct ComparedRun {
  std::string label;  ///< the row's name: given, or the detector (and model file stem)
  std::string dir;    ///< the run's output folder
  std::string scene_name, scene_hash;
  std::string detector, model;
  bool clutter = false;
  bool shake = false;         ///< the run shook each held object (summary.json has `shake`)
  bool ground_truth = false;  ///< the detector read ground truth (an upper bound, not a competitor)
  std::uint64_t seed = 0;
  int trials = 0;                      ///< trials, or clutter rounds
  int attempts = 0;                    ///< grasp attempts (== trials for single-object runs)
  int successes = 0;                   ///< successful attempts
  int objects_placed = 0;              ///< objects put on the table (== trials for single-object runs)
  int objects_cleared = 0;             ///< objects removed from the workspace (== successes for single-object runs)
  std::map<std::string, int> reasons;  ///< failed attempts by reason code (docs/trials.md)
};

/// Reads DIR/summary.json. `label` empty: the detector's name, with the model file's stem for learned ones
/// ("dsgd (dsgd-cpu-small)"). Throws std::invalid_argument naming the file and the key that is missing or
/// wrong, and what was expected.
ComparedRun readComparedRun(const std::filesystem::path& dir, const std::string& label = "");

/// One pairwise test within a protocol.
struct PairwiseTest {
  std::string metric;        ///< "success rate" (successes / attempts) or "percent cleared" (cleared / placed)
  std::size_t a = 0, b = 0;  ///< row indices into ProtocolTable::runs
  double rate_a = 0, rate_b = 0;
  double z = 0;              ///< pooled two-proportion z of a against b
  double p = 1;              ///< two-sided
  double p_holm = 1;         ///< Holm-adjusted over the protocol's tests of this metric
  bool significant = false;  ///< p_holm < alpha
};

/// All runs of one scene, with their pairwise tests.
struct ProtocolTable {
  std::string scene_name, scene_hash;
  bool clutter = false;
  bool shake = false;               ///< every run shook (a protocol never mixes runs with and without)
  std::vector<ComparedRun> runs;    ///< in the order given
  std::vector<PairwiseTest> tests;  ///< every pair once per metric (percent cleared only for clutter)
};

struct CompareOptions {
  double alpha = 0.05;  ///< family-wise error rate of each protocol's family of tests of one metric
};

/// Groups runs by scene (first appearance order) and tests every pair. Throws std::invalid_argument when two
/// runs of one scene name have different scene hashes (different scene files under one name), differ in clutter
/// mode or in having shaken (`--shake`), when two runs of one scene share a label, or when fewer than one run is
/// given.
std::vector<ProtocolTable> buildComparison(const std::vector<ComparedRun>& runs, const CompareOptions& options = {});

/// The comparison as markdown: per protocol a table (rate, 95% Wilson interval, percent cleared with its
/// interval, top failure reasons) and the pairwise tests.
std::string comparisonMarkdown(const std::vector<ProtocolTable>& tables, const CompareOptions& options = {});

/// The same as one self-contained HTML page (inline CSS and SVG bar charts with error bars, no scripts).
std::string comparisonHtml(const std::vector<ProtocolTable>& tables, const CompareOptions& options = {});

/// The same as JSON (for scripts): {"alpha", "protocols": [{"scene", "clutter", "runs": [...], "tests": [...]}]}.
nlohmann::json comparisonJson(const std::vector<ProtocolTable>& tables, const CompareOptions& options = {});

}  // namespace graspbench::trials
