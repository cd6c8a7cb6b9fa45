#include "graspbench/trials/merge.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "report.hpp"

namespace graspbench::trials {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// What a shard folder holds: its record lines and, when it finished, its summary.
struct Shard {
  fs::path dir, records;
  std::vector<std::string> lines;
  std::optional<json> summary;
};

Shard readShard(const std::string& dir) {
  Shard s;
  s.dir = dir;
  if (!fs::is_directory(s.dir)) throw std::invalid_argument(dir + ": shard folder not found");
  s.records = s.dir / "trials.jsonl";
  if (!fs::is_regular_file(s.records))
    throw std::invalid_argument(s.records.string() + ": not found (a `graspbench trials` output folder holds one)");
  s.lines = readRecordLines(s.records.string());  // a cut-off last line (a killed shard) is left out
  const fs::path summary = s.dir / "summary.json";
  if (fs::exists(summary)) {
    std::ifstream in(summary);
    json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object()) throw std::invalid_argument(summary.string() + ": not a JSON object");
    s.summary = std::move(j);
  }
  return s;
}

/// The provenance of a record, for summarize(); the inverse of the runner's provenance keys.
Provenance provenanceOf(const json& rec) {
  const json p = rec.value("provenance", json::object());
  const json pose = p.value("pose", json::object());
  Provenance o;
  o.scene_path = p.value("scene", std::string());
  o.scene_name = p.value("scene_name", std::string());
  o.scene_hash = p.value("scene_hash", std::string());
  o.detector = p.value("detector", std::string());
  o.model_path = p.value("model", std::string());
  o.model_hash = p.value("model_hash", std::string());
  o.git_commit = p.value("git_commit", std::string("unknown"));
  o.policy = p.value("policy", std::string());
  o.clutter = p.value("clutter", false);
  o.grasp_depth = pose.value("grasp_depth", 0.0);
  o.opening_margin = pose.value("opening_margin", 0.0);
  o.reject_wide = pose.value("reject_wide", false);
  o.round_top_depth = pose.value("round_top_depth", false);      // runs from before it existed used grasp_depth
  o.pad_side_clearance = pose.value("pad_side_clearance", 0.0);  // and these had no clearance line
  o.seed = rec.value("seed", std::uint64_t{0});
  o.shake = shakeFromProvenance(p);
  return o;
}

std::string where(const Shard& s, size_t line_index) {
  return s.records.string() + ": line " + std::to_string(line_index + 1);
}

void writeFileAtomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw std::runtime_error(tmp.string() + ": write failed");
  }
  fs::rename(tmp, file);
}

}  // namespace

std::string formatIndexRanges(const std::vector<int>& v) {
  std::string out;
  for (size_t i = 0; i < v.size();) {
    size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += std::to_string(v[i]);
    if (j > i) out += "-" + std::to_string(v[j]);
    i = j + 1;
  }
  return out;
}

