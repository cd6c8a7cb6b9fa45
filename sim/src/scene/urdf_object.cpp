// Single-link URDF objects (docs/objects.md, "URDF objects"). urdfdom, through RobotModel::parseUrdf, reads the
// link's inertial, visuals and collisions exactly as it does for robots; TinyXML, the XML parser urdfdom is built
// on, reads what urdfdom skips: the pybullet <contact> element, and where each element is (for line numbers).
#include <tinyxml.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include "graspbench/sim/object_asset.hpp"
#include "graspbench/sim/robot_model.hpp"
#include "xml_text.hpp"
#include "yaml_reader.hpp"

namespace graspbench::sim {
namespace fs = std::filesystem;

namespace {

// Primitives become point sets and triangle meshes: a 64-gon deviates from its circle by at most
// 1 - cos(pi/64) = 0.12% of the radius (0.04 mm at 30 mm), the sphere's 48 x 24 grid by 0.21%.
constexpr int kCylinderSegments = 64;
constexpr int kSphereSlices = 48;
constexpr int kSphereStacks = 24;
constexpr double kPi = 3.14159265358979323846;

// pybullet's values for a link without <contact> or without one of its children (URDFLinkContactInfo).
constexpr double kDefaultLateralFriction = 0.5;

std::string lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/// Every problem found in one URDF object file, thrown together as an InputError.
class Problems {
 public:
  explicit Problems(std::string file) : file_(std::move(file)) {}
  void add(const std::string& element, int line, const std::string& message) {
    list_.push_back({file_, element, line, message});
  }
  void warn(const std::string& element, int line, const std::string& message) const {
    std::cerr << "warning: " << Diagnostic{file_, element, line, message}.str() << "\n";
  }
  [[noreturn]] void raise() const { throw InputError(list_); }
  void raiseIfAny() const {
    if (!list_.empty()) raise();
  }

