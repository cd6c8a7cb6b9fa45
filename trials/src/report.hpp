#pragma once
// summary.json and report.html from the trial records (internal to the runner).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspbench/trials/runner.hpp"

namespace graspbench::trials {

/// The shake's settings as records and summaries write them (provenance.shake, summary.shake).
nlohmann::json shakeJson(const sim::ShakeOptions& shake);
/// The inverse, from a record's provenance: unset when it has no `shake` object (a run without a shake).
/// Throws std::invalid_argument naming the key when one is there but is not a number of the right kind.
std::optional<sim::ShakeOptions> shakeFromProvenance(const nlohmann::json& provenance);

/// summary.json from the records (sorted by trial, distinct): counts, rate, Wilson interval, reasons,
/// per-object figures, stage time shares and the physics real-time factor; with a shake (provenance.shake)
/// also `shake`, `shake_survival` and per object `held` and `survived_shake`.
nlohmann::json summarize(const std::vector<nlohmann::json>& records, const Provenance& provenance, bool ground_truth,
                         double wall_seconds);

/// The one place the run's files are made from its record lines, for `trials` and `merge` alike: parses them
/// (the first record of a trial index is kept), sorts them by trial, and writes DIR/summary.json (summarize()
/// plus the keys of `extra`, which may replace its keys) and DIR/report.html. Returns the figures with `ran` = 0.
RunResult writeSummaryAndReport(const std::filesystem::path& dir, const std::vector<std::string>& lines,
                                const Provenance& provenance, bool ground_truth, double wall_seconds, bool thumbnails,
                                const nlohmann::json& extra = nlohmann::json::object());

/// A self-contained HTML page (inline CSS and SVG, thumbnails referenced relative to the page).
std::string reportHtml(const nlohmann::json& summary, const std::vector<nlohmann::json>& records, bool thumbnails);

}  // namespace graspbench::trials
