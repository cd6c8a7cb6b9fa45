#include "graspbench/sim/robot_model.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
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

std::string fmtVec(const Eigen::Vector3d& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

/// Builds the error-throwing context for one model: every message starts with the source name.
struct Context {
  std::string source;
  fs::path base_dir;

  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(source + ": " + what); }
};

std::string resolveMeshPath(const Context& ctx, const std::string& where, const std::string& filename) {
  std::string f = filename;
  if (f.rfind("package://", 0) == 0)
    ctx.fail(where + ": mesh filename '" + filename +
             "': package:// URIs are not supported, use a path relative to the URDF file");
  if (f.rfind("file://", 0) == 0) f = f.substr(7);
  fs::path p(f);
  if (p.is_relative()) p = ctx.base_dir / p;
  p = p.lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    ctx.fail(where + ": mesh file '" + filename + "' not found (looked for " + p.string() + ")");
  return fs::absolute(p, ec).string();
}

Geometry convertGeometry(const Context& ctx, const std::string& where, const urdf::GeometrySharedPtr& g,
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
        ctx.fail(where + ": cylinder radius and length: expected > 0, got radius " + num(out.radius) +
                 ", length " + num(out.length));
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

Link convertLink(const Context& ctx, const urdf::Link& in) {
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
      g.rgba = Eigen::Vector4d(v->material->color.r, v->material->color.g, v->material->color.b,
                               v->material->color.a);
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
  if (!(m > 0) || !std::isfinite(m)) ctx.fail(where + ": inertial mass: expected > 0, got " + num(m));
  const Eigen::Matrix3d& I = link.inertial.inertia;
  if (!I.allFinite()) ctx.fail(where + ": inertia: non-finite entries");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  const double smallest = eig.eigenvalues().minCoeff();
  if (!(smallest > 0)) {
    std::ostringstream s;
    s << where << ": inertia: expected positive definite, got principal moments " << eig.eigenvalues().transpose()
      << " kg*m^2 (ixx " << I(0, 0) << ", iyy " << I(1, 1) << ", izz " << I(2, 2) << ", ixy " << I(0, 1)
      << ", ixz " << I(0, 2) << ", iyz " << I(1, 2) << ")";
    ctx.fail(s.str());
  }
}

Joint convertJoint(const Context& ctx, const urdf::Joint& in) {
  Joint out;
  out.name = in.name;
  const std::string where = "joint '" + in.name + "'";
  switch (in.type) {
    case urdf::Joint::FIXED: out.type = JointType::Fixed; break;
    case urdf::Joint::REVOLUTE: out.type = JointType::Revolute; break;
    case urdf::Joint::PRISMATIC: out.type = JointType::Prismatic; break;
    case urdf::Joint::CONTINUOUS:
      ctx.fail(where + ": type 'continuous' is not supported (use 'revolute' with limits)");
    case urdf::Joint::FLOATING: ctx.fail(where + ": type 'floating' is not supported");
    case urdf::Joint::PLANAR: ctx.fail(where + ": type 'planar' is not supported");
    default: ctx.fail(where + ": unknown joint type");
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
    ctx.fail(where + ": limit: expected lower <= upper, got lower " + num(out.lower) + ", upper " +
             num(out.upper));
  if (!(out.effort > 0)) ctx.fail(where + ": limit effort: expected > 0, got " + num(out.effort));
  if (!(out.velocity > 0)) ctx.fail(where + ": limit velocity: expected > 0, got " + num(out.velocity));
  return out;
}

}  // namespace

RobotModel RobotModel::loadUrdf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open URDF file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": error while reading the URDF file");
  return parseUrdf(text.str(), path);
}

RobotModel RobotModel::parseUrdf(const std::string& xml, const std::string& source_name) {
  Context ctx;
  ctx.source = source_name;
  ctx.base_dir = fs::path(source_name).parent_path();
  if (ctx.base_dir.empty()) ctx.base_dir = fs::current_path();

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

  RobotModel out;
  out.name = model->getName();
  out.source_path = source_name;

  // Depth-first, children ordered by joint name, so the order does not depend on urdfdom internals.
  std::function<void(const urdf::LinkConstSharedPtr&, int)> visit = [&](const urdf::LinkConstSharedPtr& link,
                                                                       int parent_index) {
    const int index = static_cast<int>(out.links.size());
    out.links.push_back(convertLink(ctx, *link));
    if (parent_index >= 0) {
      const auto& uj = *link->parent_joint;
      Joint j = convertJoint(ctx, uj);
      j.parent_link = parent_index;
      j.child_link = index;
      validateInertial(ctx, out.links.back(), static_cast<bool>(link->inertial), j.type != JointType::Fixed,
                       j.name);
      // A moving link without colliders drops out of Bullet's simulation islands and its motor is skipped.
      if (j.type != JointType::Fixed && out.links.back().collisions.empty())
        ctx.fail("link '" + out.links.back().name + "': has no <collision> but moves (joint '" + j.name +
                 "' is not fixed); a moving link needs at least one collision shape");
      out.joints.push_back(std::move(j));
    }
    std::vector<urdf::JointSharedPtr> children = link->child_joints;
    std::sort(children.begin(), children.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const auto& cj : children) {
      auto child = model->getLink(cj->child_link_name);
      if (!child) ctx.fail("joint '" + cj->name + "': child link '" + cj->child_link_name + "' not found");
      visit(child, index);
    }
  };
  visit(model->getRoot(), -1);
  if (const double m0 = out.links[0].inertial.mass; !(m0 >= 0))
    ctx.fail("link '" + out.links[0].name + "': inertial mass: expected >= 0, got " + num(m0));
  if (out.links.size() != model->links_.size())
    ctx.fail("only " + std::to_string(out.links.size()) + " of " + std::to_string(model->links_.size()) +
             " links are reachable from the root link '" + model->getRoot()->name + "'");
  return out;
}

int RobotModel::linkIndex(const std::string& link_name) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link_name) return static_cast<int>(i);
  throw std::out_of_range(source_path + ": robot '" + name + "' has no link named '" + link_name + "'");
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
