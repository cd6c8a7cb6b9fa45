#include "graspbench/sim/robot_model.hpp"

#include "scene/xml_text.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace graspbench::sim {
namespace {

namespace fs = std::filesystem;

/// Collects urdfdom's console_bridge messages while a parse runs, so that they can be put into the
/// exception instead of being printed. console_bridge's handler is process-global, hence the mutex.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages_.empty()) messages_ += "; ";
      messages_ += text;
    }
  }
  const std::string& messages() const { return messages_; }

 private:
  std::string messages_;
};

std::mutex& consoleMutex() {
  static std::mutex m;
  return m;
}

urdf::ModelInterfaceSharedPtr parseCapturing(const std::string& xml, std::string& diagnostics) {
  std::lock_guard<std::mutex> lock(consoleMutex());
  CapturingHandler handler;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (...) {
    console_bridge::useOutputHandler(previous);
    throw;
  }
  console_bridge::useOutputHandler(previous);
  diagnostics = handler.messages();
  return model;
}

/// A number as a person would write it (up to 10 significant digits, no trailing zeros).
std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string fmtVec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

/// The name a package.xml gives its package (its first <name> element outside comments); empty when none.
std::string packageXmlName(const fs::path& package_xml) {
  std::ifstream in(package_xml, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string xml = std::regex_replace(text.str(), std::regex("<!--[\\s\\S]*?-->"), "");
  std::smatch m;
  if (std::regex_search(xml, m, std::regex("<name>\\s*([^<\\s]+)\\s*</name>"))) return m[1].str();
  return {};
}

/// ROS 1's package search (rospack): below each search folder, a folder holding a package.xml is the package
/// its <name> says, and the search does not descend into it; hidden folders and folders marked CATKIN_IGNORE or
/// rospack_nosubdirs are not searched below. Folders are visited in sorted order, search folders in the order
/// given, and the first package of a name wins.
class PackageIndex {
 public:
  explicit PackageIndex(std::vector<fs::path> roots) : roots_(std::move(roots)) {}

  std::optional<fs::path> find(const std::string& name) {
    if (!crawled_) {
      crawled_ = true;
      for (const auto& root : roots_) crawl(root, 0);
    }
    auto it = packages_.find(name);
    if (it == packages_.end()) return std::nullopt;
    return it->second;
  }
  std::string describe() const {
    std::string list;
    for (const auto& r : roots_) list += (list.empty() ? "" : ", ") + r.string();
    return list.empty() ? "no package folders given (robot.package_paths, ROS_PACKAGE_PATH)" : "searched " + list;
  }

 private:
  static constexpr int kMaxDepth = 16;  // folders below a search folder; no package tree nests deeper
  void crawl(const fs::path& dir, int depth) {
    std::error_code ec;
    if (depth > kMaxDepth || !fs::is_directory(dir, ec)) return;
    if (fs::is_regular_file(dir / "package.xml", ec)) {
      const std::string name = packageXmlName(dir / "package.xml");
      if (!name.empty()) packages_.emplace(name, fs::absolute(dir, ec).lexically_normal());
      return;
    }
    if (fs::exists(dir / "CATKIN_IGNORE", ec) || fs::exists(dir / "rospack_nosubdirs", ec)) return;
    std::vector<fs::path> children;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
      if (it->is_directory(ec) && it->path().filename().string().rfind('.', 0) != 0) children.push_back(it->path());
    std::sort(children.begin(), children.end());
    for (const auto& c : children) crawl(c, depth + 1);
  }
  std::vector<fs::path> roots_;
  std::map<std::string, fs::path> packages_;
  bool crawled_ = false;
};

/// Builds the error-throwing context for one model: every message starts with the source name.
struct Context {
  std::string source;
  fs::path base_dir;
  std::shared_ptr<PackageIndex> packages;
  std::set<std::string> fallback_packages;  ///< packages already noted as resolved by the fallback
  std::vector<std::string> warnings;

  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(source + ": " + what); }
};