namespace {

/// The run's trial count N and where it came from (for messages).
struct RunLength {
  int trials = 0;
  std::string from;  // "--trials" or the summary.json that gave it
};

/// N: given, or what the shards' summaries say (they must agree with it and with each other).
RunLength runLength(const std::vector<Shard>& shards, const std::optional<int>& given) {
  std::optional<int> n = given;
  std::string n_from = "--trials";
  for (const Shard& s : shards) {
    if (!s.summary) continue;
    const json rt = s.summary->value("shard", json::object()).value("run_trials", json());
    if (!rt.is_number_integer()) continue;  // a summary written before runs recorded their shard
    const std::string file = (s.dir / "summary.json").string();
    if (!n) {
      n = rt.get<int>();
      n_from = file;
    } else if (rt.get<int>() != *n) {
      throw std::invalid_argument(file + ": shard.run_trials: " + rt.dump() + ", but " + n_from + " says " +
                                  std::to_string(*n) + " (shards of runs of different lengths)");
    }
  }
  if (!n)
    throw std::invalid_argument(
        "merge: no shard has a summary.json with shard.run_trials (all were killed before "
        "finishing?); give the run's trial count with --trials N");
  return {*n, n_from};
}

/// Every record of the shards, checked: which line holds each trial, the first record and the commits.
struct RecordIndex {
  std::optional<json> ref;  // the first record: every other one must belong to its run
  std::string ref_where;
  std::map<int, std::pair<size_t, size_t>> owner;  // trial -> (shard, line)
  std::set<std::string> commits;
};

/// Throws unless `rec` (at `at`) belongs to the run of the first record: same run identity keys, same seed.
void checkSameRun(const json& rec, const std::string& at, const RecordIndex& index) {
  const json p = rec.value("provenance", json::object());
  const json rp = index.ref->value("provenance", json::object());
  for (const char* key : kRunIdentityKeys)
    if (p.value(key, json()) != rp.value(key, json()))
      throw std::invalid_argument(at + ": provenance." + key + ": " + p.value(key, json()).dump() + ", but " +
                                  index.ref_where + " has " + rp.value(key, json()).dump() +
                                  " (records of different runs)");
  if (rec.value("seed", json()) != index.ref->value("seed", json()))
    throw std::invalid_argument(at + ": seed: " + rec.value("seed", json()).dump() + ", but " + index.ref_where +
                                " has " + index.ref->value("seed", json()).dump() + " (records of different runs)");
}

/// One pass over every record: same run, index in range, no index twice.
RecordIndex indexRecords(const std::vector<Shard>& shards, const RunLength& n) {
  RecordIndex index;
  for (size_t si = 0; si < shards.size(); ++si) {
    const Shard& s = shards[si];
    for (size_t li = 0; li < s.lines.size(); ++li) {
      const json rec = json::parse(s.lines[li]);
      const int t = rec["trial"].get<int>();
      if (t < 0 || t >= n.trials)
        throw std::invalid_argument(where(s, li) + ": trial: expected 0.." + std::to_string(n.trials - 1) + " (" +
                                    n.from + ": " + std::to_string(n.trials) + " trials), got " + std::to_string(t));
      if (auto it = index.owner.find(t); it != index.owner.end())
        throw std::invalid_argument(where(s, li) + ": trial " + std::to_string(t) + " is also in " +
                                    where(shards[it->second.first], it->second.second) +
                                    " (overlapping shards: each index must come from exactly one)");
      index.owner[t] = {si, li};
      const json p = rec.value("provenance", json::object());
      index.commits.insert(p.value("git_commit", std::string("unknown")));
      if (!index.ref) {
        index.ref = rec;
        index.ref_where = where(s, li);
        continue;
      }
      checkSameRun(rec, where(s, li), index);
    }
  }
  if (!index.ref) throw std::invalid_argument("merge: the shard folders hold no trial records");
  return index;
}

/// Output folder: never a shard's own (its trials.jsonl would be replaced by the merge). Returns the path
/// of the merged trials.jsonl.
fs::path prepareOutputFolder(const MergeOptions& o, const std::vector<Shard>& shards) {
  fs::create_directories(o.out_dir);
  const fs::path out(o.out_dir);
  for (const Shard& s : shards)
    if (fs::equivalent(out, s.dir))
      throw std::invalid_argument("--out: " + o.out_dir + " is the shard folder " + s.dir.string() +
                                  "; choose another folder");
  const fs::path records = out / "trials.jsonl";
  if (fs::exists(records) && !o.overwrite)
    throw std::invalid_argument(records.string() + ": exists; pass --overwrite to replace it, or choose another --out");
  if (o.overwrite) fs::remove_all(out / "thumbs");
  return records;
}

/// Writes the records in trial order, each line as its shard wrote it, and copies their thumbnails (when
/// `o.thumbnails`). Returns the lines; `any_thumbs` tells whether a thumbnail was copied.
std::vector<std::string> writeMergedRecords(const MergeOptions& o, const std::vector<Shard>& shards,
                                            const RecordIndex& index, const fs::path& records, bool& any_thumbs) {
  const fs::path out(o.out_dir);
  std::string text;
  std::vector<std::string> lines;
  any_thumbs = false;
  for (const auto& [t, at] : index.owner) {
    const Shard& s = shards[at.first];
    lines.push_back(s.lines[at.second]);
    text += s.lines[at.second] + '\n';
    char name[32];
    std::snprintf(name, sizeof name, "thumbs/%04d.jpg", t);
    if (o.thumbnails && fs::is_regular_file(s.dir / name)) {
      fs::create_directories(out / "thumbs");
      fs::copy_file(s.dir / name, out / name, fs::copy_options::overwrite_existing);
      any_thumbs = true;
    }
  }
  writeFileAtomically(records, text);
  return lines;
}

/// The shards as the merged summary lists them, with their wall times and whether any used ground truth.
struct ShardTotals {
  json list = json::array();
  double wall_max = 0, wall_sum = 0;
  bool ground_truth = false;
};

/// The merged run took as long as its longest shard when the shards ran side by side.
ShardTotals shardTotals(const std::vector<Shard>& shards) {
  ShardTotals totals;
  for (size_t si = 0; si < shards.size(); ++si) {
    const Shard& s = shards[si];
    json e = {{"dir", s.dir.string()}, {"records", s.lines.size()}, {"summary", s.summary.has_value()}};
    if (s.summary) {
      const double w = s.summary->value("wall_seconds", 0.0);
      totals.wall_max = std::max(totals.wall_max, w);
      totals.wall_sum += w;
      totals.ground_truth = totals.ground_truth || s.summary->value("ground_truth", false);
      e["wall_seconds"] = w;
      if (s.summary->contains("shard")) e["shard"] = (*s.summary)["shard"];
    }
    totals.list.push_back(std::move(e));
  }
  return totals;
}

}  // namespace

