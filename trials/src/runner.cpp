#include "graspbench/trials/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graspbench/common/cores.hpp"
#include "graspbench/common/build_info.hpp"
#include "graspbench/common/fnv1a.hpp"
#include "graspbench/common/worker_pool.hpp"
#include "graspbench/detector/grasp_rect_json.hpp"
#include "graspbench/sim/rng.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "graspbench/trials/stats.hpp"

#if __has_include("graspbench/detector/torch_detectors.hpp") && defined(GRASPBENCH_HAVE_TORCH)
#include "graspbench/detector/torch_detectors.hpp"
#define GRASPBENCH_TRIALS_TORCH 1
#endif

namespace graspbench::trials {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json forces(const sim::FingerContact& c) { return json::array({c.left_n, c.right_n}); }

json attemptJson(const Attempt& a, const TrialResult& r, bool shake) {
  json j;
  j["object"] = a.object;
  j["object_tags"] = json::array();
  for (size_t i = 0; i < r.placed.size(); ++i)
    if (r.placed[i] == a.object && i < r.placed_tags.size()) j["object_tags"] = r.placed_tags[i];
  j["outcome"] = a.success ? "success" : "failure";
  j["reason"] = sim::toString(a.reason);
  j["detail"] = a.detail;
  if (a.chosen && a.pose) {
    j["grasp"] = {{"candidate", *a.chosen},
                  {"rect", graspRectToJson(a.candidates[size_t(*a.chosen)])},
                  {"pose",
                   {{"position", vec3(a.pose->position)},
                    {"approach", vec3(a.pose->approach)},
                    {"yaw", a.pose->yaw},
                    {"opening", a.pose->opening}}},
                  {"tight", a.tight}};
  } else {
    j["grasp"] = nullptr;
  }
  j["candidates"] = a.candidates.size();
  j["candidates_tried"] = a.candidates_tried;
  j["finger_forces"] = {{"after_close", forces(a.execution.after_close)},
                        {"after_hold", forces(a.execution.after_hold)},
                        {"after_removal", forces(a.execution.after_removal)}};
  j["stages"] = {{"contact", a.execution.contact},
                 {"lifted", a.execution.lifted},
                 {"held", a.execution.held},
                 {"removed", a.execution.removed}};
  if (shake) {  // only then: records of runs without a shake stay as they were
    j["finger_forces"]["after_shake"] = forces(a.execution.after_shake);
    j["stages"]["shaken"] = a.execution.shaken;
    json segments = json::array();
    for (const sim::ShakeSegment& s : a.execution.shake)
      segments.push_back({{"axis", s.axis},
                          {"frequency", s.frequency},
                          {"peak_acceleration", s.peak_acceleration},
                          {"object_peak_displacement", s.object_peak_displacement},
                          {"object_acceleration", s.object_acceleration}});
    j["shake"] = segments;
  }
  j["times"] = {{"reset", a.times.reset},     {"render", a.times.render},           {"detect", a.times.detect},
                {"execute", a.times.execute}, {"execute_sim", a.times.execute_sim}, {"reset_sim", a.times.reset_sim}};
  return j;
}

json provenanceJson(const Provenance& p) {
  json j = {{"scene", p.scene_path},
            {"scene_name", p.scene_name},
            {"scene_hash", p.scene_hash},
            {"detector", p.detector},
            {"model", p.model_path},
            {"model_hash", p.model_hash},
            {"git_commit", p.git_commit},
            {"policy", p.policy},
            {"clutter", p.clutter},
            {"pose",
             {{"grasp_depth", p.grasp_depth},
              {"opening_margin", p.opening_margin},
              {"reject_wide", p.reject_wide},
              {"round_top_depth", p.round_top_depth},
              {"pad_side_clearance", p.pad_side_clearance}}}};
  if (p.shake) j["shake"] = shakeJson(*p.shake);
  return j;
}

/// Draws every candidate thinly and the executed one boldly (green: success, red: failure).
cv::Mat thumbnail(const Attempt& a, int width) {
  if (a.rgb.empty()) return {};
  cv::Mat bgr;
  cv::cvtColor(a.rgb, bgr, cv::COLOR_RGB2BGR);
  auto draw = [&](const GraspRect& g, const cv::Scalar& colour, int thick) {
    const auto c = g.corners();
    std::vector<cv::Point> pts;
    for (const auto& p : c) pts.emplace_back(int(std::lround(p[0] * 8)), int(std::lround(p[1] * 8)));
    cv::line(bgr, pts[0], pts[1], colour, thick + 1, cv::LINE_AA, 3);  // jaws thicker
    cv::line(bgr, pts[2], pts[3], colour, thick + 1, cv::LINE_AA, 3);
    cv::line(bgr, pts[1], pts[2], colour, thick, cv::LINE_AA, 3);
    cv::line(bgr, pts[3], pts[0], colour, thick, cv::LINE_AA, 3);
  };
  for (size_t i = 0; i < a.candidates.size(); ++i)
    if (!a.chosen || int(i) != *a.chosen) draw(a.candidates[i], cv::Scalar(0, 215, 255), 1);
  if (a.chosen) draw(a.candidates[size_t(*a.chosen)], a.success ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 0, 230), 2);
  if (width > 0 && width < bgr.cols) {
    cv::Mat small;
    cv::resize(bgr, small, cv::Size(width, int(std::lround(bgr.rows * double(width) / bgr.cols))), 0, 0,
               cv::INTER_AREA);
    return small;
  }
  return bgr;
}