std::string resolveMeshPath(Context& ctx, const std::string& where, const std::string& filename) {
  std::string f = filename;
  std::error_code ec;
  if (f.rfind("package://", 0) == 0) {
    const std::string rest = f.substr(10);
    const size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    if (package.empty() || slash == std::string::npos || slash + 1 >= rest.size())
      ctx.fail(where + ": mesh filename '" + filename + "': expected package://NAME/PATH");
    const std::string inside = rest.substr(slash + 1);
    if (auto dir = ctx.packages->find(package)) {
      const fs::path p = (*dir / inside).lexically_normal();
      if (!fs::is_regular_file(p, ec))
        ctx.fail(where + ": mesh file '" + filename + "' not found (package '" + package + "' is " + dir->string() +
                 ", looked for " + p.string() + ")");
      return p.string();
    }
    // pybullet's fallback: drop the scheme, try NAME/PATH relative to the URDF's folder and each of its parents.
    fs::path base = fs::absolute(ctx.base_dir, ec).lexically_normal();
    std::string tried;
    for (fs::path dir = base;; dir = dir.parent_path()) {
      const fs::path p = (dir / rest).lexically_normal();
      if (fs::is_regular_file(p, ec)) {
        if (ctx.fallback_packages.insert(package).second)
          ctx.warnings.push_back(
              ctx.source + ": package '" + package + "' not found (" + ctx.packages->describe() +
              "); its package:// paths are resolved relative to the URDF's folder, as pybullet does (" +
              (dir / package).lexically_normal().string() + ")");
        return p.string();
      }
      if (tried.size() < 600) tried += (tried.empty() ? "" : ", ") + p.string();
      if (dir == dir.parent_path() || dir.empty()) break;
    }
    ctx.fail(where + ": mesh file '" + filename + "': package '" + package + "' not found (" +
             ctx.packages->describe() + ") and the pybullet-style fallback found no " + rest + " (tried " + tried +
             ")");
  }
  if (f.rfind("file://", 0) == 0) f = f.substr(7);
  fs::path p(f);
  if (p.is_relative()) p = ctx.base_dir / p;
  p = p.lexically_normal();
  if (!fs::is_regular_file(p, ec))
    ctx.fail(where + ": mesh file '" + filename + "' not found (looked for " + p.string() + ")");
  return fs::absolute(p, ec).string();
}

Geometry convertGeometry(Context& ctx, const std::string& where, const urdf::GeometrySharedPtr& g,
                         const urdf::Pose& origin) {
  if (!g) ctx.fail(where + ": missing <geometry>");
  Geometry out;
  out.origin = toIsometry(origin);
  switch (g->type) {
    case urdf::Geometry::BOX: {
      auto box = std::dynamic_pointer_cast<urdf::Box>(g);
      out.type = Geometry::Type::Box;
      out.box_size = Eigen::Vector3d(box->dim.x, box->dim.y, box->dim.z);
      if (!(out.box_size.minCoeff() > 0))
        ctx.fail(where + ": box size: expected > 0 in every axis, got " + fmtVec(out.box_size));
      break;
    }
    case urdf::Geometry::CYLINDER: {
      auto cyl = std::dynamic_pointer_cast<urdf::Cylinder>(g);
      out.type = Geometry::Type::Cylinder;
      out.radius = cyl->radius;
      out.length = cyl->length;
      if (!(out.radius > 0) || !(out.length > 0))
        ctx.fail(where + ": cylinder radius and length: expected > 0, got radius " + num(out.radius) + ", length " +
                 num(out.length));
      break;
    }
    case urdf::Geometry::SPHERE: {
      auto sph = std::dynamic_pointer_cast<urdf::Sphere>(g);
      out.type = Geometry::Type::Sphere;
      out.radius = sph->radius;
      if (!(out.radius > 0)) ctx.fail(where + ": sphere radius: expected > 0, got " + num(out.radius));
      break;
    }
    case urdf::Geometry::MESH: {
      auto mesh = std::dynamic_pointer_cast<urdf::Mesh>(g);
      out.type = Geometry::Type::Mesh;
      out.mesh_scale = Eigen::Vector3d(mesh->scale.x, mesh->scale.y, mesh->scale.z);
      if (!(out.mesh_scale.cwiseAbs().minCoeff() > 0))
        ctx.fail(where + ": mesh scale: expected non-zero in every axis, got " + fmtVec(out.mesh_scale));
      out.mesh_path = resolveMeshPath(ctx, where, mesh->filename);
      break;
    }
  }
  return out;
}

Link convertLink(Context& ctx, const urdf::Link& in) {
  Link out;
  out.name = in.name;
  const std::string where = "link '" + in.name + "'";
  if (in.inertial) {
    out.inertial.mass = in.inertial->mass;
    out.inertial.origin = toIsometry(in.inertial->origin);
    const auto& i = *in.inertial;
    out.inertial.inertia << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
  }
  for (size_t k = 0; k < in.collision_array.size(); ++k) {
    const auto& c = in.collision_array[k];
    out.collisions.push_back(
        convertGeometry(ctx, where + ": collision[" + std::to_string(k) + "]", c->geometry, c->origin));
  }
  for (size_t k = 0; k < in.visual_array.size(); ++k) {
    const auto& v = in.visual_array[k];
    Geometry g = convertGeometry(ctx, where + ": visual[" + std::to_string(k) + "]", v->geometry, v->origin);
    if (v->material)
      g.rgba = Eigen::Vector4d(v->material->color.r, v->material->color.g, v->material->color.b, v->material->color.a);
    out.visuals.push_back(std::move(g));
  }
  return out;
}

