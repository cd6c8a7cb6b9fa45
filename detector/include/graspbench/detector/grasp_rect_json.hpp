#pragma once
/// \file grasp_rect_json.hpp
/// The one JSON form of a GraspRect, used by every file graspbench writes (predictions, `detect`'s grasps.json,
/// trial records, datagen's grasps.jsonl, `eval --per-image`):
///   {"x": 312.5, "y": 240.0, "width": 38.0, "height": 15.2, "angle": 0.52, "confidence": 0.93, "branch": "pgn"}
/// Pixels; angle in radians from +x towards +y (image axes); "branch" only when the rectangle has one.

#include <string>

#include <nlohmann/json.hpp>

#include "graspbench/detector/grasp_rect.hpp"

namespace graspbench {

/// The rectangle as a JSON object with the keys above.
nlohmann::json graspRectToJson(const GraspRect& rect);

/// Reads graspRectToJson's form: x, y, width, height and angle are required numbers, confidence an optional
/// number (default 0), branch an optional string. Throws std::invalid_argument starting with `where` (e.g.
/// "preds.jsonl:3: grasps[1]") and naming the key and the bad value.
GraspRect graspRectFromJson(const nlohmann::json& json, const std::string& where);

}  // namespace graspbench
