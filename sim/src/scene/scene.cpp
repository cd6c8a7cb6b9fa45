#include "graspbench/sim/scene.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fnmatch.h>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "graspbench/common/fnv1a.hpp"
#include "yaml_reader.hpp"

namespace graspbench::sim {
namespace fs = std::filesystem;
using detail::YamlReader;

namespace {

Eigen::Isometry3d poseFromYaml(YamlReader& r, const YAML::Node& parent, const std::string& path,
                               const std::string& key) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  YAML::Node node = r.map(parent, path, key, false);
  if (!node.IsMap()) return pose;
  const std::string full = YamlReader::join(path, key);
  r.checkKeys(node, full, {"position", "rpy"});
  const Eigen::Vector3d p = r.vector<3>(node, full, "position", Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy = r.vector<3>(node, full, "rpy", Eigen::Vector3d::Zero());
  pose.translation() = p;
  pose.linear() =
      (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return pose;
}

/// Whether a folder pool entry picks up `file`: object YAML and URDF files, never a URDF's tags sidecar.
bool isObjectFileInFolder(const fs::path& file) {
  return !isTagsSidecar(file.string()) && (file.extension() == ".yaml" || isUrdfFile(file.string()));
}

/// Expands one pool entry: a file, a folder (all *.yaml and *.urdf in it) or a glob on the file name. Tags
/// sidecars (*.tags.yaml) belong to their URDF and are never objects, so folders and globs skip them.
std::vector<std::string> expandPoolEntry(const fs::path& base, const std::string& entry) {
  fs::path p = base / entry;
  std::vector<std::string> out;
  if (entry.find_first_of("*?[") == std::string::npos) {
    if (detail::isDirectory(p)) {
      for (const auto& e : fs::directory_iterator(p))
        if (isObjectFileInFolder(e.path())) out.push_back(fs::absolute(e.path()).lexically_normal().string());
    } else if (detail::pathExists(p)) {
      out.push_back(fs::absolute(p).lexically_normal().string());
    }
  } else {
    const fs::path dir = p.parent_path();
    const std::string pattern = p.filename().string();
    if (detail::isDirectory(dir))
      for (const auto& e : fs::directory_iterator(dir))
        if (fnmatch(pattern.c_str(), e.path().filename().c_str(), 0) == 0 && !isTagsSidecar(e.path().string()))
          out.push_back(fs::absolute(e.path()).lexically_normal().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// A list of tag names at `node` (key path `key`); problems go to `r`.
std::vector<std::string> tagList(YamlReader& r, const YAML::Node& node, const std::string& key) {
  std::vector<std::string> tags;
  if (!node.IsSequence()) {
    r.error(key, node, "expected a list of tag names");
    return tags;
  }
  for (size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar() || node[i].Scalar().empty())
      r.error(key + "[" + std::to_string(i) + "]", node[i], "expected a tag name");
    else
      tags.push_back(node[i].as<std::string>());
  }
  return tags;
}

/// One objects.pool entry: a file, folder or glob (a string), or {urdf: file, folder or glob, tags: [...]}, whose
/// URDF objects get those tags on top of their sidecar's.
void addPoolEntry(Scene& s, YamlReader& r, const fs::path& base, const YAML::Node& entry, const std::string& key) {
  if (entry.IsMap()) {
    r.checkKeys(entry, key, {"urdf", "tags"});
    const auto urdf = r.scalar<std::string>(entry, key, "urdf", true, "a URDF file, folder or glob");
    std::vector<std::string> tags;
    if (entry["tags"]) tags = tagList(r, entry["tags"], key + ".tags");
    if (!urdf) return;
    const bool one_file = urdf->find_first_of("*?[") == std::string::npos && !detail::isDirectory(base / *urdf);
    std::vector<std::string> files;
    for (const std::string& f : expandPoolEntry(base, *urdf)) {
      if (isUrdfFile(f))
        files.push_back(f);
      else if (one_file)
        r.error(key + ".urdf", entry["urdf"], "expected a URDF file (.urdf), got " + f);
    }
    if (files.empty() && !(one_file && detail::pathExists(base / *urdf)))
      r.error(key + ".urdf", entry["urdf"], "matches no URDF file: " + (base / *urdf).string());
    for (const std::string& f : files) {
      s.object_files.push_back(f);
      auto& extra = s.pool_tags[f];
      for (const auto& t : tags)
        if (std::find(extra.begin(), extra.end(), t) == extra.end()) extra.push_back(t);
    }
    return;
  }
  if (!entry.IsScalar()) {
    r.error(key, entry, "expected a file path, folder or glob, or {urdf: ..., tags: [...]}");
    return;
  }
  const std::string text = entry.as<std::string>();
  auto files = expandPoolEntry(base, text);
  if (files.empty()) r.error(key, entry, "matches no object file: " + (base / text).string());
  for (const std::string& f : files) {
    if (isTagsSidecar(f))
      r.error(key, entry, f + " is a URDF object's tags sidecar, not an object: name its .urdf file");
    else
      s.object_files.push_back(f);
  }
}

/// The robot's package_paths: folders (relative to the scene file at `base`) searched for the URDF's packages.
void parsePackagePaths(Scene& s, YamlReader& r, const fs::path& base, YAML::Node pp) {
  if (!pp.IsSequence()) {
    r.error("robot.package_paths", pp, "expected a list of folders (relative to the scene file)");
    return;
  }
  for (size_t k = 0; k < pp.size(); ++k) {
    const std::string key = "robot.package_paths[" + std::to_string(k) + "]";
    if (!pp[k].IsScalar()) {
      r.error(key, pp[k], "expected a folder path");
      continue;
    }
    const std::string dir = fs::absolute(base / pp[k].as<std::string>()).lexically_normal().string();
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) r.error(key, pp[k], "folder not found: " + dir);
    s.robot.package_paths.push_back(dir);
  }
}

/// The robot section `n` (paths relative to the scene file at `base`).
void parseRobot(Scene& s, YamlReader& r, const fs::path& base, YAML::Node n) {
  r.checkKeys(n, "robot", {"urdf", "base_pose", "home", "arm_base_link", "tcp_link", "finger_joints", "package_paths"});
  if (auto urdf = r.scalar<std::string>(n, "robot", "urdf", true, "a URDF file path")) {
    s.robot.urdf = fs::absolute(base / *urdf).lexically_normal().string();
    if (!detail::pathExists(s.robot.urdf)) r.error("robot.urdf", n["urdf"], "file not found: " + s.robot.urdf);
  }
  s.robot.base_pose = poseFromYaml(r, n, "robot", "base_pose");
  if (n["home"]) {
    if (auto home = r.numberList(n["home"], "robot.home"))
      s.robot.home = Eigen::Map<const Eigen::VectorXd>(home->data(), static_cast<Eigen::Index>(home->size()));
  }
  s.robot.arm_base_link =
      r.scalar<std::string>(n, "robot", "arm_base_link", false, "a link name").value_or(s.robot.arm_base_link);
  s.robot.tcp_link = r.scalar<std::string>(n, "robot", "tcp_link", false, "a link name").value_or(s.robot.tcp_link);
  if (YAML::Node f = n["finger_joints"]) {
    if (!f.IsSequence() || f.size() != 2 || !f[0].IsScalar() || !f[1].IsScalar())
      r.error("robot.finger_joints", f, "expected a list of two joint names");
    else
      s.robot.finger_joints = {f[0].as<std::string>(), f[1].as<std::string>()};
  }
  if (YAML::Node pp = n["package_paths"]) parsePackagePaths(s, r, base, pp);
}

/// The camera's depth noise: the camera section's `noise` map.
void parseDepthNoise(DepthNoiseOptions& o, YamlReader& r, YAML::Node noise) {
  r.checkKeys(noise, "camera.noise",
              {"enabled", "axial_base", "axial_quadratic", "axial_z0", "lateral_sigma_px", "disparity_step_px",
               "baseline", "discontinuity_relative_jump", "discontinuity_dilation_px", "discontinuity_drop_probability",
               "min_range", "max_range", "projector_shadows", "projector_side"});
  const std::string np = "camera.noise";
  if (auto e = r.scalar<bool>(noise, np, "enabled", false, "true or false")) o.enabled = *e;
  o.axial_base_m = r.number(noise, np, "axial_base", o.axial_base_m, false, 0.0);
  o.axial_quadratic_per_m = r.number(noise, np, "axial_quadratic", o.axial_quadratic_per_m, false, 0.0);
  o.axial_z0_m = r.number(noise, np, "axial_z0", o.axial_z0_m);
  o.lateral_sigma_px = r.number(noise, np, "lateral_sigma_px", o.lateral_sigma_px, false, 0.0);
  if (noise["disparity_step_px"])
    o.disparity_step_px = r.number(noise, np, "disparity_step_px", 0.125, false, 0.0, true);
  o.baseline_m = r.number(noise, np, "baseline", o.baseline_m, false, 0.0, true);
  if (noise["discontinuity_relative_jump"])
    o.discontinuity_relative_jump = r.number(noise, np, "discontinuity_relative_jump", 0.02, false, 0.0, true);
  o.discontinuity_dilation_px =
      r.integer(noise, np, "discontinuity_dilation_px", o.discontinuity_dilation_px, false, 0, 50);
  o.discontinuity_drop_probability =
      r.number(noise, np, "discontinuity_drop_probability", o.discontinuity_drop_probability, false, 0.0, false, 1.0);
  if (auto shadows = r.scalar<bool>(noise, np, "projector_shadows", false, "true or false"))
    o.projector_shadows = *shadows;
  o.projector_side = r.integer(noise, np, "projector_side", o.projector_side, false, -1, 1);
  if (noise["min_range"]) o.min_range_m = r.number(noise, np, "min_range", 0.4, false, 0.0);
  if (noise["max_range"]) o.max_range_m = r.number(noise, np, "max_range", 4.5, false, 0.0, true);
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    r.error(np, noise, e.what());
  }
}

/// The camera section `n`: intrinsics, the pose from position, look_at and up, and the depth noise.
void parseCamera(Scene& s, YamlReader& r, YAML::Node n) {
  r.checkKeys(n, "camera",
              {"width", "height", "fx", "fy", "cx", "cy", "near", "far", "position", "look_at", "up", "noise"});
  PinholeCamera& c = s.camera;
  c.width = r.integer(n, "camera", "width", c.width, false, -1000000, 1000000);
  c.height = r.integer(n, "camera", "height", c.height, false, -1000000, 1000000);
  c.fx = r.number(n, "camera", "fx", c.fx);
  c.fy = r.number(n, "camera", "fy", c.fy);
  c.cx = r.number(n, "camera", "cx", (c.width - 1) * 0.5);
  c.cy = r.number(n, "camera", "cy", (c.height - 1) * 0.5);
  c.near_m = r.number(n, "camera", "near", c.near_m);
  c.far_m = r.number(n, "camera", "far", c.far_m);
  const Eigen::Vector3d eye = r.vector<3>(n, "camera", "position", Eigen::Vector3d(0.55, 0.0, 1.25));
  const Eigen::Vector3d target = r.vector<3>(n, "camera", "look_at", Eigen::Vector3d(0.55, 0.0, 0.4));
  const Eigen::Vector3d up = r.vector<3>(n, "camera", "up", Eigen::Vector3d(-1, 0, 0));
  if ((eye - target).norm() < 1e-6)
    r.error("camera.look_at", n, "must differ from camera.position");
  else if (up.cross(target - eye).norm() < 1e-9)
    r.error("camera.up", n, "must not be parallel to the viewing direction");
  else
    c.world_from_camera = PinholeCamera::lookAt(eye, target, up);
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    std::string what = e.what();
    if (what.rfind("camera: ", 0) == 0) what = what.substr(8);  // the key path already says "camera"
    r.error("camera", n, what);
  }
  if (YAML::Node noise = r.map(n, "camera", "noise", false); noise.IsMap()) parseDepthNoise(s.noise, r, noise);
}

/// The objects section `n`: the pool (files, folders and globs relative to the scene file at `base`), the
/// required tags and the object count.
void parseObjects(Scene& s, YamlReader& r, const fs::path& base, YAML::Node n) {
  r.checkKeys(n, "objects", {"pool", "count", "require_tags"});
  if (YAML::Node tags = n["require_tags"]) s.require_tags = tagList(r, tags, "objects.require_tags");
  YAML::Node pool = n["pool"];
  if (!pool)
    r.error("objects.pool", n, "missing required key (expected a list of object files, folders or globs)");
  else {
    if (!pool.IsSequence()) pool = YAML::Node(std::vector<YAML::Node>{pool});
    for (size_t i = 0; i < pool.size(); ++i)
      addPoolEntry(s, r, base, pool[i], "objects.pool[" + std::to_string(i) + "]");
    std::sort(s.object_files.begin(), s.object_files.end());
    s.object_files.erase(std::unique(s.object_files.begin(), s.object_files.end()), s.object_files.end());
  }
  if (YAML::Node count = n["count"]) {
    if (count.IsSequence()) {
      auto v = r.numberList(count, "objects.count");
      if (v && (v->size() != 2 || (*v)[0] < 1 || (*v)[1] < (*v)[0] || (*v)[1] > 50))
        r.error("objects.count", count, "expected [min, max] with 1 <= min <= max <= 50");
      else if (v) {
        s.object_count_min = static_cast<int>((*v)[0]);
        s.object_count_max = static_cast<int>((*v)[1]);
      }
    } else {
      s.object_count_min = s.object_count_max = r.integer(n, "objects", "count", 1, false, 1, 50);
    }
  }
}

/// The placement section `n`.
void parsePlacement(PlacementSettings& p, YamlReader& r, YAML::Node n) {
  r.checkKeys(n, "placement",
              {"mode", "region", "yaw", "drop_height", "settle_time", "rest_speed", "rest_time", "min_separation",
               "pile_wall_height"});
  if (auto mode = r.scalar<std::string>(n, "placement", "mode", false, "scatter, packed or pile")) {
    if (*mode == "scatter")
      p.mode = PlacementMode::Scatter;
    else if (*mode == "packed")
      p.mode = PlacementMode::Packed;
    else if (*mode == "pile")
      p.mode = PlacementMode::Pile;
    else
      r.error("placement.mode", n["mode"], "expected scatter, packed or pile, got '" + *mode + "'");
  }
  if (YAML::Node region = r.map(n, "placement", "region", false); region.IsMap()) {
    r.checkKeys(region, "placement.region", {"min", "max"});
    p.region_min = r.vector<2>(region, "placement.region", "min", p.region_min, true);
    p.region_max = r.vector<2>(region, "placement.region", "max", p.region_max, true);
    if ((p.region_min.array() > p.region_max.array()).any()) r.error("placement.region", region, "expected min <= max");
  }
  if (n["yaw"]) {
    Eigen::Vector2d yaw = r.vector<2>(n, "placement", "yaw", Eigen::Vector2d(p.yaw_min, p.yaw_max));
    if (yaw[0] > yaw[1]) r.error("placement.yaw", n["yaw"], "expected [min, max] with min <= max (radians)");
    p.yaw_min = yaw[0];
    p.yaw_max = yaw[1];
  }
  p.drop_height = r.number(n, "placement", "drop_height", p.drop_height, false, 0.0, false, 1.0);
  p.settle_time = r.number(n, "placement", "settle_time", p.settle_time, false, 0.0, false, 30.0);
  p.rest_speed = r.number(n, "placement", "rest_speed", p.rest_speed, false, 0.0, false, 1.0);
  p.rest_time = r.number(n, "placement", "rest_time", p.rest_time, false, 0.0, false, 30.0);
  p.min_separation = r.number(n, "placement", "min_separation", p.min_separation, false, 0.0);
  p.pile_wall_height = r.number(n, "placement", "pile_wall_height", p.pile_wall_height, false, 0.0, true, 2.0);
}

/// Parses the scene file itself (no assets loaded), section by section in the file format's order. Problems
/// are collected in `r`.
Scene parseScene(const std::string& path, YamlReader& r, const YAML::Node& root) {
  Scene s;
  s.path = fs::absolute(path).lexically_normal().string();
  const fs::path base = fs::path(s.path).parent_path();
  if (!root.IsMap()) {
    r.error("", root, "expected a mapping with the scene's sections");
    return s;
  }
  r.checkKeys(root, "", {"name", "physics", "robot", "table", "workspace", "camera", "objects", "placement", "seed"});
  s.name = r.scalar<std::string>(root, "", "name", false, "a string").value_or(fs::path(path).stem().string());
  if (auto seed = r.scalar<unsigned long long>(root, "", "seed", false, "a non-negative integer")) s.seed = *seed;

  if (YAML::Node n = r.map(root, "", "physics", false); n.IsMap()) {
    r.checkKeys(n, "physics", {"timestep", "solver_iterations", "gravity"});
    s.physics.timestep = r.number(n, "physics", "timestep", s.physics.timestep, false, 0.0, true, 0.02);
    s.physics.solver_iterations =
        r.integer(n, "physics", "solver_iterations", s.physics.solver_iterations, false, 1, 10000);
    s.physics.gravity = r.vector<3>(n, "physics", "gravity", s.physics.gravity);
  }
  if (YAML::Node n = r.map(root, "", "robot", true); n.IsMap()) parseRobot(s, r, base, n);
  if (YAML::Node n = r.map(root, "", "table", false); n.IsMap()) {
    r.checkKeys(n, "table", {"size", "position", "friction", "color"});
    s.table.size = r.vector<3>(n, "table", "size", s.table.size);
    if (s.table.size.minCoeff() <= 0) r.error("table.size", n["size"], "expected positive extents");
    s.table.position = r.vector<3>(n, "table", "position", s.table.position);
    s.table.friction = r.number(n, "table", "friction", s.table.friction, false, 0.0);
    s.table.color = r.vector<3>(n, "table", "color", s.table.color);
  }
  if (YAML::Node n = r.map(root, "", "workspace", false); n.IsMap()) {
    r.checkKeys(n, "workspace", {"min", "max"});
    s.workspace.min = r.vector<3>(n, "workspace", "min", s.workspace.min, true);
    s.workspace.max = r.vector<3>(n, "workspace", "max", s.workspace.max, true);
    if ((s.workspace.min.array() >= s.workspace.max.array()).any())
      r.error("workspace", n, "expected min < max on every axis");
  }
  if (YAML::Node n = r.map(root, "", "camera", false); n.IsMap()) parseCamera(s, r, n);
  if (YAML::Node n = r.map(root, "", "objects", true); n.IsMap()) parseObjects(s, r, base, n);
  if (YAML::Node n = r.map(root, "", "placement", false); n.IsMap()) parsePlacement(s.placement, r, n);
  return s;
}

/// Object assets are shared between scenes in one process (a test or a datagen run loads several). An asset with
/// tags added by a pool entry is a copy of the file's asset, cached under the file and those tags.
std::shared_ptr<const ObjectAsset> cachedObjectAsset(const std::string& file,
                                                     const std::vector<std::string>& extra_tags) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const ObjectAsset>> cache;
  std::string key = file;
  for (const auto& t : extra_tags) key += "\n" + t;
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  std::shared_ptr<const ObjectAsset> asset;
  if (extra_tags.empty()) {
    asset = std::make_shared<const ObjectAsset>(loadObjectAsset(file));
  } else {
    ObjectAsset tagged = *cachedObjectAsset(file, {});
    for (const auto& t : extra_tags)
      if (!tagged.hasTag(t)) tagged.spec.tags.push_back(t);
    asset = std::make_shared<const ObjectAsset>(std::move(tagged));
  }
  std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(key, asset).first->second;
}

/// Loads the URDF and objects, appending problems to `diagnostics`.
void loadAssets(Scene& s, std::vector<Diagnostic>& diagnostics) {
  try {
    UrdfLoadOptions urdf_options;
    urdf_options.package_paths = s.robot.package_paths;
    s.robot_model = std::make_shared<const RobotModel>(RobotModel::loadUrdf(s.robot.urdf, urdf_options));
    const RobotModel& m = *s.robot_model;
    const size_t before = diagnostics.size();
    for (const std::string& link : {s.robot.arm_base_link, s.robot.tcp_link}) {
      try {
        m.frame(link);
      } catch (const std::exception&) {
        diagnostics.push_back({s.path, "robot", 0, "link '" + link + "' not found in " + s.robot.urdf});
      }
    }
    for (const auto& j : s.robot.finger_joints) {
      try {
        m.jointIndex(j);
      } catch (const std::exception&) {
        diagnostics.push_back({s.path, "robot.finger_joints", 0, "joint '" + j + "' not found in " + s.robot.urdf});
      }
    }
    if (diagnostics.size() == before) {
      try {
        s.gripper = GripperModel::fromRobot(m, s.robot);
      } catch (const std::exception& e) {
        diagnostics.push_back({s.path, "robot.finger_joints", 0, e.what()});
      }
    }
  } catch (const InputError& e) {
    diagnostics.insert(diagnostics.end(), e.diagnostics().begin(), e.diagnostics().end());
  } catch (const std::exception& e) {
    diagnostics.push_back({s.path, "robot.urdf", 0, e.what()});
  }
  std::vector<std::string> kept_files;
  for (const auto& file : s.object_files) {
    try {
      const auto extra = s.pool_tags.find(file);
      auto asset = cachedObjectAsset(file, extra == s.pool_tags.end() ? std::vector<std::string>{} : extra->second);
      // The pool keeps only objects carrying every required tag (e.g. "fits": graspable within the stroke).
      const bool keep = std::all_of(s.require_tags.begin(), s.require_tags.end(),
                                    [&](const std::string& t) { return asset->hasTag(t); });
      if (!keep) continue;
      s.objects.push_back(std::move(asset));
      kept_files.push_back(file);
    } catch (const InputError& e) {
      diagnostics.insert(diagnostics.end(), e.diagnostics().begin(), e.diagnostics().end());
    } catch (const std::exception& e) {
      diagnostics.push_back({file, "", 0, e.what()});
    }
  }
  if (diagnostics.empty() && !s.object_files.empty() && kept_files.empty()) {
    std::string tags;
    for (const auto& t : s.require_tags) tags += (tags.empty() ? "" : ", ") + t;
    diagnostics.push_back(
        {s.path, "objects.require_tags", 0, "no object of the pool carries every tag of [" + tags + "]"});
  }
  if (diagnostics.empty()) s.object_files = kept_files;
}

std::vector<Diagnostic> parseAndLoad(const std::string& path, Scene& out) {
  std::vector<Diagnostic> diagnostics;
  auto root = detail::parseYamlFile(path, diagnostics);
  if (!root) return diagnostics;
  YamlReader r(path);
  try {
    out = parseScene(path, r, *root);
  } catch (const YAML::Exception& e) {
    r.diagnostics().push_back(detail::diagnosticOf(path, e));
    return r.diagnostics();
  }
  diagnostics = r.diagnostics();
  if (!out.robot.urdf.empty() && detail::pathExists(out.robot.urdf))
    loadAssets(out, diagnostics);
  else if (diagnostics.empty())
    diagnostics.push_back({path, "robot.urdf", 0, "no robot URDF given"});
  if (out.robot_model && out.robot.home.size() > 0) {
    // The home posture must match the arm's joint count; checked against the model's movable arm joints.
    int arm_joints = 0;
    for (const auto& j : out.robot_model->joints) {
      const bool finger = std::find(out.robot.finger_joints.begin(), out.robot.finger_joints.end(), j.name) !=
                          out.robot.finger_joints.end();
      if (j.type != JointType::Fixed && !finger) ++arm_joints;
    }
    if (out.robot.home.size() != arm_joints)
      diagnostics.push_back(
          {path, "robot.home", 0,
           "expected " + std::to_string(arm_joints) + " joint values, got " + std::to_string(out.robot.home.size())});
  }
  return diagnostics;
}

}  // namespace