void validateInertial(const Context& ctx, const Link& link, bool has_inertial, bool movable,
                      const std::string& joint_name) {
  const std::string where = "link '" + link.name + "'";
  if (!has_inertial) {
    if (movable)
      ctx.fail(where + ": has no <inertial> but moves (joint '" + joint_name +
               "' is not fixed); a moving link needs a mass > 0");
    return;
  }
  const double m = link.inertial.mass;
  if (m == 0 && movable)
    ctx.fail(where + ": inertial mass: expected > 0, got 0: joint '" + joint_name +
             "' moves it (only a link on a fixed joint may be massless; it is then merged into its parent)");
  if (!(m > 0) || !std::isfinite(m)) ctx.fail(where + ": inertial mass: expected > 0, got " + num(m));
  const Eigen::Matrix3d& I = link.inertial.inertia;
  if (!I.allFinite()) ctx.fail(where + ": inertia: non-finite entries");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  const double smallest = eig.eigenvalues().minCoeff();
  if (!(smallest > 0)) {
    std::ostringstream s;
    s << where << ": inertia: expected positive definite, got principal moments " << eig.eigenvalues().transpose()
      << " kg*m^2 (ixx " << I(0, 0) << ", iyy " << I(1, 1) << ", izz " << I(2, 2) << ", ixy " << I(0, 1) << ", ixz "
      << I(0, 2) << ", iyz " << I(1, 2) << ")";
    ctx.fail(s.str());
  }
}

Joint convertJoint(const Context& ctx, const urdf::Joint& in) {
  Joint out;
  out.name = in.name;
  const std::string where = "joint '" + in.name + "'";
  switch (in.type) {
    case urdf::Joint::FIXED:
      out.type = JointType::Fixed;
      break;
    case urdf::Joint::REVOLUTE:
      out.type = JointType::Revolute;
      break;
    case urdf::Joint::PRISMATIC:
      out.type = JointType::Prismatic;
      break;
    case urdf::Joint::CONTINUOUS:
      ctx.fail(where + ": type 'continuous' is not supported (use 'revolute' with limits)");
    case urdf::Joint::FLOATING:
      ctx.fail(where + ": type 'floating' is not supported");
    case urdf::Joint::PLANAR:
      ctx.fail(where + ": type 'planar' is not supported");
    default:
      ctx.fail(where + ": unknown joint type");
  }
  out.origin = toIsometry(in.parent_to_joint_origin_transform);
  const Eigen::Vector3d axis(in.axis.x, in.axis.y, in.axis.z);
  if (in.dynamics) {
    out.damping = in.dynamics->damping;
    out.friction = in.dynamics->friction;
  }
  if (out.type == JointType::Fixed) {
    out.axis = axis.norm() > 0 ? Eigen::Vector3d(axis.normalized()) : Eigen::Vector3d::UnitZ();
    return out;
  }
  if (!axis.allFinite() || !(axis.norm() > 1e-12)) ctx.fail(where + ": axis: expected non-zero, got " + fmtVec(axis));
  out.axis = axis.normalized();
  if (!in.limits) ctx.fail(where + ": <limit> is required for a movable joint");
  out.lower = in.limits->lower;
  out.upper = in.limits->upper;
  out.effort = in.limits->effort;
  out.velocity = in.limits->velocity;
  if (!std::isfinite(out.lower) || !std::isfinite(out.upper) || out.lower > out.upper)
    ctx.fail(where + ": limit: expected lower <= upper, got lower " + num(out.lower) + ", upper " + num(out.upper));
  if (!(out.effort > 0)) ctx.fail(where + ": limit effort: expected > 0, got " + num(out.effort));
  if (!(out.velocity > 0)) ctx.fail(where + ": limit velocity: expected > 0, got " + num(out.velocity));
  return out;
}