 private:
  std::string file_;
  std::vector<Diagnostic> list_;
};

std::vector<const TiXmlElement*> childElements(const TiXmlElement* parent, const char* name) {
  std::vector<const TiXmlElement*> out;
  if (parent)
    for (const TiXmlElement* e = parent->FirstChildElement(name); e; e = e->NextSiblingElement(name)) out.push_back(e);
  return out;
}

/// The whole text must be one finite number (strtod alone would accept "0.5abc").
std::optional<double> parseNumber(const char* text) {
  if (!text) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text) return std::nullopt;
  while (*end && std::isspace(static_cast<unsigned char>(*end))) ++end;
  if (*end || !std::isfinite(v)) return std::nullopt;
  return v;
}

struct ContactValues {
  double lateral_friction = kDefaultLateralFriction;
  double rolling_friction = 0;
  double spinning_friction = 0;
  double restitution = 0;
};

/// The link's <contact> as pybullet reads it: the first <contact>, the first of each child, its `value`.
ContactValues readContact(const TiXmlElement* link, const std::string& link_key, Problems& problems) {
  ContactValues values;
  const auto contacts = childElements(link, "contact");
  if (contacts.empty()) return values;
  if (contacts.size() > 1)
    problems.warn(link_key + " <contact>", contacts[1]->Row(),
                  "a second <contact> is ignored (pybullet reads the first)");
  // What pybullet also reads but graspbench's contact model has no counterpart for.
  static const std::set<std::string> unmodelled = {"inertia_scaling", "contact_cfm", "contact_erp",
                                                   "stiffness",       "damping",     "friction_anchor"};
  std::set<std::string> seen;
  for (const TiXmlElement* e = contacts[0]->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Value();
    const std::string key = link_key + " <contact><" + tag + ">";
    double* target = tag == "lateral_friction"    ? &values.lateral_friction
                     : tag == "rolling_friction"  ? &values.rolling_friction
                     : tag == "spinning_friction" ? &values.spinning_friction
                     : tag == "restitution"       ? &values.restitution
                                                  : nullptr;
    if (!target) {
      problems.warn(key, e->Row(),
                    unmodelled.count(tag) ? "not modelled by graspbench, ignored"
                                          : "unknown element, ignored (expected lateral_friction, rolling_friction, "
                                            "spinning_friction or restitution)");
      continue;
    }
    if (!seen.insert(tag).second) {
      problems.warn(key, e->Row(), "repeated, ignored (pybullet reads the first)");
      continue;
    }
    const bool is_restitution = tag == "restitution";
    const std::string expected = is_restitution ? "a number in [0, 1]" : "a number >= 0";
    const char* text = e->Attribute("value");
    if (!text) {
      problems.add(key, e->Row(), "missing attribute value (expected " + expected + ")");
      continue;
    }
    const auto v = parseNumber(text);
    if (!v || *v < 0 || (is_restitution && *v > 1)) {
      problems.add(key, e->Row(), "value: expected " + expected + ", got '" + std::string(text) + "'");
      continue;
    }
    *target = *v;
  }
  return values;
}

/// Name and tags from the sidecar YAML (keys `name` and `tags`, both optional; unknown keys are errors).
void readTagsSidecar(const std::string& path, ObjectSpec& spec) {
  std::vector<Diagnostic> diagnostics;
  auto root = detail::parseYamlFile(path, diagnostics);
  if (!root) throw InputError(diagnostics);
  detail::YamlReader r(path);
  try {
    if (!root->IsMap()) {
      r.error("", *root, "expected a mapping with the keys name and tags");
      throw InputError(r.diagnostics());
    }
    r.checkKeys(*root, "", {"name", "tags"});
    if (auto name = r.scalar<std::string>(*root, "", "name", false, "a string")) {
      if (name->empty())
        r.error("name", (*root)["name"], "expected a non-empty string");
      else
        spec.name = *name;
    }
    if (const YAML::Node tags = (*root)["tags"]) {
      if (!tags.IsSequence())
        r.error("tags", tags, "expected a list of strings");
      else
        for (std::size_t i = 0; i < tags.size(); ++i) {
          if (!tags[i].IsScalar() || tags[i].Scalar().empty())
            r.error("tags[" + std::to_string(i) + "]", tags[i], "expected a tag name");
          else
            spec.tags.push_back(tags[i].as<std::string>());
        }
    }
  } catch (const YAML::Exception& e) {
    r.diagnostics().push_back(detail::diagnosticOf(path, e));
  }
  if (!r.ok()) throw InputError(r.diagnostics());
}

/// Scales (per axis, as URDF's <mesh scale>) and then moves a mesh by `origin`. Normals follow the inverse
/// transpose; a mirroring scale flips the winding so that triangles stay counter-clockwise seen from outside.
void transformMesh(TriangleMesh& mesh, const Eigen::Vector3d& scale, const Eigen::Isometry3d& origin) {
  const Eigen::Matrix3d normal_map = origin.linear() * scale.cwiseInverse().asDiagonal();
  for (auto& v : mesh.vertices) v = origin * Eigen::Vector3d(scale.cwiseProduct(v));
  for (auto& n : mesh.normals) {
    const Eigen::Vector3d m = normal_map * n;
    n = m.norm() > 0 ? Eigen::Vector3d(m.normalized()) : Eigen::Vector3d::UnitZ();
  }
  if (scale.prod() < 0)
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

void addQuad(TriangleMesh& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
             const Eigen::Vector3d& d, const Eigen::Vector3d& normal) {
  const int base = static_cast<int>(m.vertices.size());
  for (const auto* p : {&a, &b, &c, &d}) {
    m.vertices.push_back(*p);
    m.normals.push_back(normal);
  }
  m.triangles.emplace_back(base, base + 1, base + 2);
  m.triangles.emplace_back(base, base + 2, base + 3);
}

/// A closed, outward-wound box centred at the origin; corners are exact.
TriangleMesh boxMesh(const Eigen::Vector3d& size) {
  TriangleMesh m;
  const Eigen::Vector3d h = 0.5 * size;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      // u, v span the face so that u x v points along the outward normal.
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      Eigen::Vector3d n = Eigen::Vector3d::Zero(), du = Eigen::Vector3d::Zero(), dv = Eigen::Vector3d::Zero();
      n[axis] = sign;
      du[u] = h[u];
      dv[v] = h[v];
      const Eigen::Vector3d c = sign * h[axis] * Eigen::Vector3d::Unit(axis);
      if (sign > 0)
        addQuad(m, c - du - dv, c + du - dv, c + du + dv, c - du + dv, n);
      else
        addQuad(m, c - du - dv, c - du + dv, c + du + dv, c + du - dv, n);
    }
  return m;
}

/// URDF's cylinder: along z, centred at the origin; a kCylinderSegments-gon prism with smooth sides.
TriangleMesh cylinderMesh(double radius, double length) {
  TriangleMesh m;
  const double z = 0.5 * length;
  const int n = kCylinderSegments;
  const auto ring = [&](int k) {
    const double a = 2 * kPi * k / n;
    return Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), 0);
  };
  for (int k = 0; k < n; ++k) {  // side: vertices 2k (bottom) and 2k + 1 (top)
    const Eigen::Vector3d p = ring(k);
    for (double h : {-z, z}) {
      m.vertices.emplace_back(p.x(), p.y(), h);
      m.normals.push_back(p.normalized());
    }
  }
  for (int k = 0; k < n; ++k) {
    const int a = 2 * k, b = 2 * ((k + 1) % n);
    m.triangles.emplace_back(a, b, b + 1);
    m.triangles.emplace_back(a, b + 1, a + 1);
  }
  for (int cap = 0; cap < 2; ++cap) {
    const double h = cap ? z : -z;
    const Eigen::Vector3d normal(0, 0, cap ? 1 : -1);
    const int centre = static_cast<int>(m.vertices.size());
    m.vertices.emplace_back(0, 0, h);
    m.normals.push_back(normal);
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d p = ring(k);
      m.vertices.emplace_back(p.x(), p.y(), h);
      m.normals.push_back(normal);
    }
    for (int k = 0; k < n; ++k) {
      const int a = centre + 1 + k, b = centre + 1 + (k + 1) % n;
      if (cap)
        m.triangles.emplace_back(centre, a, b);
      else
        m.triangles.emplace_back(centre, b, a);
    }
  }
  return m;
}

