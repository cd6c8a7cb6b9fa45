#include "graspbench/detector/grasp_rect_json.hpp"

#include <stdexcept>

namespace graspbench {

nlohmann::json graspRectToJson(const GraspRect& r) {
  nlohmann::json j = {{"x", r.x},           {"y", r.y},         {"width", r.width},
                      {"height", r.height}, {"angle", r.angle}, {"confidence", r.confidence}};
  if (!r.branch.empty()) j["branch"] = r.branch;
  return j;
}

GraspRect graspRectFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + ": expected an object, got " + j.dump());
  const auto number = [&](const char* key, bool required, double fallback) {
    if (!j.contains(key)) {
      if (required) throw std::invalid_argument(where + "." + key + ": missing");
      return fallback;
    }
    if (!j[key].is_number())
      throw std::invalid_argument(where + "." + key + ": expected a number, got " + j[key].dump());
    return j[key].get<double>();
  };
  GraspRect r;
  r.x = number("x", true, 0);
  r.y = number("y", true, 0);
  r.width = number("width", true, 0);
  r.height = number("height", true, 0);
  r.angle = number("angle", true, 0);
  r.confidence = number("confidence", false, 0);
  if (j.contains("branch")) {
    if (!j["branch"].is_string())
      throw std::invalid_argument(where + ".branch: expected a string, got " + j["branch"].dump());
    r.branch = j["branch"].get<std::string>();
  }
  return r;
}

}  // namespace graspbench