/// The load context of `source_name`: its folder, against which relative mesh paths resolve, and the folders
/// `package://` URIs are looked for in (options.package_paths, then ROS_PACKAGE_PATH when asked).
Context makeContext(const std::string& source_name, const UrdfLoadOptions& options) {
  Context ctx;
  ctx.source = source_name;
  ctx.base_dir = fs::path(source_name).parent_path();
  if (ctx.base_dir.empty()) ctx.base_dir = fs::current_path();
  std::vector<fs::path> search(options.package_paths.begin(), options.package_paths.end());
  if (options.use_ros_package_path)
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
      std::stringstream list(env);
      for (std::string entry; std::getline(list, entry, ':');)
        if (!entry.empty()) search.emplace_back(entry);
    }
  ctx.packages = std::make_shared<PackageIndex>(std::move(search));
  return ctx;
}

/// urdfdom's model of `xml`, checked: XML text, a valid URDF, exactly one root link.
urdf::ModelInterfaceSharedPtr parseModel(const Context& ctx, const std::string& xml) {
  if (const auto bad = detail::findXmlTextProblem(xml))
    ctx.fail("malformed XML: line " + std::to_string(bad->line) + ", column " + std::to_string(bad->column) + ": " +
             bad->message);
  std::string diagnostics;
  urdf::ModelInterfaceSharedPtr model = parseCapturing(xml, diagnostics);
  if (!model) ctx.fail("not a valid URDF" + (diagnostics.empty() ? std::string() : ": " + diagnostics));

  // urdfdom already rejects a second root; keep our own check so the guarantee does not depend on it.
  std::vector<std::string> roots;
  for (const auto& [name, link] : model->links_)
    if (!link->getParent()) roots.push_back(name);
  if (roots.size() != 1) {
    std::string list;
    for (const auto& r : roots) list += (list.empty() ? "" : ", ") + r;
    ctx.fail("expected exactly one root link, got " + std::to_string(roots.size()) + " (" + list + ")");
  }
  return model;
}

/// Converts urdfdom's tree into a RobotModel's links and joints: depth-first, children ordered by joint name, so
/// the order does not depend on urdfdom internals.
struct TreeWalk {
  Context& ctx;
  const urdf::ModelInterface& model;
  RobotModel& out;
  std::map<std::string, const urdf::Joint*> urdf_joints;  ///< the URDF joint of each converted joint, by name

  /// Converts `link` and its subtree. `parent_index` is the model link it hangs from (-1 for the root) and
  /// `parent_offset` that link's frame <- the URDF parent's frame (identity unless the URDF parent was merged into
  /// it).
  void visit(const urdf::LinkConstSharedPtr& link, int parent_index, const Eigen::Isometry3d& parent_offset) {
    Link converted = convertLink(ctx, *link);
    int index = static_cast<int>(out.links.size());
    Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();  // model link <- this URDF link
    if (parent_index < 0)
      out.links.push_back(std::move(converted));
    else
      index = attach(*link, std::move(converted), parent_index, parent_offset, offset);
    std::vector<urdf::JointSharedPtr> children = link->child_joints;
    std::sort(children.begin(), children.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const auto& cj : children) {
      auto child = model.getLink(cj->child_link_name);
      if (!child) ctx.fail("joint '" + cj->name + "': child link '" + cj->child_link_name + "' not found");
      visit(child, index, offset);
    }
  }

  /// Attaches a non-root link by its parent joint: merged into the parent when it is a massless link on a fixed
  /// joint with shapes or children, else a model link of its own with its joint (checked). Returns the model link
  /// it became (part of) and sets `offset` to that link's frame <- this URDF link's.
  int attach(const urdf::Link& link, Link converted, int parent_index, const Eigen::Isometry3d& parent_offset,
             Eigen::Isometry3d& offset) {
    const auto& uj = *link.parent_joint;
    urdf_joints[uj.name] = &uj;
    Joint j = convertJoint(ctx, uj);
    j.origin = parent_offset * j.origin;
    j.parent_link = parent_index;
    const bool massless = !link.inertial || link.inertial->mass == 0;
    const bool has_shapes = !converted.collisions.empty() || !converted.visuals.empty();
    if (j.type == JointType::Fixed && massless && (has_shapes || !link.child_joints.empty())) {
      // Merged into the parent: shapes move over with composed origins, the name stays a frame.
      Link& parent = out.links[parent_index];
      for (Geometry g : converted.collisions) {
        g.origin = j.origin * g.origin;
        parent.collisions.push_back(std::move(g));
      }
      for (Geometry g : converted.visuals) {
        g.origin = j.origin * g.origin;
        parent.visuals.push_back(std::move(g));
      }
      out.merged_frames.push_back(LinkFrame{converted.name, parent_index, j.origin});
      offset = j.origin;
      return parent_index;
    }
    const int index = static_cast<int>(out.links.size());
    if (massless && j.type == JointType::Fixed) converted.inertial = Inertial{};  // a massless frame link
    j.child_link = index;
    validateInertial(ctx, converted, static_cast<bool>(link.inertial) && !(massless && j.type == JointType::Fixed),
                     j.type != JointType::Fixed, j.name);
    // A moving link without colliders drops out of Bullet's simulation islands and its motor is skipped.
    if (j.type != JointType::Fixed && converted.collisions.empty())
      ctx.fail("link '" + converted.name + "': has no <collision> but moves (joint '" + j.name +
               "' is not fixed); a moving link needs at least one collision shape");
    out.links.push_back(std::move(converted));
    out.joints.push_back(std::move(j));
    return index;
  }
};

