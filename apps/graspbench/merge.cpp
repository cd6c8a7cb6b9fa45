// `graspbench merge`: the shards of a sharded trials run, or of a datagen run, joined into one (docs/scaling.md).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "command_helpers.hpp"
#include "graspbench/trials/datagen.hpp"
#include "graspbench/trials/merge.hpp"

namespace graspbench::cli {
namespace fs = std::filesystem;
namespace {

struct MergeArgs {
  std::vector<std::string> shard_dirs;
  std::string out, datagen;
  int trials = 0;
  bool allow_partial = false, overwrite = false, no_thumbnails = false;
};

void mergeTrials(const MergeArgs& a, bool trials_given) {
  if (a.out.empty()) throw UsageError("merge: give --out DIR and the shard folders (or --datagen DIR)");
  if (a.shard_dirs.empty()) throw UsageError("merge: give the shard folders after --out DIR");
  trials::MergeOptions o;
  o.shard_dirs = a.shard_dirs;
  o.out_dir = a.out;
  if (trials_given) o.trials = a.trials;
  o.allow_partial = a.allow_partial;
  o.overwrite = a.overwrite;
  o.thumbnails = !a.no_thumbnails;
  ensureWritableDirectory(a.out);
  trials::MergeResult m;
  try {
    m = trials::mergeRuns(o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  std::ifstream in(m.run.summary_path);
  const nlohmann::json s = nlohmann::json::parse(in);
  std::printf("merged %zu shard folders: %d of %d trials", a.shard_dirs.size(), m.run.trials, m.run_trials);
  if (!m.missing.empty())
    std::printf(" (missing %zu: %s)", m.missing.size(), trials::formatIndexRanges(m.missing).c_str());
  std::printf("\n");
  printOutcome(m.run, s.value("detector", ""), s["scene"].value("name", ""), s.value("clutter", false));
  std::printf("longest shard %.1f s wall, %.1f s summed over the shards\n", s.value("wall_seconds", 0.0),
              s["merge"].value("wall_seconds_sum", 0.0));
  if (m.git_commits.size() > 1) {
    std::fprintf(stderr, "graspbench: warning: the records come from %zu git commits:", m.git_commits.size());
    for (const std::string& c : m.git_commits) std::fprintf(stderr, " %s", c.c_str());
    std::fprintf(stderr, "\n");
  }
  std::printf("wrote %s, %s, %s\n", m.run.records_path.c_str(), m.run.summary_path.c_str(), m.run.report_path.c_str());
}

/// Datagen shards are folders DIR/shard-i-of-n/ that finish with a shard.json; the root files are written
/// from them by the code the last finishing shard runs (combineDatagenShards), here on demand.
void mergeDatagen(const std::string& dir) {
  if (!fs::is_directory(dir)) throw UsageError(dir + ": --datagen: no such folder");
  const std::regex name_re(R"(shard-(\d+)-of-(\d+))");
  std::map<int, std::set<int>> found;  // count -> indices with a folder
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (e.is_directory() && std::regex_match(name, m, name_re)) found[std::stoi(m[2])].insert(std::stoi(m[1]));
  }
  if (found.empty())
    throw UsageError(dir + ": --datagen: no shard-i-of-n folders (not a `graspbench datagen --out` folder?)");
  if (found.size() > 1) {
    std::string counts;
    for (const auto& [n, idx] : found) counts += (counts.empty() ? "" : ", ") + std::to_string(n);
    throw UsageError(dir + ": --datagen: shards of different counts (of " + counts +
                     "); keep one run's shards in a folder");
  }
  const int n = found.begin()->first;
  std::string missing;
  for (int i = 0; i < n; ++i) {
    const fs::path f = fs::path(dir) / ("shard-" + std::to_string(i) + "-of-" + std::to_string(n)) / "shard.json";
    if (!fs::is_regular_file(f)) missing += (missing.empty() ? "" : ", ") + f.string();
  }
  if (!missing.empty()) throw UsageError("--datagen: unfinished shards (no shard.json): " + missing);
  try {
    if (!trials::combineDatagenShards(dir, n))
      throw UsageError(dir + ": --datagen: a shard of " + std::to_string(n) + " is unfinished");
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const UsageError*>(&e)) throw;
    throw UsageError(e.what());
  }
  std::printf("dataset complete: %s from %d shards (objects.json, splits.json, camera.json, datagen.json)\n",
              dir.c_str(), n);
}

}  // namespace

void addMergeCommand(CLI::App& app) {
  auto a = std::make_shared<MergeArgs>();
  auto* c = app.add_subcommand("merge", "Join the shards of a sharded trials run (or of a datagen run) into one run");
  auto* out = c->add_option("--out", a->out, "Folder of the merged trials.jsonl, summary.json and report.html");
  auto* dirs = c->add_option("shard_dirs", a->shard_dirs, "Output folders of `graspbench trials --shard i/n`");
  auto* trials = c->add_option("--trials", a->trials, "The run's trial count (default: from the shards' summary.json)");
  auto* partial =
      c->add_flag("--allow-partial", a->allow_partial, "Merge although trials are missing (the summary lists them)");
  auto* overwrite = c->add_flag("--overwrite", a->overwrite, "Replace an earlier merge in --out");
  auto* no_thumbs = c->add_flag("--no-thumbnails", a->no_thumbnails, "Do not copy the shards' thumbnails");
  auto* datagen = c->add_option("--datagen", a->datagen,
                                "Write the root files of a datagen --out folder whose shards all finished");
  for (CLI::Option* opt : {out, dirs, trials, partial, overwrite, no_thumbs}) datagen->excludes(opt);
  c->callback([a, trials, datagen] {
    if (datagen->count())
      mergeDatagen(a->datagen);
    else
      mergeTrials(*a, trials->count() > 0);
  });
}

}  // namespace graspbench::cli
