// `graspbench eval`: rectangle-metric accuracy of a DSGD model per branch (the paper's Table II) or of
// any detector's predictions file; docs/training.md.
#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "command_helpers.hpp"
#include "graspbench/detector/dsgd.hpp"
#include "graspbench/detector/predictions.hpp"
#include "graspbench/common/fnv1a.hpp"
#include "graspbench/detector/grasp_rect_json.hpp"
#include "graspbench/trials/runner.hpp"

#ifdef GRASPBENCH_HAVE_TORCH
#include "graspbench/detector/dsgd_training.hpp"
#endif

namespace graspbench::cli {
namespace {

struct EvalArgs {
  std::string model, predictions, data, split = "test", out, per_image, metric = "exact";
  int threads = 0;
  std::optional<double> rgn_threshold, pgn_threshold;  // unset: the model's
  std::vector<std::string> params;                     // --param key=value: DsgdOptions (dsgdOptionsFromParams)
};

void writeJson(const std::string& out, const nlohmann::json& j) {
  if (out.empty()) return;
  std::ofstream f(out);
  if (!f) throw UsageError(out + ": --out: cannot open for writing");
  f << j.dump(2) << "\n";
  if (!f) throw UsageError(out + ": --out: write failed");
}

#ifdef GRASPBENCH_HAVE_TORCH
nlohmann::json rectJson(const std::optional<GraspRect>& g) { return g ? graspRectToJson(*g) : nullptr; }

nlohmann::json candidatesJson(const std::vector<DsgdImageOutcome::Candidate>& list) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : list) {
    nlohmann::json g = graspRectToJson(c.grasp);
    g["correct"] = c.correct;
    out.push_back(std::move(g));
  }
  return out;
}