Scene Scene::load(const std::string& path) {
  Scene scene;
  auto diagnostics = parseAndLoad(path, scene);
  if (!diagnostics.empty()) throw InputError(diagnostics);
  return scene;
}

std::vector<Diagnostic> Scene::validate(const std::string& path) {
  Scene scene;
  try {
    return parseAndLoad(path, scene);
  } catch (const YAML::Exception& e) {
    return {{path, "", e.mark.line + 1, std::string("malformed YAML: ") + e.msg}};
  }
}

namespace {

/// The files a mesh file pulls in when it is loaded: an OBJ's material libraries (`mtllib`) and the textures
/// those name (`map_*`), resolved relative to the file that names them; missing ones are skipped (the loader
/// warns about them, and their absence is then part of the state hashed).
std::vector<std::string> meshDependencies(const std::string& mesh) {
  std::vector<std::string> out;
  const auto lowerExtension = [](const fs::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return e;
  };
  const auto referenced = [](const fs::path& file, const std::string& prefix, bool all_words) {
    std::vector<std::string> names;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) {
      std::istringstream words(line);
      std::string keyword;
      if (!(words >> keyword) || keyword.rfind(prefix, 0) != 0) continue;
      std::vector<std::string> rest;
      for (std::string w; words >> w;) rest.push_back(w);
      if (rest.empty()) continue;
      if (all_words)
        names.insert(names.end(), rest.begin(), rest.end());
      else
        names.push_back(rest.back());  // map_Kd [-options ...] file
    }
    for (auto& n : names) n = (file.parent_path() / n).lexically_normal().string();
    return names;
  };
  if (lowerExtension(mesh) != ".obj") return out;
  for (const std::string& mtl : referenced(mesh, "mtllib", true)) {
    if (!fs::is_regular_file(mtl)) continue;
    out.push_back(mtl);
    for (const std::string& texture : referenced(mtl, "map_", false))
      if (fs::is_regular_file(texture)) out.push_back(texture);
  }
  return out;
}

}  // namespace