/// <mimic>: resolved once every joint has its index (`urdf_joints`: the URDF joint of each model joint, by name).
void resolveMimics(const Context& ctx, const std::map<std::string, const urdf::Joint*>& urdf_joints, RobotModel& out) {
  for (Joint& j : out.joints) {
    const urdf::Joint& uj = *urdf_joints.at(j.name);
    if (!uj.mimic) continue;
    const std::string where = "joint '" + j.name + "': mimic";
    if (j.type == JointType::Fixed) ctx.fail(where + ": a fixed joint cannot mimic another joint");
    Mimic mimic;
    mimic.multiplier = uj.mimic->multiplier;
    mimic.offset = uj.mimic->offset;
    const auto followed = std::find_if(out.joints.begin(), out.joints.end(),
                                       [&](const Joint& o) { return o.name == uj.mimic->joint_name; });
    if (followed == out.joints.end())
      ctx.fail(where + ": joint '" + uj.mimic->joint_name + "' not found (or it is a merged fixed joint)");
    if (followed->type == JointType::Fixed || followed->name == j.name)
      ctx.fail(where + ": joint '" + uj.mimic->joint_name + "': expected another movable joint");
    if (!std::isfinite(mimic.multiplier) || mimic.multiplier == 0 || !std::isfinite(mimic.offset))
      ctx.fail(where + ": expected a finite non-zero multiplier and a finite offset, got multiplier " +
               num(mimic.multiplier) + ", offset " + num(mimic.offset));
    mimic.joint = static_cast<int>(followed - out.joints.begin());
    j.mimic = mimic;
  }
}

}  // namespace

RobotModel RobotModel::loadUrdf(const std::string& path, const UrdfLoadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open URDF file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": error while reading the URDF file");
  RobotModel model = parseUrdf(text.str(), path, options);
  for (const auto& w : model.warnings) std::cerr << "warning: " << w << "\n";
  return model;
}

RobotModel RobotModel::parseUrdf(const std::string& xml, const std::string& source_name,
                                 const UrdfLoadOptions& options) {
  Context ctx = makeContext(source_name, options);
  const urdf::ModelInterfaceSharedPtr model = parseModel(ctx, xml);

  RobotModel out;
  out.name = model->getName();
  out.source_path = source_name;
  TreeWalk walk{ctx, *model, out, {}};
  walk.visit(model->getRoot(), -1, Eigen::Isometry3d::Identity());
  if (const double m0 = out.links[0].inertial.mass; !(m0 >= 0))
    ctx.fail("link '" + out.links[0].name + "': inertial mass: expected >= 0, got " + num(m0));
  if (out.links.size() + out.merged_frames.size() != model->links_.size())
    ctx.fail("only " + std::to_string(out.links.size() + out.merged_frames.size()) + " of " +
             std::to_string(model->links_.size()) + " links are reachable from the root link '" +
             model->getRoot()->name + "'");
  resolveMimics(ctx, walk.urdf_joints, out);
  out.warnings = std::move(ctx.warnings);
  return out;
}

int RobotModel::linkIndex(const std::string& link_name) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link_name) return static_cast<int>(i);
  throw std::out_of_range(source_path + ": robot '" + name + "' has no link named '" + link_name + "'");
}

LinkFrame RobotModel::frame(const std::string& frame_name) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == frame_name) return LinkFrame{frame_name, static_cast<int>(i), Eigen::Isometry3d::Identity()};
  for (const LinkFrame& f : merged_frames)
    if (f.name == frame_name) return f;
  throw std::out_of_range(source_path + ": robot '" + name + "' has no link or frame named '" + frame_name + "'");
}

int RobotModel::jointIndex(const std::string& joint_name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == joint_name) return static_cast<int>(i);
  throw std::out_of_range(source_path + ": robot '" + name + "' has no joint named '" + joint_name + "'");
}

double RobotModel::totalMass() const {
  double m = 0;
  for (const auto& l : links) m += l.inertial.mass;
  return m;
}

}  // namespace graspbench::sim