std::string thumbName(int trial) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "thumbs/%04d.jpg", trial);
  return buf;
}

}  // namespace

void registerAvailableDetectors() {
  registerBuiltinDetectors();
#ifdef GRASPBENCH_TRIALS_TORCH
  registerTorchDetectors();
#endif
}

std::string recordLine(const TrialResult& r, const Provenance& p) {
  json j;
  j["trial"] = r.trial;
  j["seed"] = r.run_seed;
  j["seeds"] = {{"placement", r.placement_seed},
                {"noise", r.noise_seed},
                {"detector", r.detector_seed},
                {"policy", r.policy_seed}};
  j["objects_placed"] = r.placed;
  const Attempt& first = r.attempts.front();
  if (!p.clutter) {
    json a = attemptJson(first, r, p.shake.has_value());
    // The target object, or the (only) placed object when no grasp reached one.
    if (a["object"].get<std::string>().empty() && !r.placed.empty()) {
      a["object"] = r.placed.front();
      if (!r.placed_tags.empty()) a["object_tags"] = r.placed_tags.front();
    }
    for (auto& [k, v] : a.items()) j[k] = v;
  } else {
    int successes = 0;
    sim::FailureReason last_reason = sim::FailureReason::None;
    std::string last_detail;
    json attempts = json::array();
    for (const Attempt& a : r.attempts) {
      attempts.push_back(attemptJson(a, r, p.shake.has_value()));
      successes += a.success;
      if (!a.success) last_reason = a.reason, last_detail = a.detail;
    }
    const bool all = r.cleared == r.objects_placed && r.objects_placed > 0;
    j["object"] = r.placed.empty() ? "" : r.placed.front();
    j["outcome"] = all ? "success" : "failure";  // a round succeeds when the table is cleared
    j["reason"] = sim::toString(all ? sim::FailureReason::None : last_reason);
    j["detail"] = last_detail;
    j["attempts"] = attempts;
    j["grasp_successes"] = successes;
    j["cleared"] = r.cleared;
    j["percent_cleared"] = r.objects_placed ? 100.0 * r.cleared / r.objects_placed : 0.0;
  }
  j["wall_seconds"] = r.wall_seconds;
  j["provenance"] = provenanceJson(p);
  return j.dump();
}

std::vector<std::string> readRecordLines(const std::string& path, std::uintmax_t* valid_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<std::string> lines;
  size_t pos = 0, valid = 0;
  int line_no = 0;
  while (pos < text.size()) {
    ++line_no;
    const size_t nl = text.find('\n', pos);
    const bool last = nl == std::string::npos || nl + 1 >= text.size();
    const std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    const size_t next = nl == std::string::npos ? text.size() : nl + 1;
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      pos = next;
      if (nl != std::string::npos) valid = next;
      continue;
    }
    json j = json::parse(line, nullptr, /*allow_exceptions=*/false);
    const bool ok = !j.is_discarded() && j.is_object() && j.contains("trial") && j["trial"].is_number_integer();
    if (!ok) {
      if (last) break;  // killed mid-write: drop it, it is redone
      throw std::invalid_argument(path + ": line " + std::to_string(line_no) +
                                  ": not a trial record (invalid JSON or no integer 'trial')");
    }
    if (nl == std::string::npos) break;  // complete JSON without its newline: also a cut-off write, redo it
    lines.push_back(line);
    valid = next;
    pos = next;
  }
  if (valid_bytes) *valid_bytes = valid;
  return lines;
}

std::vector<int> shardTrials(int trials, int index, int count) {
  if (trials <= 0) throw std::invalid_argument("--trials: expected > 0, got " + std::to_string(trials));
  if (count < 1 || index < 0 || index >= count)
    throw std::invalid_argument("--shard: expected i/n with 0 <= i < n, got " + std::to_string(index) + "/" +
                                std::to_string(count));
  if (count > trials)
    throw std::invalid_argument("--shard: " + std::to_string(index) + "/" + std::to_string(count) +
                                ": more shards than the " + std::to_string(trials) +
                                " trials (--trials); some shards would be empty");
  std::vector<int> out;
  for (int t = index; t < trials; t += count) out.push_back(t);
  return out;
}