std::string Scene::contentHash() const {
  Fnv1a64 h;
  h.add("graspbench-scene-hash-v2");
  for (const fs::path& file : loadedFiles()) {
    // Each file's size goes in before its bytes, so no two different file sets can share a byte stream.
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    if (ec) throw std::runtime_error(file.string() + ": cannot read the file to hash it");
    h.add(std::to_string(size) + ":");
    addFileBytes(h, file);
  }
  return h.hex();
}

std::vector<std::filesystem::path> Scene::loadedFiles() const {
  std::vector<fs::path> files;
  std::set<fs::path> seen;
  const auto add = [&](const std::string& file) {
    if (!file.empty() && seen.insert(file).second) files.emplace_back(file);
  };
  const auto addMesh = [&](const std::string& mesh) {
    add(mesh);
    for (const std::string& dependency : meshDependencies(mesh)) add(dependency);
  };
  add(path);
  if (robot_model) {
    add(robot_model->source_path);
    for (const Link& link : robot_model->links)
      for (const auto* geometries : {&link.collisions, &link.visuals})
        for (const Geometry& g : *geometries)
          if (g.type == Geometry::Type::Mesh) addMesh(g.mesh_path);
  } else {
    add(robot.urdf);
  }
  for (const auto& object : objects) {
    const ObjectSpec& spec = object->spec;
    if (spec.format == ObjectFormat::Urdf) {
      add(spec.urdf_path);
      // Looked up again rather than taken from the (cached) spec: a sidecar written since still changes the hash.
      if (const std::string sidecar = urdfTagsSidecarPath(spec.urdf_path); detail::pathExists(sidecar)) add(sidecar);
      for (const std::string& mesh : spec.urdf_mesh_paths) addMesh(mesh);
      continue;
    }
    add(spec.yaml_path);
    addMesh(spec.mesh_path);
    add(spec.collision_mesh_path);
  }
  return files;
}

}  // namespace graspbench::sim
