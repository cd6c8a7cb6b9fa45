#include "graspbench/detector/predictions.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "graspbench/detector/grasp_rect_json.hpp"

namespace graspbench {

void writePredictions(const std::filesystem::path& file, const Predictions& predictions) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error(file.string() + ": cannot open for writing");
  for (const auto& [id, grasps] : predictions) {
    nlohmann::json line{{"id", id}, {"grasps", nlohmann::json::array()}};
    for (const auto& g : grasps) line["grasps"].push_back(graspRectToJson(g));
    out << line.dump() << '\n';
  }
  if (!out) throw std::runtime_error(file.string() + ": write failed");
}

PredictionLine parsePredictionLine(const std::string& line) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("invalid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("id") || !j["id"].is_string()) throw std::invalid_argument("id: expected a string");
  if (!j.contains("grasps") || !j["grasps"].is_array()) throw std::invalid_argument("grasps: expected an array");
  PredictionLine out;
  out.id = j["id"].get<std::string>();
  for (std::size_t i = 0; i < j["grasps"].size(); ++i)
    out.grasps.push_back(graspRectFromJson(j["grasps"][i], "grasps[" + std::to_string(i) + "]"));
  return out;
}

Predictions readPredictions(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  Predictions out;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = file.string() + ":" + std::to_string(line_no) + ": ";
    PredictionLine parsed;
    try {
      parsed = parsePredictionLine(line);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(where + e.what());
    }
    if (!out.emplace(parsed.id, std::move(parsed.grasps)).second)
      throw std::runtime_error(where + "id: '" + parsed.id + "' repeated");
  }
  return out;
}

EvaluationResult evaluate(const Dataset& dataset, const Predictions& predictions, const MetricOptions& options) {
  EvaluationResult r;
  for (const auto& s : dataset.samples) {
    ImageEvaluation e;
    e.id = s.id;
    auto it = predictions.find(s.id);
    if (it != predictions.end() && !it->second.empty()) {
      e.predicted = true;
      const auto& preds = it->second;
      const auto top = std::max_element(preds.begin(), preds.end(), [](const GraspRect& a, const GraspRect& b) {
        return a.confidence < b.confidence;
      });
      e.correct = graspCorrect(*top, s.positives, options);
      e.best_iou = bestIou(*top, s.positives, options);
    } else {
      ++r.missing;
    }
    r.correct += e.correct;
    r.per_image.push_back(e);
  }
  r.images = dataset.samples.size();
  for (const auto& [id, grasps] : predictions) r.unknown += dataset.find(id) == nullptr;
  r.accuracy = r.images ? static_cast<double>(r.correct) / r.images : 0.0;
  return r;
}

}  // namespace graspbench