/// A latitude-longitude sphere centred at the origin, poles on z.
TriangleMesh sphereMesh(double radius) {
  TriangleMesh m;
  const int slices = kSphereSlices, stacks = kSphereStacks;
  for (int i = 0; i <= stacks; ++i) {
    const double polar = kPi * i / stacks;
    for (int j = 0; j <= slices; ++j) {
      const double azimuth = 2 * kPi * j / slices;
      const Eigen::Vector3d n(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth),
                              std::cos(polar));
      m.vertices.push_back(radius * n);
      m.normals.push_back(n);
    }
  }
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const int a = i * (slices + 1) + j, b = a + slices + 1;  // b is one stack further from the +z pole
      if (i > 0) m.triangles.emplace_back(a, b, a + 1);
      if (i < stacks - 1) m.triangles.emplace_back(a + 1, b, b + 1);
    }
  return m;
}

std::string geometryName(const Geometry& g) {
  switch (g.type) {
    case Geometry::Type::Box:
      return "box";
    case Geometry::Type::Cylinder:
      return "cylinder";
    case Geometry::Type::Sphere:
      return "sphere";
    case Geometry::Type::Mesh:
      return "mesh " + g.mesh_path;
  }
  return "geometry";
}

/// A tessellated primitive in the link frame.
TriangleMesh primitiveMesh(const Geometry& g) {
  TriangleMesh m;
  switch (g.type) {
    case Geometry::Type::Box:
      m = boxMesh(g.box_size);
      break;
    case Geometry::Type::Cylinder:
      m = cylinderMesh(g.radius, g.length);
      break;
    case Geometry::Type::Sphere:
      m = sphereMesh(g.radius);
      break;
    case Geometry::Type::Mesh:
      break;
  }
  transformMesh(m, Eigen::Vector3d::Ones(), g.origin);
  return m;
}

/// One geometry as a single triangle mesh in the link frame (a mesh file's meshes merged).
TriangleMesh geometryMesh(const Geometry& g, const std::string& source) {
  if (g.type != Geometry::Type::Mesh) {
    TriangleMesh m = primitiveMesh(g);
    m.source = source + " (" + geometryName(g) + ")";
    return m;
  }
  TriangleMesh m = loadMesh(g.mesh_path, 1.0);
  transformMesh(m, g.mesh_scale, g.origin);
  return m;
}