nlohmann::json checkedJson(const std::optional<bool>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

/// DSGD against the best branch alone with the placement check, image by image (the switching's own gain).
struct SwitchingGain {
  std::string branch;
  double branch_accuracy = 0;
  int gained = 0, lost = 0;
  double p = 1;
  SwitchingHeadroom headroom;     // of `branch`: the most any switching could gain here
  DsgdThresholdChoice in_sample;  // the paper's switching at its most significant pair on these very images
};

SwitchingGain switchingGain(const DsgdAccuracy& r) {
  SwitchingGain s;
  const std::pair<const char*, double> branches[] = {
      {"rgn", r.rgn_checked}, {"pgn", r.pgn_checked}, {"ggn", r.ggn_checked}};
  s.branch = "rgn", s.branch_accuracy = r.rgn_checked;  // ties prefer the RGN, then the PGN
  for (const auto& [name, acc] : branches)
    if (acc > s.branch_accuracy + 1e-12) s.branch = name, s.branch_accuracy = acc;
  for (const auto& o : r.per_image) {
    const bool b = branchCorrectAsExecuted(o, s.branch);
    s.gained += o.dsgd_correct && !b;
    s.lost += b && !o.dsgd_correct;
  }
  s.p = oneSidedSignTestP(s.gained, s.lost);
  s.headroom = switchingHeadroom(r.per_image, s.branch);
  s.in_sample = mostSignificantSwitching(r.per_image);
  return s;
}

/// One JSON line per image: each branch's top grasp, whether it is correct, and the selection; then every
/// candidate of each branch with its verdict.
void writePerImage(const std::string& path, const std::vector<DsgdImageOutcome>& outcomes) {
  std::ofstream f(path);
  if (!f) throw UsageError(path + ": --per-image: cannot open for writing");
  for (const auto& o : outcomes) {
    const nlohmann::json line = {
        {"id", o.id},
        {"positives", o.positives},
        {"selected", o.selected_branch},
        {"selected_rank", o.selected_rank},
        {"correct", {{"ggn", o.ggn_correct}, {"pgn", o.pgn_correct}, {"rgn", o.rgn_correct}, {"dsgd", o.dsgd_correct}}},
        {"correct_checked",
         {{"ggn", checkedJson(o.ggn_checked_correct)},
          {"pgn", checkedJson(o.pgn_checked_correct)},
          {"rgn", checkedJson(o.rgn_checked_correct)}}},
        {"ggn", rectJson(o.ggn)},
        {"pgn", rectJson(o.pgn)},
        {"rgn", rectJson(o.rgn)},
        {"candidates",
         {{"ggn", candidatesJson(o.ggn_candidates)},
          {"pgn", candidatesJson(o.pgn_candidates)},
          {"rgn", candidatesJson(o.rgn_candidates)}}}};
    f << line.dump() << "\n";
  }
  if (!f) throw UsageError(path + ": --per-image: write failed");
}
#endif

/// --predictions: the file's accuracy on the split; prints it and fills `j`.
void evaluatePredictionsFile(const EvalArgs& a, const Dataset& d, const MetricOptions& metric, nlohmann::json& j) {
  if (!std::filesystem::is_regular_file(a.predictions))
    throw UsageError(a.predictions + ": --predictions: no such file");
  Predictions p;
  try {
    p = readPredictions(a.predictions);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  const EvaluationResult r = evaluate(d, p, metric);
  j["predictions"] = a.predictions;
  j["accuracy"] = {{"predictions", r.accuracy}};
  j["correct"] = r.correct;
  j["missing"] = r.missing;
  j["unknown"] = r.unknown;
  std::printf("%-12s %8s %8s %8s\n", "predictions", "images", "missing", "accuracy");
  std::printf("%-12s %8zu %8zu %7.1f%%\n", "", r.images, r.missing, 100 * r.accuracy);
}

#ifdef GRASPBENCH_HAVE_TORCH
DsgdModel loadModel(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw UsageError(path + ": --model: no such file");
  try {
    return DsgdModel::load(path);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

/// DsgdOptions from --threads and --param, then --rgn-threshold and --pgn-threshold over them.
DsgdOptions dsgdOptionsFromFlags(const EvalArgs& a) {
  DetectorConfig dc;
  dc.threads = a.threads;
  dc.params = parseParams(a.params);
  DsgdOptions o;
  try {
    o = dsgdOptionsFromParams(dc);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--param: ") + e.what());
  }
  if (a.rgn_threshold) o.rgn_threshold = a.rgn_threshold;
  if (a.pgn_threshold) o.pgn_threshold = a.pgn_threshold;
  if (o.rgn_threshold && !(*o.rgn_threshold >= 0 && *o.rgn_threshold <= 1))
    throw UsageError("--rgn-threshold: expected in [0, 1]");
  if (o.pgn_threshold && !(*o.pgn_threshold >= 0 && *o.pgn_threshold <= 1))
    throw UsageError("--pgn-threshold: expected in [0, 1]");
  return o;
}

nlohmann::json switchingJson(const SwitchingGain& gain) {
  return {{"best_branch", gain.branch},
          {"best_branch_checked", gain.branch_accuracy},
          {"gained", gain.gained},
          {"lost", gain.lost},
          {"sign_test_p", gain.p},
          {"best_branch_misses", gain.headroom.misses},
          {"recoverable", gain.headroom.recoverable},
          {"in_sample",
           {{"rgn_threshold", gain.in_sample.rgn_threshold},
            {"pgn_threshold", gain.in_sample.pgn_threshold},
            {"gained", gain.in_sample.switching_gains},
            {"lost", gain.in_sample.switching_losses},
            {"sign_test_p", gain.in_sample.sign_test_p}}}};
}

/// The table of branch accuracies and the lines on selection, placement, switching and headroom.
void printModelAccuracy(const EvalArgs& a, const DsgdAccuracy& r, const SwitchingGain& gain,
                        std::ptrdiff_t placement_moved) {
  std::printf("%s on %s/%s (%zu images, %s metric)\n", a.model.c_str(), a.data.c_str(), a.split.c_str(), r.images,
              a.metric.c_str());
  std::printf("%-8s %9s %14s\n", "branch", "accuracy", "with the check");
  for (const auto& [name, acc, checked] :
       {std::tuple{"GGN", r.ggn, r.ggn_checked}, {"PGN", r.pgn, r.pgn_checked}, {"RGN", r.rgn, r.rgn_checked}})
    std::printf("%-8s %8.1f%% %13.1f%%\n", name, 100 * acc, 100 * checked);
  std::printf("%-8s %8.1f%%\n", "DSGD", 100 * r.dsgd);
  std::printf("selected: ggn %d, pgn %d, rgn %d; %.1f ms per image\n",
              r.selected.count("ggn") ? r.selected.at("ggn") : 0, r.selected.count("pgn") ? r.selected.at("pgn") : 0,
              r.selected.count("rgn") ? r.selected.at("rgn") : 0, r.ms_per_image);
  std::printf("placement check: took a lower-ranked grasp of the selected branch on %td of %zu images\n",
              placement_moved, r.images);
  std::printf("switching: DSGD against the %s alone with the check: %d images gained, %d lost (sign test p = %.2g)\n",
              gain.branch.c_str(), gain.gained, gain.lost, gain.p);
  std::printf(
      "headroom: another branch alone with the check is right on %d of the %d images the %s misses "
      "(the most any switching could gain)\n",
      gain.headroom.recoverable, gain.headroom.misses, gain.branch.c_str());
  std::printf(
      "in sample: the paper's switching at its most significant thresholds on these very images (rgn %.2f, pgn %.2f; "
      "an upper bound, not a calibration) gains %d and loses %d (sign test p = %.2g)\n",
      gain.in_sample.rgn_threshold, gain.in_sample.pgn_threshold, gain.in_sample.switching_gains,
      gain.in_sample.switching_losses, gain.in_sample.sign_test_p);
}

/// --model: each branch's accuracy and DSGD's on the split; prints them, fills `j` and writes --per-image.
void evaluateModel(const EvalArgs& a, const Dataset& d, const MetricOptions& metric, nlohmann::json& j) {
  if (a.threads < 0) throw UsageError("--threads: expected >= 0, got " + std::to_string(a.threads));
  DsgdModel model = loadModel(a.model);
  const DsgdOptions o = dsgdOptionsFromFlags(a);
  const CameraIntrinsics intr = loadDatasetCamera(a.data);
  const std::string config = model.config().name;
  const auto [rgn_threshold, pgn_threshold] = dsgdSelectionThresholds(model.config(), o);
  const int input = model.config().input_size;
  DsgdAccuracy r;
  try {
    r = evaluateDsgd(std::move(model), d, intr, o, metric);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  j["model"] = a.model;
  j["model_fnv1a64"] = fileFnv1a64(a.model);
  j["config"] = config;
  j["input_size"] = input;
  j["threads"] = a.threads;
  j["rgn_threshold"] = rgn_threshold;
  j["pgn_threshold"] = pgn_threshold;
  j["accuracy"] = {{"ggn", r.ggn}, {"pgn", r.pgn}, {"rgn", r.rgn}, {"dsgd", r.dsgd}};
  j["accuracy_checked"] = {{"ggn", r.ggn_checked}, {"pgn", r.pgn_checked}, {"rgn", r.rgn_checked}};
  const SwitchingGain gain = switchingGain(r);
  j["switching"] = switchingJson(gain);
  j["selected"] = r.selected;
  const auto placement_moved = std::count_if(r.per_image.begin(), r.per_image.end(),
                                             [](const DsgdImageOutcome& o) { return o.selected_rank > 0; });
  j["placement_moved"] = placement_moved;
  j["placement_candidates"] = o.placement_candidates;
  j["ms_per_image"] = r.ms_per_image;
  printModelAccuracy(a, r, gain, placement_moved);
  writeJson(a.out, j);
  if (!a.per_image.empty()) writePerImage(a.per_image, r.per_image);
}
#endif

void runEval(const EvalArgs& a) {
  const MetricOptions metric = parseMetric(a.metric);
  if (a.model.empty() == a.predictions.empty())
    throw UsageError("eval: give exactly one of --model FILE and --predictions FILE");
  if (!a.predictions.empty() && !a.params.empty())
    throw UsageError("--param: DSGD options apply to --model only, not to --predictions");
  const Dataset d = loadSplit(a.data, a.split);
  if (d.samples.empty()) throw UsageError(a.data + ": split '" + a.split + "': no samples");
  nlohmann::json j = {{"data", a.data}, {"split", a.split}, {"images", d.size()}, {"metric", a.metric}};

  if (!a.predictions.empty()) {
    evaluatePredictionsFile(a, d, metric, j);
    writeJson(a.out, j);
    return;
  }
#ifdef GRASPBENCH_HAVE_TORCH
  evaluateModel(a, d, metric, j);
#else
  throw UsageError("eval --model: this build has no libtorch (DSGD); --predictions works");
#endif
}

}  // namespace

void addEvalCommand(CLI::App& app) {
  auto a = std::make_shared<EvalArgs>();
  auto* e =
      app.add_subcommand("eval", "Rectangle-metric accuracy of a DSGD model per branch, or of a predictions file");
  auto* m = e->add_option("--model", a->model, "DSGD model file");
  auto* p = e->add_option("--predictions", a->predictions, "Predictions file (JSON lines, docs/training.md)");
  m->excludes(p);
  e->add_option("--data", a->data, "Dataset root")->required();
  e->add_option("--split", a->split, "Split in splits.json ('all' = every image)")->capture_default_str();
  e->add_option("--out", a->out, "JSON file to write");
  e->add_option("--per-image", a->per_image,
                "JSON lines file: each image's top grasp per branch and whether it is correct (--model only)");
  e->add_option("--threads", a->threads, "Intra-op threads (0 = all cores)")->capture_default_str();
  e->add_option("--metric", a->metric, "IoU: exact or rasterised")->capture_default_str();
  e->add_option("--rgn-threshold", a->rgn_threshold, "DSGD selection: RGN confidence threshold (default: the model's)");
  e->add_option("--pgn-threshold", a->pgn_threshold, "DSGD selection: PGN confidence threshold (default: the model's)");
  e->add_option("--param", a->params,
                "DSGD option key=value, as the trials' --param for the dsgd detector (repeatable; --model only)");
  e->callback([a] { runEval(*a); });
}

}  // namespace graspbench::cli