namespace {

/// The run's arguments checked in the order the CLI reports them; returns the trial indices of this shard.
std::vector<int> checkedShard(const RunOptions& o) {
  if (o.trials <= 0) throw std::invalid_argument("--trials: expected > 0, got " + std::to_string(o.trials));
  std::vector<int> shard = shardTrials(o.trials, o.shard_index, o.shard_count);
  if (o.jobs <= 0) throw std::invalid_argument("--jobs: expected > 0, got " + std::to_string(o.jobs));
  if (o.out_dir.empty()) throw std::invalid_argument("--out: expected a folder, got an empty path");
  registerAvailableDetectors();
  if (!DetectorRegistry::instance().contains(o.detector)) {
    std::string known;
    for (const auto& [name, desc] : DetectorRegistry::instance().list()) known += (known.empty() ? "" : ", ") + name;
    throw std::invalid_argument("--detector: unknown detector '" + o.detector + "' (known: " + known + ")");
  }
  return shard;
}

/// What every record of the run carries: the scene, the detector and model, the commit and the settings that
/// decide its results.
Provenance runProvenance(const sim::Scene& scene, const RunOptions& o) {
  Provenance prov;
  prov.scene_path = scene.path;
  prov.scene_name = scene.name;
  prov.scene_hash = scene.contentHash();
  prov.detector = o.detector;
  prov.model_path = o.model_path;
  prov.model_hash = o.model_path.empty() ? "" : fileFnv1a64(o.model_path);
  prov.git_commit = buildGitDescription();
  prov.policy = o.trial.policy.toString();
  prov.clutter = o.clutter.value_or(scene.object_count_max > 1);
  prov.seed = o.seed;
  prov.grasp_depth = o.trial.pose.grasp_depth;
  prov.opening_margin = o.trial.pose.opening_margin;
  prov.reject_wide = o.trial.pose.reject_wider_than_stroke;
  prov.round_top_depth = o.trial.pose.round_top_depth;
  prov.pad_side_clearance = o.trial.pose.pad_side_clearance;
  if (o.trial.execution.shake.enabled) prov.shake = o.trial.execution.shake;
  return prov;
}

/// A detector for one of `jobs` workers, sharing the cores between them, with the scene's jaws.
std::unique_ptr<Detector> makeRunDetector(const sim::Scene& scene, const RunOptions& o, int cores, int jobs) {
  DetectorConfig cfg;
  cfg.model_path = o.model_path;
  cfg.threads = std::max(1, cores / jobs);
  cfg.seed = o.seed;
  cfg.params = o.detector_params;
  cfg.jaws = jawGeometry(scene.gripper);
  return DetectorRegistry::instance().create(o.detector, cfg);
}

/// Throws unless line `line_no` of an earlier run's trials.jsonl belongs to this run: the same identity
/// (provenance keys, seed), known reason codes, and a trial of this run and shard. Returns its trial index.
int resumedTrial(const std::string& line, int line_no, const fs::path& records, const json& want_prov,
                 const RunOptions& o) {
  const std::string where = records.string() + ": line " + std::to_string(line_no) + ": ";
  const json j = json::parse(line);
  const json p = j.value("provenance", json::object());
  for (const char* key : kRunIdentityKeys) {  // a key missing on either side is null
    const json want = want_prov.value(key, json());
    if (p.value(key, json()) != want)
      throw std::invalid_argument(where + "provenance." + key + ": expected " + want.dump() + " for this run, got " +
                                  p.value(key, json()).dump());
  }
  if (j.value("seed", json()) != json(o.seed))
    throw std::invalid_argument(where + "seed: expected " + std::to_string(o.seed) + " for this run, got " +
                                j.value("seed", json()).dump());
  // Reason codes become sim::FailureReason again when the summary counts them: refuse unknown ones here.
  const json attempts = j.contains("attempts") ? j["attempts"] : json::array({j});
  for (const json& attempt : attempts) {
    const json code = attempt.is_object() ? attempt.value("reason", json()) : json();
    if (!code.is_string() || !sim::parseFailureReason(code.get<std::string>()))
      throw std::invalid_argument(where + "reason: expected a reason code (docs/trials.md), got " + code.dump());
  }
  const int t = j["trial"].get<int>();
  if (t < 0 || t >= o.trials)
    throw std::invalid_argument(where + "trial: expected 0.." + std::to_string(o.trials - 1) + " (--trials " +
                                std::to_string(o.trials) + "), got " + std::to_string(t));
  if (t % o.shard_count != o.shard_index)
    throw std::invalid_argument(where + "trial " + std::to_string(t) + " is not in --shard " +
                                std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count) + " (trial mod " +
                                std::to_string(o.shard_count) + " == " + std::to_string(o.shard_index) +
                                "); that folder holds another shard");
  return t;
}

