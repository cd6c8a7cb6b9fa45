// `graspbench compare`: finished runs, or detectors × scenes run here, side by side with intervals and
// Holm-corrected pairwise tests (docs/compare.md).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "command_helpers.hpp"
#include "graspbench/common/atomic_file.hpp"
#include "graspbench/trials/compare.hpp"
#include "graspbench/trials/runner.hpp"

namespace graspbench::cli {
namespace fs = std::filesystem;
namespace {

struct CompareArgs {
  std::vector<std::string> runs;       ///< DIR or LABEL=DIR
  std::vector<std::string> detectors;  ///< run mode
  std::vector<std::string> scenes;     ///< run mode
  std::vector<std::string> models;     ///< DETECTOR=PATH
  std::string out;
  int trials = 200, jobs = 1;
  unsigned long long seed = 1;
  double alpha = 0.05;
};

/// "dsgd=assets/models/x.dsgd" -> {dsgd: path}; every path must exist.
std::map<std::string, std::string> parseModels(const std::vector<std::string>& items) {
  std::map<std::string, std::string> models;
  for (const std::string& kv : items) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == kv.size())
      throw UsageError("--model: expected DETECTOR=PATH, got '" + kv + "'");
    const std::string path = kv.substr(eq + 1);
    if (!fs::is_regular_file(path)) throw UsageError(path + ": --model " + kv.substr(0, eq) + ": no such file");
    models[kv.substr(0, eq)] = path;
  }
  return models;
}

/// Runs every detector on every scene into OUT/runs/<scene>-<detector>/, resuming what an earlier call left.
std::vector<std::pair<std::string, fs::path>> runGrid(const CompareArgs& a, bool seed_given) {
  if (a.trials <= 0) throw UsageError("--trials: expected > 0, got " + std::to_string(a.trials));
  if (a.jobs <= 0) throw UsageError("--jobs: expected > 0, got " + std::to_string(a.jobs));
  if (a.scenes.empty()) throw UsageError("--detectors needs --scenes (a list of scene files)");
  const auto models = parseModels(a.models);
  trials::registerAvailableDetectors();
  for (const std::string& d : a.detectors)
    if (!DetectorRegistry::instance().contains(d)) throw UsageError("--detectors: unknown detector '" + d + "'");
  for (const auto& [d, path] : models)
    if (std::find(a.detectors.begin(), a.detectors.end(), d) == a.detectors.end())
      throw UsageError("--model " + d + "=" + path + ": '" + d + "' is not in --detectors");

  std::vector<std::pair<std::string, fs::path>> dirs;
  for (const std::string& scene_file : a.scenes) {
    const sim::Scene scene = loadSceneOrThrow(scene_file);
    for (const std::string& d : a.detectors) {
      trials::RunOptions o;
      o.detector = d;
      if (auto m = models.find(d); m != models.end()) o.model_path = m->second;
      o.trials = a.trials;
      o.seed = seed_given ? a.seed : scene.seed;
      o.jobs = a.jobs;
      const fs::path dir = fs::path(a.out) / "runs" / (fs::path(scene_file).stem().string() + "-" + d);
      o.out_dir = dir.string();
      o.resume = fs::exists(dir / "trials.jsonl");
      o.thumbnails = false;
      o.progress = &std::cerr;
      o.progress_tty = isatty(fileno(stderr));
      std::fprintf(stderr, "compare: %s on %s -> %s\n", d.c_str(), scene.name.c_str(), dir.c_str());
      try {
        trials::runTrials(scene, o);
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
      }
      dirs.emplace_back("", dir);
    }
  }
  return dirs;
}

void runCompareCommand(const CompareArgs& a, bool seed_given) {
  if (a.runs.empty() == a.detectors.empty())
    throw UsageError(
        "compare: give run folders (DIR or LABEL=DIR) or --detectors with --scenes, not both and not neither");
  if (!(a.alpha > 0 && a.alpha < 1)) throw UsageError("--alpha: expected (0, 1), got " + std::to_string(a.alpha));
  ensureWritableDirectory(a.out);

  std::vector<std::pair<std::string, fs::path>> dirs;
  if (!a.detectors.empty()) {
    dirs = runGrid(a, seed_given);
  } else {
    for (const std::string& item : a.runs) {
      // LABEL=DIR, unless the whole argument is a folder (a folder name may hold '=').
      const auto eq = item.find('=');
      if (eq != std::string::npos && eq > 0 && !fs::is_directory(item))
        dirs.emplace_back(item.substr(0, eq), item.substr(eq + 1));
      else
        dirs.emplace_back("", item);
    }
  }
  std::vector<trials::ComparedRun> runs;
  try {
    for (const auto& [label, dir] : dirs) runs.push_back(trials::readComparedRun(dir, label));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  trials::CompareOptions o;
  o.alpha = a.alpha;
  std::vector<trials::ProtocolTable> tables;
  try {
    tables = trials::buildComparison(runs, o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const fs::path out(a.out);
  writeFileAtomically(out / "comparison.md", trials::comparisonMarkdown(tables, o));
  writeFileAtomically(out / "comparison.html", trials::comparisonHtml(tables, o));
  writeFileAtomically(out / "comparison.json", trials::comparisonJson(tables, o).dump(2) + "\n");

  for (const trials::ProtocolTable& t : tables) {
    std::printf("%s:\n", t.scene_name.c_str());
    for (const trials::ComparedRun& r : t.runs)
      std::printf("  %-28s %d/%d = %.1f%% successful, %.1f%% cleared\n", r.label.c_str(), r.successes, r.attempts,
                  100.0 * r.successes / r.attempts, 100.0 * r.objects_cleared / r.objects_placed);
    int significant = 0;
    for (const trials::PairwiseTest& test : t.tests) significant += test.significant;
    std::printf("  %d of %zu pairwise tests significant after Holm at alpha %.2f\n", significant, t.tests.size(),
                a.alpha);
  }
  std::printf("wrote %s, %s, %s\n", (out / "comparison.md").c_str(), (out / "comparison.html").c_str(),
              (out / "comparison.json").c_str());
}

}  // namespace

void addCompareCommand(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  auto* c = app.add_subcommand(
      "compare", "Compare runs (or detectors x scenes): tables with 95% intervals and Holm-corrected pairwise tests");
  c->add_option("runs", a->runs, "Output folders of `graspbench trials` or `merge`, as DIR or LABEL=DIR");
  c->add_option("--detectors", a->detectors, "Run mode: detectors to run on every --scenes file")->delimiter(',');
  c->add_option("--scenes", a->scenes, "Run mode: scene files")->delimiter(',');
  c->add_option("--model", a->models, "Run mode: DETECTOR=PATH, the model file of a learned detector (repeatable)");
  c->add_option("--trials", a->trials, "Run mode: trials (rounds) per detector and scene")->capture_default_str();
  auto* seed = c->add_option("--seed", a->seed, "Run mode: run seed (default: each scene's seed)");
  c->add_option("--jobs", a->jobs, "Run mode: worker threads")->capture_default_str();
  c->add_option("--alpha", a->alpha, "Family-wise error rate of each protocol's pairwise tests")->capture_default_str();
  c->add_option("--out", a->out, "Folder for comparison.md, comparison.html, comparison.json (and runs/ in run mode)")
      ->required();
  c->callback([a, seed] { runCompareCommand(*a, seed->count() > 0); });
}

}  // namespace graspbench::cli
