#pragma once
// summary.json and report.html from the trial records (internal to the runner).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspbench/trials/runner.hpp"

namespace graspbench::trials {

/// summary.json from the records (sorted by trial, distinct): counts, rate, Wilson interval, reasons,
/// per-object figures, stage time shares and the physics real-time factor.
nlohmann::json summarize(const std::vector<nlohmann::json>& records, const Provenance& provenance, bool ground_truth,
                         double wall_seconds);

/// A self-contained HTML page (inline CSS and SVG, thumbnails referenced relative to the page).
std::string reportHtml(const nlohmann::json& summary, const std::vector<nlohmann::json>& records, bool thumbnails);

}  // namespace graspbench::trials