/// Appends `part` to `mesh`. Texture coordinates (and so the texture) survive only when every part has them.
void appendMesh(TriangleMesh& mesh, const TriangleMesh& part) {
  const bool first = mesh.vertices.empty();
  const bool texcoords =
      part.texcoords.size() == part.vertices.size() && (first || mesh.texcoords.size() == mesh.vertices.size());
  const int base = static_cast<int>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), part.vertices.begin(), part.vertices.end());
  mesh.normals.insert(mesh.normals.end(), part.normals.begin(), part.normals.end());
  for (const auto& t : part.triangles) mesh.triangles.emplace_back(t + Eigen::Vector3i::Constant(base));
  if (texcoords)
    mesh.texcoords.insert(mesh.texcoords.end(), part.texcoords.begin(), part.texcoords.end());
  else
    mesh.texcoords.clear();
  if (!mesh.material_color) mesh.material_color = part.material_color;
  if (mesh.texture_path.empty()) mesh.texture_path = part.texture_path;
  if (mesh.texcoords.empty()) mesh.texture_path.clear();
  if (first) mesh.source = part.source;
}

/// The convex hull of `part` with its vertices where the file has them: btConvexHullComputer rounds to a grid of
/// 1/10216 of the extent per axis (2.4 um on 25 mm), and every hull vertex is one of the input points.
ConvexPiece exactHull(const TriangleMesh& part) {
  ConvexPiece hull;
  for (const Eigen::Vector3d& rounded : convexHull(part)) {
    const Eigen::Vector3d* nearest = &part.vertices.front();
    for (const auto& v : part.vertices)
      if ((v - rounded).squaredNorm() < (*nearest - rounded).squaredNorm()) nearest = &v;
    if (std::find(hull.begin(), hull.end(), *nearest) == hull.end()) hull.push_back(*nearest);
  }
  if (hull.size() < 4) throw std::runtime_error(part.source + ": convex hull is degenerate (flat mesh)");
  return hull;
}

/// Whether a <visual>'s <material> gives a colour: its own <color>, or a robot-level <material> of that name with one.
bool visualHasColor(const TiXmlElement* robot, const TiXmlElement* visual) {
  const TiXmlElement* material = visual ? visual->FirstChildElement("material") : nullptr;
  if (!material) return false;
  if (material->FirstChildElement("color")) return true;
  const char* name = material->Attribute("name");
  if (!name) return false;
  for (const TiXmlElement* m : childElements(robot, "material"))
    if (m->Attribute("name") && std::string(m->Attribute("name")) == name && m->FirstChildElement("color")) return true;
  return false;
}

/// What is wrong with a geometry's numbers, or empty: every length finite and within kMaxLength (Bullet's hull
/// computation and the solver need sane magnitudes; urdfdom accepts "inf" and "1e300").
constexpr double kMaxLength = 100.0;  // m
std::string badNumbers(const Geometry& g) {
  const auto sane = [](const auto& v) { return v.allFinite() && v.cwiseAbs().maxCoeff() <= kMaxLength; };
  if (!sane(g.origin.translation())) return "<origin xyz>: expected finite values within +-100 m";
  if (!g.origin.linear().allFinite()) return "<origin rpy>: expected finite angles";
  if (!sane(g.box_size) || !sane(Eigen::Vector2d(g.radius, g.length)))
    return "size: expected finite lengths within 100 m";
  if (!sane(g.mesh_scale)) return "<mesh scale>: expected finite factors within 100";
  return "";
}

/// The text of the URDF file at `path`; an unreadable file or text that is not XML is raised at once.
std::string readUrdfText(const std::string& path, Problems& problems) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    problems.add("", 0, "cannot open the URDF file");
    problems.raise();
  }
  std::ostringstream text;
  text << in.rdbuf();

  if (const auto bad = detail::findXmlTextProblem(text.str())) {
    problems.add("", bad->line, "malformed XML: column " + std::to_string(bad->column) + ": " + bad->message);
    problems.raise();
  }
  return text.str();
}

