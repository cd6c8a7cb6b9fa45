#pragma once
// Predictions from any detector (ours or an outside program) in a JSON-lines file, and their scoring
// against a dataset with the rectangle metric.
//
// One line per image: {"id": "pcd0100", "grasps": [{"x": 312.5, "y": 240.0, "width": 38.0, "height": 15.2,
// "angle": 0.52, "confidence": 0.93}, ...]} — pixels, angle in radians (from +x towards +y, image axes),
// grasps ranked best first (confidence is optional, default 0; evaluation uses the most confident one).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "graspbench/detector/dataset.hpp"
#include "graspbench/detector/metric.hpp"

namespace graspbench {

/// Image id -> ranked grasps.
using Predictions = std::map<std::string, std::vector<GraspRect>>;

/// Writes one JSON line per image, in id order.
void writePredictions(const std::filesystem::path& file, const Predictions& predictions);

/// One line of a predictions file: its image id and ranked grasps.
struct PredictionLine {
  std::string id;
  std::vector<GraspRect> grasps;
};

/// Parses one line of the form above (also an external detector's reply, exec_detector.hpp). Throws
/// std::invalid_argument naming the key and what was expected ("invalid JSON: ...", "id: expected a string",
/// "grasps: expected an array", "grasps[1].width: missing"); the caller prefixes where the line came from.
PredictionLine parsePredictionLine(const std::string& line);

/// Reads a predictions file; throws std::runtime_error naming the file, line and key on malformed input
/// (invalid JSON, a missing or non-numeric field, a repeated id).
Predictions readPredictions(const std::filesystem::path& file);

struct ImageEvaluation {
  std::string id;
  bool predicted = false;          ///< The predictions held at least one grasp for this image.
  bool correct = false;            ///< Its top grasp matches a positive rectangle.
  std::optional<double> best_iou;  ///< Best IoU of the top grasp among positives within the angle threshold.
};

struct EvaluationResult {
  double accuracy = 0.0;   ///< correct / images, in [0, 1]; 0 for an empty dataset.
  std::size_t images = 0;  ///< Samples of the dataset scored.
  std::size_t correct = 0;
  std::size_t missing = 0;                 ///< Samples without predictions (counted as wrong).
  std::size_t unknown = 0;                 ///< Prediction ids that are not in the dataset (ignored).
  std::vector<ImageEvaluation> per_image;  ///< In dataset order.
};

/// Scores every sample of `dataset` (use Dataset::subset() for one split) against its positives.
EvaluationResult evaluate(const Dataset& dataset, const Predictions& predictions, const MetricOptions& options = {});

}  // namespace graspbench
