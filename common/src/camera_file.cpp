#include "graspbench/common/camera_file.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace graspbench {
namespace {

[[noreturn]] void badKey(const std::string& source, const std::string& key, const std::string& expected,
                         const nlohmann::json& got) {
  throw std::invalid_argument(source + ": " + key + ": expected " + expected + ", got " + got.dump());
}

const nlohmann::json* find(const nlohmann::json& j, const std::string& source, const char* key, bool required) {
  if (j.contains(key)) return &j.at(key);
  if (required) throw std::invalid_argument(source + ": " + key + ": missing");
  return nullptr;
}

double finiteNumber(const nlohmann::json& v, const std::string& source, const std::string& key) {
  if (!v.is_number()) badKey(source, key, "a number", v);
  const double x = v.get<double>();
  if (!std::isfinite(x)) badKey(source, key, "a finite number", v);
  return x;
}

void positive(const nlohmann::json& j, const std::string& source, const char* key, bool required, double& out) {
  if (const nlohmann::json* v = find(j, source, key, required)) {
    const double x = finiteNumber(*v, source, key);
    if (!(x > 0)) badKey(source, key, "> 0", *v);
    out = x;
  }
}

void positiveInteger(const nlohmann::json& j, const std::string& source, const char* key, bool required, int& out) {
  if (const nlohmann::json* v = find(j, source, key, required)) {
    // 640.0 is accepted: hand-written dataset files have used it.
    if (!v->is_number() || std::floor(v->get<double>()) != v->get<double>()) badKey(source, key, "an integer", *v);
    const double x = v->get<double>();
    if (!(x > 0 && x <= 1 << 20)) badKey(source, key, "an integer in [1, 1048576]", *v);
    out = static_cast<int>(x);
  }
}

}  // namespace

CameraFile cameraFileFromJson(const nlohmann::json& j, const std::string& source, const CameraFileOptions& options) {
  if (!j.is_object()) badKey(source, "(top level)", "an object", j);
  static const char* const kKnown[] = {
      "width",     "height", "fx", "fy", "cx", "cy", "near_m", "far_m", "world_from_camera", "depth_png_scale_m",
      "convention"};
  for (const auto& [key, value] : j.items()) {
    bool known = false;
    for (const char* k : kKnown) known = known || key == k;
    if (!known) {
      std::string list;
      for (const char* k : kKnown) list += std::string(list.empty() ? "" : ", ") + k;
      throw std::invalid_argument(source + ": " + key + ": unknown key (known: " + list + ")");
    }
  }
  const bool req = options.require_intrinsics;
  CameraFile c;
  positiveInteger(j, source, "width", req, c.width);
  positiveInteger(j, source, "height", req, c.height);
  positive(j, source, "fx", req, c.fx);
  positive(j, source, "fy", req, c.fy);
  if (const nlohmann::json* v = find(j, source, "cx", req)) c.cx = finiteNumber(*v, source, "cx");
  if (const nlohmann::json* v = find(j, source, "cy", req)) c.cy = finiteNumber(*v, source, "cy");
  if (j.contains("near_m")) {
    c.near_m = 0.0;
    positive(j, source, "near_m", true, *c.near_m);
  }
  if (j.contains("far_m")) {
    c.far_m = finiteNumber(j.at("far_m"), source, "far_m");
    if (c.near_m && !(*c.far_m > *c.near_m))
      badKey(source, "far_m", "> near_m (" + j.at("near_m").dump() + ")", j.at("far_m"));
  }
  if (j.contains("depth_png_scale_m")) {
    const double scale = finiteNumber(j.at("depth_png_scale_m"), source, "depth_png_scale_m");
    if (scale != kDepthPngScaleM) badKey(source, "depth_png_scale_m", "0.001", j.at("depth_png_scale_m"));
  }
  if (j.contains("convention") && !j.at("convention").is_string())
    badKey(source, "convention", "a string", j.at("convention"));
  if (j.contains("world_from_camera")) {
    const nlohmann::json& m = j.at("world_from_camera");
    if (!m.is_array() || m.size() != 4) badKey(source, "world_from_camera", "4 rows of 4 numbers", m);
    std::array<std::array<double, 4>, 4> pose{};
    for (int r = 0; r < 4; ++r) {
      const nlohmann::json& row = m.at(r);
      const std::string at = "world_from_camera[" + std::to_string(r) + "]";
      if (!row.is_array() || row.size() != 4) badKey(source, at, "4 numbers", row);
      for (int k = 0; k < 4; ++k) {
        if (!row.at(k).is_number()) badKey(source, at + "[" + std::to_string(k) + "]", "a number", row.at(k));
        pose[r][k] = row.at(k).get<double>();
      }
    }
    c.world_from_camera = pose;
  }
  return c;
}

nlohmann::json cameraFileToJson(const CameraFile& c) {
  nlohmann::json j = {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}};
  if (c.near_m) j["near_m"] = *c.near_m;
  if (c.far_m) j["far_m"] = *c.far_m;
  if (c.world_from_camera) j["world_from_camera"] = *c.world_from_camera;
  j["depth_png_scale_m"] = kDepthPngScaleM;
  j["convention"] = kCameraConvention;
  return j;
}

CameraFile readCameraFile(const std::filesystem::path& file, const CameraFileOptions& options) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) throw std::invalid_argument(file.string() + ": not valid JSON");
  return cameraFileFromJson(j, file.string(), options);
}

}  // namespace graspbench
