#include "graspbench/sim/object_asset.hpp"

#include <algorithm>
#include <filesystem>

#include "yaml_reader.hpp"

namespace graspbench::sim {
namespace fs = std::filesystem;
using detail::YamlReader;

ObjectSpec loadObjectSpec(const std::string& yaml_path) {
  std::vector<Diagnostic> diagnostics;
  auto root = detail::parseYamlFile(yaml_path, diagnostics);
  if (!root) throw InputError(diagnostics);
  YamlReader r(yaml_path);
  ObjectSpec spec;
  spec.yaml_path = fs::absolute(yaml_path).lexically_normal().string();
  if (!root->IsMap()) {
    r.error("", *root, "expected a mapping of object properties");
    throw InputError(r.diagnostics());
  }
  r.checkKeys(*root, "", {"name", "mesh", "scale", "mass", "density", "friction", "rolling_friction",
                          "spinning_friction", "restitution", "color", "collision", "tags"});
  spec.name = r.scalar<std::string>(*root, "", "name", false, "a string").value_or(fs::path(yaml_path).stem().string());
  if (auto mesh = r.scalar<std::string>(*root, "", "mesh", true, "a mesh file path")) {
    fs::path p = fs::path(yaml_path).parent_path() / *mesh;
    spec.mesh_path = fs::absolute(p).lexically_normal().string();
    if (!fs::exists(spec.mesh_path)) r.error("mesh", (*root)["mesh"], "mesh file not found: " + spec.mesh_path);
  }
  spec.scale = r.number(*root, "", "scale", 1.0, false, 0.0, true);
  if ((*root)["mass"]) spec.mass = r.number(*root, "", "mass", 0.0, false, 0.0, true);
  if ((*root)["density"]) spec.density = r.number(*root, "", "density", 0.0, false, 0.0, true);
  if ((*root)["mass"] && (*root)["density"]) r.error("mass", (*root)["density"], "give either mass or density, not both");
  if (!(*root)["mass"] && !(*root)["density"]) r.error("mass", *root, "missing: give mass (kg) or density (kg/m^3)");
  spec.friction = r.number(*root, "", "friction", spec.friction, false, 0.0, false);
  spec.rolling_friction = r.number(*root, "", "rolling_friction", 0.0, false, 0.0);
  spec.spinning_friction = r.number(*root, "", "spinning_friction", 0.0, false, 0.0);
  spec.restitution = r.number(*root, "", "restitution", 0.0, false, 0.0, false, 1.0);
  spec.color = r.vector<3>(*root, "", "color", spec.color);
  if (spec.color.minCoeff() < 0 || spec.color.maxCoeff() > 1)
    r.error("color", (*root)["color"], "expected RGB components in [0, 1]");
  if (auto c = r.scalar<std::string>(*root, "", "collision", false, "convex_hull or convex_decomposition")) {
    if (*c == "convex_hull") spec.collision = CollisionModel::ConvexHull;
    else if (*c == "convex_decomposition") spec.collision = CollisionModel::ConvexDecomposition;
    else r.error("collision", (*root)["collision"], "expected convex_hull or convex_decomposition, got '" + *c + "'");
  }
  if (const YAML::Node tags = (*root)["tags"]) {
    if (!tags.IsSequence()) r.error("tags", tags, "expected a list of strings");
    else
      for (const auto& t : tags) spec.tags.push_back(t.as<std::string>());
  }
  // A negative mass (or any invalid value) has been reported above; the mass may not be left unset.
  if ((*root)["mass"] && spec.mass && *spec.mass <= 0) spec.mass.reset();
  if (!r.ok()) throw InputError(r.diagnostics());
  return spec;
}

bool ObjectAsset::hasTag(const std::string& tag) const {
  return std::find(spec.tags.begin(), spec.tags.end(), tag) != spec.tags.end();
}

ObjectAsset loadObjectAsset(const std::string& yaml_path) {
  ObjectAsset asset;
  asset.spec = loadObjectSpec(yaml_path);
  TriangleMesh mesh = loadMesh(asset.spec.mesh_path, asset.spec.scale);
  const MassProperties props = computeMassProperties(mesh);
  asset.volume = props.volume;
  asset.mass = asset.spec.mass ? *asset.spec.mass : *asset.spec.density * props.volume;
  asset.inertia = asset.mass * props.inertia_per_mass;
  asset.mesh_offset = props.center_of_mass;
  for (auto& v : mesh.vertices) v -= props.center_of_mass;
  asset.extent = mesh.bounds().sizes();
  if (asset.spec.collision == CollisionModel::ConvexDecomposition) asset.collision_pieces = convexDecomposition(mesh);
  else asset.collision_pieces = {convexHull(mesh)};
  if (!asset.spec.mesh_path.empty() && !mesh.material_color) mesh.material_color = asset.spec.color;
  asset.mesh = std::move(mesh);
  return asset;
}

}  // namespace graspbench::sim
