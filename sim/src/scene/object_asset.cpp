#include "graspbench/sim/object_asset.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "graspbench/common/atomic_file.hpp"
#include "graspbench/common/fnv1a.hpp"
#include "yaml_reader.hpp"

namespace graspbench::sim {
namespace fs = std::filesystem;
using detail::YamlReader;

namespace {

ObjectSpec parseObjectSpec(const std::string& yaml_path) {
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
  r.checkKeys(*root, "",
              {"name", "mesh", "scale", "mass", "density", "friction", "rolling_friction", "spinning_friction",
               "restitution", "color", "collision", "collision_mesh", "tags"});
  spec.name = r.scalar<std::string>(*root, "", "name", false, "a string").value_or(fs::path(yaml_path).stem().string());
  if (auto mesh = r.scalar<std::string>(*root, "", "mesh", true, "a mesh file path")) {
    fs::path p = fs::path(yaml_path).parent_path() / *mesh;
    spec.mesh_path = fs::absolute(p).lexically_normal().string();
    if (!detail::pathExists(spec.mesh_path)) r.error("mesh", (*root)["mesh"], "mesh file not found: " + spec.mesh_path);
  }
  spec.scale = r.number(*root, "", "scale", 1.0, false, 0.0, true);
  if ((*root)["mass"]) spec.mass = r.number(*root, "", "mass", 0.0, false, 0.0, true);
  if ((*root)["density"]) spec.density = r.number(*root, "", "density", 0.0, false, 0.0, true);
  if ((*root)["mass"] && (*root)["density"])
    r.error("mass", (*root)["density"], "give either mass or density, not both");
  if (!(*root)["mass"] && !(*root)["density"]) r.error("mass", *root, "missing: give mass (kg) or density (kg/m^3)");
  spec.friction = r.number(*root, "", "friction", spec.friction, false, 0.0, false);
  spec.rolling_friction = r.number(*root, "", "rolling_friction", 0.0, false, 0.0);
  spec.spinning_friction = r.number(*root, "", "spinning_friction", 0.0, false, 0.0);
  spec.restitution = r.number(*root, "", "restitution", 0.0, false, 0.0, false, 1.0);
  spec.color = r.vector<3>(*root, "", "color", spec.color);
  if (spec.color.minCoeff() < 0 || spec.color.maxCoeff() > 1)
    r.error("color", (*root)["color"], "expected RGB components in [0, 1]");
  const std::string collision_models = "convex_hull, convex_decomposition or convex_parts";
  if (auto c = r.scalar<std::string>(*root, "", "collision", false, collision_models.c_str())) {
    if (*c == "convex_hull")
      spec.collision = CollisionModel::ConvexHull;
    else if (*c == "convex_decomposition")
      spec.collision = CollisionModel::ConvexDecomposition;
    else if (*c == "convex_parts")
      spec.collision = CollisionModel::ConvexParts;
    else
      r.error("collision", (*root)["collision"], "expected " + collision_models + ", got '" + *c + "'");
  }
  if (auto file = r.scalar<std::string>(*root, "", "collision_mesh", false, "a mesh file path")) {
    if (spec.collision != CollisionModel::ConvexParts) {
      r.error("collision_mesh", (*root)["collision_mesh"], "only used with collision: convex_parts");
    } else {
      spec.collision_mesh_path = fs::absolute(fs::path(yaml_path).parent_path() / *file).lexically_normal().string();
      if (!detail::pathExists(spec.collision_mesh_path))
        r.error("collision_mesh", (*root)["collision_mesh"],
                "collision mesh file not found: " + spec.collision_mesh_path);
    }
  } else if (spec.collision == CollisionModel::ConvexParts) {
    r.error("collision_mesh", (*root)["collision"],
            "missing: collision: convex_parts needs collision_mesh, a file "
            "whose meshes are the convex parts");
  }
  if (const YAML::Node tags = (*root)["tags"]) {
    if (!tags.IsSequence())
      r.error("tags", tags, "expected a list of strings");
    else
      for (std::size_t i = 0; i < tags.size(); ++i) {
        if (!tags[i].IsScalar())
          r.error("tags[" + std::to_string(i) + "]", tags[i], "expected a tag name");
        else
          spec.tags.push_back(tags[i].as<std::string>());
      }
  }
  // A negative mass (or any invalid value) has been reported above; the mass may not be left unset.
  if ((*root)["mass"] && spec.mass && *spec.mass <= 0) spec.mass.reset();
  if (!r.ok()) throw InputError(r.diagnostics());
  return spec;
}

}  // namespace

ObjectSpec loadObjectSpec(const std::string& yaml_path) {
  try {
    return parseObjectSpec(yaml_path);
  } catch (const YAML::Exception& e) {
    throw InputError({detail::diagnosticOf(yaml_path, e)});
  }
}

namespace {

/// Where convex decompositions are cached: $GRASPBENCH_CACHE_DIR, else $XDG_CACHE_HOME/graspbench, else
/// ~/.cache/graspbench. HACD takes seconds per concave mesh; every process that loads a scene would pay it.
std::optional<fs::path> cacheDirectory() {
  if (const char* dir = std::getenv("GRASPBENCH_CACHE_DIR"); dir && *dir) return fs::path(dir);
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "graspbench";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache" / "graspbench";
  return std::nullopt;
}

/// FNV-1a over the mesh file's bytes and everything else the decomposition depends on.
std::string decompositionKey(const ObjectSpec& spec, const DecompositionOptions& o) {
  Fnv1a64 h;
  std::ifstream in(spec.mesh_path, std::ios::binary);
  h.add(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
  const int version = 1;
  h.addValue(version)
      .addValue(spec.scale)
      .addValue(o.min_clusters)
      .addValue(o.concavity)
      .addValue(o.max_vertices_per_hull);
  return h.hex();
}

std::optional<std::vector<ConvexPiece>> readPieces(std::istream& in) {
  std::string magic;
  size_t count = 0;
  if (!(in >> magic >> count) || magic != "graspbench-hulls-v1" || count == 0 || count > 100000) return std::nullopt;
  std::vector<ConvexPiece> pieces(count);
  for (auto& piece : pieces) {
    size_t n = 0;
    if (!(in >> n) || n < 4 || n > 100000) return std::nullopt;
    piece.resize(n);
    for (auto& v : piece)
      if (!(in >> v.x() >> v.y() >> v.z()) || !v.allFinite()) return std::nullopt;
  }
  return pieces;
}

std::optional<std::vector<ConvexPiece>> readPieces(const fs::path& file) {
  std::ifstream in(file);
  return readPieces(in);
}

/// The pieces in the cache's text format (exact round trip of every coordinate).
std::string piecesText(const std::vector<ConvexPiece>& pieces) {
  std::ostringstream text;
  text << "graspbench-hulls-v1 " << pieces.size() << "\n";
  char buf[96];
  for (const auto& piece : pieces) {
    text << piece.size() << "\n";
    for (const auto& v : piece) {
      std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", v.x(), v.y(), v.z());
      text << buf;
    }
  }
  return text.str();
}

void writePieces(const fs::path& file, const std::vector<ConvexPiece>& pieces) {
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  if (ec) return;  // no cache, not an error
  try {
    writeFileAtomically(file, piecesText(pieces));  // parallel loaders never see half a file
  } catch (const std::exception&) {
    // No cache, not an error: the decomposition is recomputed next time.
  }
}

/// The decomposition shipped beside the mesh (`<mesh file>.hulls`, docs/objects.md) when its key line says it
/// was made from these mesh bytes with these options; otherwise nothing (a stale file is ignored, not an error).
std::optional<std::vector<ConvexPiece>> shippedPieces(const ObjectSpec& spec, const std::string& key) {
  std::ifstream in(shippedDecompositionPath(spec));
  std::string word, found;
  if (!(in >> word >> found) || word != "key" || found != key) return std::nullopt;
  return readPieces(in);
}

std::vector<ConvexPiece> cachedDecomposition(const ObjectSpec& spec, const TriangleMesh& mesh) {
  const DecompositionOptions options;
  const std::string key = decompositionKey(spec, options);
  if (auto pieces = shippedPieces(spec, key)) return *pieces;
  const auto dir = cacheDirectory();
  fs::path file;
  if (dir) {
    file = *dir / ("hacd-" + key + ".txt");
    if (auto pieces = readPieces(file)) return *pieces;
  }
  auto pieces = convexDecomposition(mesh, options);
  if (dir) writePieces(file, pieces);
  return pieces;
}

/// The hulls of the collision mesh's meshes, in the body frame. `mesh` is already in the body frame; a part
/// reaching well past its bounds means the collision file does not belong to the mesh (units, offset).
std::vector<ConvexPiece> authoredParts(const ObjectSpec& spec, const TriangleMesh& mesh, const Eigen::Vector3d& com) {
  const Eigen::AlignedBox3d bounds = mesh.bounds();
  const double tolerance = std::max(0.002, 0.02 * bounds.sizes().maxCoeff());
  std::vector<ConvexPiece> pieces;
  for (TriangleMesh& part : loadMeshParts(spec.collision_mesh_path, spec.scale)) {
    for (auto& v : part.vertices) v -= com;
    ConvexPiece hull = convexHull(part);
    for (const auto& v : hull) {
      const double outside = (bounds.min() - v).cwiseMax(v - bounds.max()).maxCoeff();
      if (outside > tolerance) {
        std::ostringstream msg;
        msg << part.source << ": collision part " << pieces.size() << " reaches " << outside * 1e3
            << " mm outside the bounding box of " << spec.mesh_path << " (tolerance " << tolerance * 1e3
            << " mm); the collision mesh must share the mesh's units and origin";
        throw std::runtime_error(msg.str());
      }
    }
    pieces.push_back(std::move(hull));
  }
  return pieces;
}

}  // namespace

std::string shippedDecompositionPath(const ObjectSpec& spec) { return spec.mesh_path + ".hulls"; }

bool writeShippedDecomposition(const ObjectAsset& asset) {
  if (asset.spec.collision != CollisionModel::ConvexDecomposition) return false;
  writeFileAtomically(
      shippedDecompositionPath(asset.spec),
      "key " + decompositionKey(asset.spec, DecompositionOptions{}) + "\n" + piecesText(asset.collision_pieces));
  return true;
}

bool ObjectAsset::hasTag(const std::string& tag) const {
  return std::find(spec.tags.begin(), spec.tags.end(), tag) != spec.tags.end();
}

ObjectAsset loadObjectAsset(const std::string& yaml_path) {
  if (isUrdfFile(yaml_path)) return loadUrdfObjectAsset(yaml_path);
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
  switch (asset.spec.collision) {
    case CollisionModel::ConvexDecomposition:
      asset.collision_pieces = cachedDecomposition(asset.spec, mesh);
      break;
    case CollisionModel::ConvexParts:
      asset.collision_pieces = authoredParts(asset.spec, mesh, props.center_of_mass);
      break;
    case CollisionModel::ConvexHull:
      asset.collision_pieces = {convexHull(mesh)};
      break;
  }
  for (const auto& piece : asset.collision_pieces) asset.collision_hulls.push_back(simplifiedHull(piece));
  if (!asset.spec.mesh_path.empty() && !mesh.material_color) mesh.material_color = asset.spec.color;
  asset.mesh = std::move(mesh);
  return asset;
}

}  // namespace graspbench::sim