/// The object's elements as TinyXML reads them: for the structure checks, and for the lines that problems name.
struct LinkXml {
  const TiXmlElement* robot = nullptr;
  const TiXmlElement* link = nullptr;
  const TiXmlElement* inertial = nullptr;  ///< null when the link has none
  std::vector<const TiXmlElement*> collisions, visuals;
  std::string key;  ///< "link '<name>'", how problems name the link

  /// The line of the k-th of `elements`, or the link's where there are fewer.
  int rowOf(const std::vector<const TiXmlElement*>& elements, size_t k) const {
    return k < elements.size() ? elements[k]->Row() : link->Row();
  }
};

/// Parses `text` into `doc` and checks its structure, with line numbers: one link, an <inertial>, at least one
/// <collision>. A file that is not one link's URDF is raised at once; a missing element is only added.
LinkXml readLinkXml(TiXmlDocument& doc, const std::string& text, Problems& problems) {
  LinkXml xml;
  doc.Parse(text.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) {
    problems.add("", doc.ErrorRow(), std::string("malformed XML: ") + doc.ErrorDesc());
    problems.raise();
  }
  xml.robot = doc.FirstChildElement("robot");
  if (!xml.robot) {
    problems.add("", 0, "expected a <robot> root element (a URDF file)");
    problems.raise();
  }
  const auto links = childElements(xml.robot, "link");
  if (links.size() != 1) {
    std::string names;
    for (const auto* l : links)
      names += std::string(names.empty() ? "" : ", ") + (l->Attribute("name") ? l->Attribute("name") : "?");
    problems.add("<robot>", xml.robot->Row(),
                 std::to_string(links.size()) + " links" + (names.empty() ? "" : " (" + names + ")") +
                     ", expected exactly one: an object is one rigid body (merge the links into one, or load the "
                     "file as the scene's robot)");
    problems.raise();
  }
  xml.link = links[0];
  xml.key = "link '" + std::string(xml.link->Attribute("name") ? xml.link->Attribute("name") : "") + "'";
  xml.inertial = xml.link->FirstChildElement("inertial");
  if (!xml.inertial)
    problems.add(xml.key, xml.link->Row(),
                 "missing <inertial> (expected <mass> and <inertia>: an object needs a mass; pybullet would make it "
                 "static)");
  xml.collisions = childElements(xml.link, "collision");
  if (xml.collisions.empty())
    problems.add(xml.key, xml.link->Row(), "missing <collision> (expected at least one: the object must collide)");
  xml.visuals = childElements(xml.link, "visual");
  return xml;
}

/// The file's values through urdfdom, as for robots: origins, inertial, geometry, mesh paths relative to the
/// URDF. A file urdfdom rejects is raised at once.
RobotModel parseUrdfValues(const std::string& text, const std::string& path, Problems& problems) {
  RobotModel model;
  try {
    model = RobotModel::parseUrdf(text, path);
  } catch (const std::exception& e) {
    std::string what = e.what();
    if (what.rfind(path + ": ", 0) == 0) what = what.substr(path.size() + 2);
    problems.add("", 0, what);
    problems.raise();
  }
  return model;
}

