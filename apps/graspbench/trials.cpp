// `graspbench trials` (the batch runner) and `graspbench check` (the CI regression gate); docs/trials.md.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <tuple>

#include <nlohmann/json.hpp>

#include "command_helpers.hpp"
#include "graspbench/trials/runner.hpp"
#include "graspbench/trials/stats.hpp"

namespace graspbench::cli {
namespace {

struct TrialsArgs {
  std::string scene, detector = "analytic", model, out, policy = "most-confident", shard = "0/1";
  std::vector<std::string> params;
  int trials = 200, jobs = 1;
  unsigned long long seed = 1;
  trials::RectToPoseOptions pose;
  bool reject_wide = false;
  bool fixed_grasp_depth = false;
  bool resume = false, overwrite = false, no_thumbnails = false, clutter = false, single = false;
  bool shake = false;
};

/// The checks and options that need no scene, made before it loads (loading takes seconds): counts, shard,
/// policy, detector and its params, model file.
trials::RunOptions optionsBeforeScene(const TrialsArgs& a) {
  if (a.trials <= 0) throw UsageError("--trials: expected > 0, got " + std::to_string(a.trials));
  if (a.jobs <= 0) throw UsageError("--jobs: expected > 0, got " + std::to_string(a.jobs));
  if (a.clutter && a.single) throw UsageError("--clutter and --single exclude each other");
  trials::RunOptions o;
  std::tie(o.shard_index, o.shard_count) = parseShard(a.shard);
  try {  // before the scene loads (seconds)
    trials::shardTrials(a.trials, o.shard_index, o.shard_count);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  try {
    o.trial.policy = trials::SelectionPolicy::parse(a.policy);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  // Checked before the scene is loaded (loading takes seconds).
  trials::registerAvailableDetectors();
  if (!DetectorRegistry::instance().contains(a.detector)) {
    std::string known;
    for (const auto& [name, desc] : DetectorRegistry::instance().list()) known += (known.empty() ? "" : ", ") + name;
    throw UsageError("--detector: unknown detector '" + a.detector + "' (known: " + known + ")");
  }
  for (const auto& [key, value] : parseParams(a.params)) o.detector_params[key] = value;
  if (!a.model.empty() && !std::filesystem::is_regular_file(a.model))
    throw UsageError(a.model + ": --model: no such file");
  return o;
}

/// --grasp-depth, --opening-margin and --pad-side-clearance against the scene's gripper, into `o`.
void setPoseOptions(const TrialsArgs& a, const sim::Scene& scene, trials::RunOptions& o) {
  if (!(a.pose.grasp_depth >= 0 && a.pose.grasp_depth < 0.2))
    throw UsageError("--grasp-depth: expected metres in [0, 0.2), got " + std::to_string(a.pose.grasp_depth));
  // The margin must leave room inside the stroke of the scene's gripper (read from its URDF).
  const double stroke = scene.gripper.max_opening;
  if (!(a.pose.opening_margin >= 0 && a.pose.opening_margin < stroke))
    throw UsageError("--opening-margin: expected metres in [0, " + std::to_string(stroke) + ") (the stroke of " +
                     scene.robot.urdf + "), got " + std::to_string(a.pose.opening_margin));
  if (!(a.pose.pad_side_clearance >= 0 && a.pose.pad_side_clearance < 0.5 * stroke))
    throw UsageError("--pad-side-clearance: expected metres in [0, " + std::to_string(0.5 * stroke) +
                     ") (half the stroke of " + scene.robot.urdf + "), got " +
                     std::to_string(a.pose.pad_side_clearance));
  o.trial.pose = a.pose;
  o.trial.pose.reject_wider_than_stroke = a.reject_wide;
  o.trial.pose.round_top_depth = !a.fixed_grasp_depth;
}

/// The lines a run ends with: its shard, the outcome, the shake, the stage times and the files written.
void printRun(const TrialsArgs& a, const trials::RunOptions& o, const sim::Scene& scene, const trials::RunResult& r) {
  std::ifstream in(r.summary_path);
  const nlohmann::json s = nlohmann::json::parse(in);
  if (o.shard_count > 1)
    std::printf("shard %d/%d: trials t with t mod %d = %d (%d of %d)\n", o.shard_index, o.shard_count, o.shard_count,
                o.shard_index, r.trials, a.trials);
  printOutcome(r, a.detector, scene.name, s.value("clutter", false));
  if (r.held_and_survived_shake) {
    const auto [held, survived] = *r.held_and_survived_shake;
    std::printf("survived shake: %d of %d held (%.1f%%)\n", survived, held, held ? 100.0 * survived / held : 0.0);
  }
  std::printf(
      "ran %d trials (%d resumed) in %.1f s wall; stages: reset %.0f%%, render %.0f%%, detect %.0f%%, execute %.0f%%; "
      "physics %.2fx real time\n",
      r.ran, r.trials - r.ran, r.wall_seconds, 100 * s["stage_share"].value("reset", 0.0),
      100 * s["stage_share"].value("render", 0.0), 100 * s["stage_share"].value("detect", 0.0),
      100 * s["stage_share"].value("execute", 0.0), s.value("real_time_factor", 0.0));
  std::printf("wrote %s, %s, %s\n", r.records_path.c_str(), r.summary_path.c_str(), r.report_path.c_str());
}

void runTrialsCommand(const TrialsArgs& a, bool seed_given) {
  trials::RunOptions o = optionsBeforeScene(a);
  const sim::Scene scene = loadSceneOrThrow(a.scene);
  ensureWritableDirectory(a.out);
  o.detector = a.detector;
  o.model_path = a.model;
  o.trials = a.trials;
  o.seed = seed_given ? a.seed : scene.seed;
  o.jobs = a.jobs;
  o.out_dir = a.out;
  setPoseOptions(a, scene, o);
  o.resume = a.resume;
  o.overwrite = a.overwrite;
  if (a.clutter) o.clutter = true;
  if (a.single) o.clutter = false;
  o.trial.execution.shake.enabled = a.shake;
  o.thumbnails = !a.no_thumbnails;
  o.progress = &std::cerr;
  o.progress_tty = isatty(fileno(stderr));
  trials::RunResult r;
  try {
    r = trials::runTrials(scene, o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  printRun(a, o, scene, r);
}

nlohmann::json readSummary(const std::string& path, const char* what) {
  if (!std::filesystem::is_regular_file(path)) throw UsageError(path + ": " + what + ": no such file");
  std::ifstream in(path);
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw UsageError(path + ": " + what + ": not a JSON object");
  return j;
}

/// (successes, trials) of a summary: grasp attempts for clutter summaries.
std::pair<int, int> counts(const nlohmann::json& j, const std::string& path) {
  const char* n_key = j.contains("attempts") ? "attempts" : "trials";
  for (const char* key : {"successes", n_key})
    if (!j.contains(key) || !j[key].is_number_integer() || j[key].get<long long>() < 0)
      throw UsageError(path + ": " + key + ": expected a non-negative integer, got " +
                       (j.contains(key) ? j[key].dump() : "nothing"));
  const int s = j["successes"].get<int>(), n = j[n_key].get<int>();
  if (s > n)
    throw UsageError(path + ": successes: expected <= " + std::string(n_key) + " (" + std::to_string(n) + "), got " +
                     std::to_string(s));
  if (n == 0) throw UsageError(path + ": " + n_key + ": expected > 0, got 0");
  return {s, n};
}

struct CheckArgs {
  std::string summary, baseline;
  double min_success = -1;
  double alpha = 0.05;
};

/// `check`: exits 1 on a significant regression against --baseline or --min-success.
void runCheck(const CheckArgs& a, bool baseline_given, bool min_given) {
  if (!baseline_given && !min_given) throw UsageError("check: give --baseline FILE or --min-success X");
  if (!(a.alpha > 0 && a.alpha < 1)) throw UsageError("--alpha: expected in (0, 1), got " + std::to_string(a.alpha));
  const nlohmann::json run = readSummary(a.summary, "summary");
  const auto [s, n] = counts(run, a.summary);
  trials::CheckResult r;
  if (baseline_given) {
    const nlohmann::json b = readSummary(a.baseline, "--baseline");
    // A shaken run's successes also survived the shake: against a baseline without one it would look worse.
    if (run.contains("shake") != b.contains("shake"))
      throw UsageError(a.summary + (run.contains("shake") ? " shook the held objects (--shake)" : " did not shake") +
                       " but the baseline " + a.baseline + (b.contains("shake") ? " did (--shake)" : " did not") +
                       ": compare runs of one protocol");
    const auto [bs, bn] = counts(b, a.baseline);
    r = trials::checkAgainstBaseline(s, n, bs, bn, a.alpha);
    std::printf("run      %s: %d/%d = %.1f%%\nbaseline %s: %d/%d = %.1f%%\n", a.summary.c_str(), s, n, 100.0 * s / n,
                a.baseline.c_str(), bs, bn, 100.0 * bs / bn);
  } else {
    if (!(a.min_success >= 0 && a.min_success <= 1))
      throw UsageError("--min-success: expected a rate in [0, 1], got " + std::to_string(a.min_success));
    r = trials::checkAgainstMinimum(s, n, a.min_success, a.alpha);
    std::printf("run %s: %d/%d = %.1f%%, required minimum %.1f%%\n", a.summary.c_str(), s, n, 100.0 * s / n,
                100 * a.min_success);
  }
  std::printf("%s: %s\n%s\n", r.method.c_str(), r.explanation.c_str(), r.regression ? "FAIL: regression" : "PASS");
  std::fflush(stdout);
  if (r.regression) std::exit(1);
}

void addRunCommand(CLI::App& app) {
  auto args = std::make_shared<TrialsArgs>();
  auto* t = app.add_subcommand(
      "trials", "Run seeded grasp trials with a detector and write trials.jsonl, summary.json, report.html");
  t->add_option("--scene", args->scene, "Scene YAML file")->required();
  t->add_option("--detector", args->detector, "Detector name (analytic, oracle, random, exec, dsgd, ...)")
      ->capture_default_str();
  t->add_option("--model", args->model, "Model file for learned detectors");
  t->add_option("--param", args->params, "Detector option key=value (repeatable)");
  t->add_option("--trials", args->trials, "Number of trials (> 0)")->capture_default_str();
  t->add_option("--shard", args->shard,
                "Run only the trials t with t mod n == i (i/n); `graspbench merge` joins the shards")
      ->capture_default_str();
  auto* seed_opt = t->add_option("--seed", args->seed, "Run seed (default: the scene's seed)");
  t->add_option("--jobs", args->jobs, "Worker threads; results do not depend on it")->capture_default_str();
  t->add_option("--out", args->out, "Output folder")->required();
  auto* resume = t->add_flag("--resume", args->resume, "Continue an interrupted run in --out");
  t->add_flag("--overwrite", args->overwrite, "Replace an earlier run's trials.jsonl and thumbs/ in --out")
      ->excludes(resume);
  t->add_option("--policy", args->policy, "most-confident | random-above:<threshold>")->capture_default_str();
  t->add_flag("--clutter", args->clutter, "Clutter rounds (default when the scene places more than one object)");
  t->add_flag("--single", args->single, "One attempt per trial even in a multi-object scene");
  t->add_option("--grasp-depth", args->pose.grasp_depth,
                "TCP beyond the deprojected surface point along the approach, m")
      ->capture_default_str();
  t->add_option("--opening-margin", args->pose.opening_margin, "Added to the rectangle's metric width, m")
      ->capture_default_str();
  t->add_option("--pad-side-clearance", args->pose.pad_side_clearance,
                "Free space the pad check wants beside each pad's inner face, m (0 = none)")
      ->capture_default_str();
  t->add_flag("--fixed-grasp-depth", args->fixed_grasp_depth,
              "Use --grasp-depth on round tops too (default: a round top is grasped at its widest part)");
  t->add_flag("--reject-wide", args->reject_wide,
              "Skip rectangles wider than the stroke instead of clamping the opening");
  t->add_flag("--no-thumbnails", args->no_thumbnails, "Do not write thumbs/ (report without images)");
  t->add_flag("--shake", args->shake,
              "Shake each held object after the hold (docs/trials.md, Shake test); off: the paper's protocol");
  t->callback([args, seed_opt] { runTrialsCommand(*args, seed_opt->count() > 0); });
}

void addCheckCommand(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  auto* c = app.add_subcommand("check", "CI gate: exit 1 when a run's success rate is significantly below a baseline");
  c->add_option("summary", args->summary, "summary.json of the run to check")->required();
  auto* base = c->add_option("--baseline", args->baseline, "summary.json of the baseline run");
  auto* min = c->add_option("--min-success", args->min_success, "Required success rate in [0, 1]");
  c->add_option("--alpha", args->alpha, "Significance level of the one-sided test")->capture_default_str();
  base->excludes(min);
  c->callback([args, base, min] { runCheck(*args, base->count() > 0, min->count() > 0); });
}

}  // namespace

void addTrialsCommand(CLI::App& app) {
  addRunCommand(app);
  addCheckCommand(app);
}

}  // namespace graspbench::cli