MergeResult mergeRuns(const MergeOptions& o) {
  if (o.shard_dirs.empty()) throw std::invalid_argument("merge: expected at least one shard folder, got none");
  if (o.out_dir.empty()) throw std::invalid_argument("--out: expected a folder, got an empty path");
  if (o.trials && *o.trials <= 0)
    throw std::invalid_argument("--trials: expected > 0, got " + std::to_string(*o.trials));
  std::vector<Shard> shards;
  for (const std::string& d : o.shard_dirs) shards.push_back(readShard(d));
  const RunLength n = runLength(shards, o.trials);
  const RecordIndex index = indexRecords(shards, n);

  MergeResult res;
  res.run_trials = n.trials;
  for (int t = 0; t < n.trials; ++t)
    if (!index.owner.count(t)) res.missing.push_back(t);
  if (!res.missing.empty() && !o.allow_partial)
    throw std::invalid_argument("merge: missing trial indices " + formatIndexRanges(res.missing) + " (" +
                                std::to_string(res.missing.size()) + " of " + std::to_string(n.trials) +
                                "): a shard not given or not finished; resume it (`graspbench trials ... --shard i/n "
                                "--resume`) or pass --allow-partial");
  res.git_commits.assign(index.commits.begin(), index.commits.end());

  const fs::path records = prepareOutputFolder(o, shards);
  bool any_thumbs = false;
  const std::vector<std::string> lines = writeMergedRecords(o, shards, index, records, any_thumbs);
  const ShardTotals totals = shardTotals(shards);
  const json extra = {{"shard", {{"index", 0}, {"count", 1}, {"run_trials", n.trials}}},
                      {"merge",
                       {{"shards", totals.list},
                        {"missing", res.missing},
                        {"missing_ranges", formatIndexRanges(res.missing)},
                        {"partial", !res.missing.empty()},
                        {"git_commits", res.git_commits},
                        {"wall_seconds_sum", totals.wall_sum}}}};
  res.run = writeSummaryAndReport(fs::path(o.out_dir), lines, provenanceOf(*index.ref), totals.ground_truth,
                                  totals.wall_max, any_thumbs, extra);
  return res;
}

}  // namespace graspbench::trials