/// Adds what is wrong with the link's numbers: its geometries' (badNumbers), its inertial origin, a mass that
/// is not positive and finite, an inertia tensor that is not finite and positive definite.
void checkLinkNumbers(const Link& link, const LinkXml& xml, Problems& problems) {
  const Inertial& inertial = link.inertial;
  const Eigen::Matrix3d& I = inertial.inertia;
  for (const auto& [list, elements, tag] : {std::tuple{&link.visuals, &xml.visuals, " <visual>"},
                                            std::tuple{&link.collisions, &xml.collisions, " <collision>"}})
    for (size_t k = 0; k < list->size(); ++k)
      if (const std::string bad = badNumbers((*list)[k]); !bad.empty())
        problems.add(xml.key + tag, xml.rowOf(*elements, k), bad);
  if (xml.inertial &&
      (!inertial.origin.matrix().allFinite() || inertial.origin.translation().cwiseAbs().maxCoeff() > kMaxLength))
    problems.add(xml.key + " <inertial><origin>", xml.inertial->Row(), "expected finite values within +-100 m");
  if (!xml.inertial) {
    // Reported by readLinkXml.
  } else if (const TiXmlElement* mass_xml = xml.inertial->FirstChildElement("mass");
             !(inertial.mass > 0) || !std::isfinite(inertial.mass)) {
    problems.add(xml.key + " <inertial><mass>", mass_xml ? mass_xml->Row() : xml.inertial->Row(),
                 "value: expected a mass > 0 kg, got " + num(inertial.mass) + " (mass 0 is static in pybullet)");
  }
  const TiXmlElement* inertia_xml = xml.inertial ? xml.inertial->FirstChildElement("inertia") : nullptr;
  const int inertia_line = inertia_xml ? inertia_xml->Row() : 0;
  if (!xml.inertial) {
    // Reported by readLinkXml.
  } else if (!I.allFinite()) {
    problems.add(xml.key + " <inertial><inertia>", inertia_line, "expected finite entries");
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
    if (!(eig.eigenvalues().minCoeff() > 0)) {
      std::ostringstream s;
      s << "expected a positive definite tensor, got principal moments " << eig.eigenvalues().transpose()
        << " kg*m^2 (ixx " << num(I(0, 0)) << ", iyy " << num(I(1, 1)) << ", izz " << num(I(2, 2)) << ", ixy "
        << num(I(0, 1)) << ", ixz " << num(I(0, 2)) << ", iyz " << num(I(1, 2)) << ")";
      problems.add(xml.key + " <inertial><inertia>", inertia_line, s.str());
    }
  }
}

/// The object's spec from the file at `path`: its link, mass and contact values, its mesh files, and the name
/// and tags of its sidecar when there is one.
ObjectSpec urdfObjectSpec(const std::string& path, const Link& link, const ContactValues& contact) {
  ObjectSpec spec;
  spec.format = ObjectFormat::Urdf;
  spec.urdf_path = path;
  spec.urdf_link = link.name;
  spec.name = fs::path(path).stem().string();
  spec.mass = link.inertial.mass;
  spec.friction = contact.lateral_friction;
  spec.rolling_friction = contact.rolling_friction;
  spec.spinning_friction = contact.spinning_friction;
  spec.restitution = contact.restitution;
  spec.collision = CollisionModel::ConvexParts;
  for (const auto* list : {&link.visuals, &link.collisions})
    for (const Geometry& g : *list)
      if (g.type == Geometry::Type::Mesh && std::find(spec.urdf_mesh_paths.begin(), spec.urdf_mesh_paths.end(),
                                                      g.mesh_path) == spec.urdf_mesh_paths.end())
        spec.urdf_mesh_paths.push_back(g.mesh_path);
  for (const Geometry& g : link.visuals)
    if (g.type == Geometry::Type::Mesh) {
      spec.mesh_path = g.mesh_path;
      break;
    }
  if (const std::string sidecar = urdfTagsSidecarPath(path); detail::pathExists(sidecar)) {
    spec.tags_path = sidecar;
    readTagsSidecar(sidecar, spec);
  }
  return spec;
}

/// Visual: every <visual> (or, with none, every <collision>) merged into one mesh, in the body frame (`com`
/// subtracted). A <material> colour wins over the mesh file's own, as in pybullet; the first visual that has one
/// colours the object (and sets spec.color). Problems with the geometry are raised.
TriangleMesh visualMesh(const Link& link, const LinkXml& xml, const std::string& path, const Eigen::Vector3d& com,
                        ObjectSpec& spec, Problems& problems) {
  const bool draw_collisions = link.visuals.empty();
  const std::vector<Geometry>& drawn = draw_collisions ? link.collisions : link.visuals;
  TriangleMesh mesh;
  std::optional<Eigen::Vector3d> urdf_color;
  for (size_t k = 0; k < drawn.size(); ++k) {
    const std::string where = xml.key + (draw_collisions ? " <collision> " : " <visual> ") + std::to_string(k);
    try {
      appendMesh(mesh, geometryMesh(drawn[k], path + ": " + where));
    } catch (const std::exception& e) {
      problems.add(xml.key + (draw_collisions ? " <collision>" : " <visual>"),
                   xml.rowOf(draw_collisions ? xml.collisions : xml.visuals, k), e.what());
    }
    if (!draw_collisions && !urdf_color && k < xml.visuals.size() && visualHasColor(xml.robot, xml.visuals[k]))
      urdf_color = drawn[k].rgba.head<3>();
  }
  problems.raiseIfAny();
  if (mesh.triangles.empty()) {
    problems.add(xml.key, xml.link->Row(), "its geometry has no triangles to draw");
    problems.raise();
  }
  if (urdf_color) {
    spec.color = urdf_color->cwiseMax(0.0).cwiseMin(1.0);
    mesh.material_color = spec.color;
  }
  for (auto& v : mesh.vertices) v -= com;
  if (mesh.source.empty()) mesh.source = path;
  return mesh;
}