/// The trials an earlier, interrupted run of the same identity finished in `records` (empty when there is no
/// such file); a cut-off last line is dropped from the file. Throws when the file exists without --resume.
std::set<int> finishedTrials(const fs::path& records, const Provenance& prov, const RunOptions& o) {
  std::set<int> done;
  if (!fs::exists(records)) return done;
  if (!o.resume)
    throw std::invalid_argument(
        records.string() +
        ": exists; pass --resume to continue that run, --overwrite to replace it, or choose another --out");
  std::uintmax_t valid = 0;
  const auto lines = readRecordLines(records.string(), &valid);
  const json want_prov = provenanceJson(prov);
  int line_no = 0;
  for (const std::string& line : lines) done.insert(resumedTrial(line, ++line_no, records, want_prov, o));
  fs::resize_file(records, valid);  // drops a cut-off last line
  return done;
}

}  // namespace

RunResult runTrials(const sim::Scene& scene, const RunOptions& o) {
  const auto t_start = Clock::now();
  const std::vector<int> shard = checkedShard(o);
  const Provenance prov = runProvenance(scene, o);
  TrialOptions topt = o.trial;
  topt.clutter = prov.clutter;
  if (o.resume && o.overwrite) throw std::invalid_argument("--resume and --overwrite exclude each other");

  // One detector per worker; the first is made before anything is written, so that a bad model or
  // parameter fails without leaving an empty run folder behind (which a rerun would then refuse).
  const int cores = usableCores();
  const int shard_size = static_cast<int>(shard.size());
  std::vector<std::unique_ptr<Detector>> detectors;
  detectors.push_back(makeRunDetector(scene, o, cores, std::max(1, std::min(o.jobs, shard_size))));

  fs::create_directories(o.out_dir);
  const fs::path dir(o.out_dir);
  const fs::path records = dir / "trials.jsonl";
  if (o.overwrite) {
    fs::remove(records);
    fs::remove_all(dir / "thumbs");
  }
  if (o.thumbnails) fs::create_directories(dir / "thumbs");

  const std::set<int> done = finishedTrials(records, prov, o);
  std::vector<int> todo;
  for (int i : shard)
    if (!done.count(i)) todo.push_back(i);

  std::ofstream out(records, std::ios::app | std::ios::binary);
  if (!out) throw std::runtime_error(records.string() + ": cannot open for appending");

  const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(todo.size())));
  if (jobs != std::max(1, std::min(o.jobs, shard_size)))
    detectors.front() = makeRunDetector(scene, o, cores, jobs);  // a resume left fewer trials
  while (static_cast<int>(detectors.size()) < jobs) detectors.push_back(makeRunDetector(scene, o, cores, jobs));
  const bool ground_truth = detectors.empty() ? false : detectors.front()->usesGroundTruth();

  std::mutex write_mutex;
  cli::ProgressBar progress(o.progress, o.progress_tty, "trials", shard_size, static_cast<int>(done.size()));
  int run_successes = 0, run_done = 0;
  // Records are appended as trials finish, in any order: the summary sorts them by trial.
  forEachOnWorkers(
      jobs, todo.size(),
      [&](int) { return std::make_unique<sim::WorldRenderer>(scene); },  // an OSMesa context per thread
      [&](std::unique_ptr<sim::WorldRenderer>& renderer, int w, std::size_t k) {
        const TrialResult r = runTrial(scene, *detectors[size_t(w)], *renderer, o.seed, todo[k], topt);
        if (o.thumbnails) {
          const cv::Mat thumb = thumbnail(r.attempts.front(), o.thumbnail_width);
          if (!thumb.empty() &&
              !cv::imwrite((dir / thumbName(r.trial)).string(), thumb, {cv::IMWRITE_JPEG_QUALITY, 85}))
            throw std::runtime_error((dir / thumbName(r.trial)).string() + ": cannot write the thumbnail");
        }
        const std::string line = recordLine(r, prov);
        std::lock_guard<std::mutex> lock(write_mutex);
        out << line << '\n' << std::flush;
        if (!out) throw std::runtime_error(records.string() + ": write failed");
        run_successes += prov.clutter ? r.cleared == r.objects_placed : r.success();
        progress.update("success " + std::to_string(run_successes) + "/" + std::to_string(++run_done));
      });
  out.close();

  // Everything in trials.jsonl (earlier runs included) makes the summary and the report.
  const double wall = std::chrono::duration<double>(Clock::now() - t_start).count();
  const json extra = {{"shard", {{"index", o.shard_index}, {"count", o.shard_count}, {"run_trials", o.trials}}}};
  RunResult res =
      writeSummaryAndReport(dir, readRecordLines(records.string()), prov, ground_truth, wall, o.thumbnails, extra);
  res.ran = static_cast<int>(todo.size());
  return res;
}

}  // namespace graspbench::trials