/// Collision: one convex hull per mesh of each collision mesh file (no decomposition), one per primitive, in the
/// body frame (`com` subtracted), appended to `pieces`. Problems with the geometry are added.
void addCollisionPieces(const Link& link, const LinkXml& xml, const std::string& path, const Eigen::Vector3d& com,
                        std::vector<ConvexPiece>& pieces, Problems& problems) {
  for (size_t k = 0; k < link.collisions.size(); ++k) {
    const Geometry& g = link.collisions[k];
    try {
      std::vector<TriangleMesh> parts;
      if (g.type == Geometry::Type::Mesh) {
        parts = loadMeshParts(g.mesh_path, 1.0);
        for (auto& part : parts) transformMesh(part, g.mesh_scale, g.origin);
      } else {
        parts.push_back(primitiveMesh(g));
        parts.back().source =
            path + ": " + xml.key + " <collision> " + std::to_string(k) + " (" + geometryName(g) + ")";
      }
      for (auto& part : parts) {
        for (auto& v : part.vertices) v -= com;
        pieces.push_back(exactHull(part));
      }
    } catch (const std::exception& e) {
      problems.add(xml.key + " <collision>", xml.rowOf(xml.collisions, k), e.what());
    }
  }
}

}  // namespace

bool isUrdfFile(const std::string& path) { return lowercase(fs::path(path).extension().string()) == ".urdf"; }

bool isTagsSidecar(const std::string& path) {
  const std::string name = lowercase(fs::path(path).filename().string());
  const std::string suffix = ".tags.yaml";
  return name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string urdfTagsSidecarPath(const std::string& urdf_path) {
  const fs::path p(urdf_path);
  return (p.parent_path() / (p.stem().string() + ".tags.yaml")).string();
}

ObjectAsset loadUrdfObjectAsset(const std::string& urdf_path) {
  const std::string path = fs::absolute(urdf_path).lexically_normal().string();
  Problems problems(path);
  const std::string text = readUrdfText(path, problems);
  TiXmlDocument doc;
  const LinkXml xml = readLinkXml(doc, text, problems);
  const ContactValues contact = readContact(xml.link, xml.key, problems);
  const RobotModel model = parseUrdfValues(text, path, problems);
  const Link& link = model.links.at(0);
  checkLinkNumbers(link, xml, problems);
  problems.raiseIfAny();

  ObjectAsset asset;
  asset.spec = urdfObjectSpec(path, link, contact);
  // Body frame: the link frame moved to the centre of mass. URDF's inertia is given in the <inertial> frame.
  const Inertial& inertial = link.inertial;
  const Eigen::Vector3d com = inertial.origin.translation();
  asset.mass = inertial.mass;
  asset.inertia = inertial.origin.linear() * inertial.inertia * inertial.origin.linear().transpose();
  asset.mesh_offset = com;
  asset.mesh = visualMesh(link, xml, path, com, asset.spec, problems);
  asset.extent = asset.mesh.bounds().sizes();
  addCollisionPieces(link, xml, path, com, asset.collision_pieces, problems);
  problems.raiseIfAny();
  for (const auto& piece : asset.collision_pieces) asset.collision_hulls.push_back(simplifiedHull(piece));
  return asset;
}

}  // namespace graspbench::sim
