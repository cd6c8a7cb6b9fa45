#pragma once
// Object assets: a mesh file plus a YAML file of physical properties beside it (docs/objects.md).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspbench/sim/mesh.hpp"

namespace graspbench::sim {

/// How an object collides: the hull of its mesh, an automatic decomposition of the mesh (HACD, cached), or
/// convex parts given by the asset's author in a separate collision mesh (one convex part per mesh in it).
enum class CollisionModel { ConvexHull, ConvexDecomposition, ConvexParts };

/// What an object's YAML file says.
struct ObjectSpec {
  std::string name;
  std::string yaml_path;                  ///< absolute path of the YAML file
  std::string mesh_path;                  ///< absolute path of the mesh, resolved relative to the YAML file
  double scale = 1.0;                     ///< mesh units -> metres
  std::optional<double> mass;             ///< kg; exactly one of mass and density is set
  std::optional<double> density;          ///< kg/m³
  double friction = 0.8;                  ///< Coulomb coefficient (Bullet multiplies it with the other body's)
  double rolling_friction = 0.0;
  double spinning_friction = 0.0;
  double restitution = 0.0;
  Eigen::Vector3d color{0.7, 0.7, 0.7};   ///< RGB in [0, 1], used when the mesh has no material colour
  CollisionModel collision = CollisionModel::ConvexHull;
  std::string collision_mesh_path;        ///< absolute; set exactly when collision is ConvexParts
  std::vector<std::string> tags;
};

/// Parses an object YAML file; throws InputError listing every problem (file, key, line).
ObjectSpec loadObjectSpec(const std::string& yaml_path);

/// An object ready to instantiate: mesh, mass properties and convex collision pieces, all expressed in the
/// object's body frame, whose origin is the centre of mass and whose axes are the mesh's axes.
struct ObjectAsset {
  ObjectSpec spec;
  TriangleMesh mesh;                      ///< vertices relative to the centre of mass
  Eigen::Vector3d mesh_offset = Eigen::Vector3d::Zero();  ///< centre of mass in the mesh file's coordinates
  double mass = 0;                        ///< kg
  double volume = 0;                      ///< m³
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the COM, body axes, kg·m²
  std::vector<ConvexPiece> collision_pieces;          ///< body frame
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();   ///< bounding-box size, m
  bool hasTag(const std::string& tag) const;
};

/// Loads the spec, its mesh and builds the collision pieces. Throws InputError/runtime_error naming the files.
/// A `convex_decomposition` object takes its pieces from, in order: the decomposition shipped beside its mesh
/// (shippedDecompositionPath) when that file's key matches the mesh bytes and options, the user's cache
/// folder, or HACD (seconds per mesh), whose result then goes into the cache.
ObjectAsset loadObjectAsset(const std::string& yaml_path);

/// `<mesh file>.hulls`: a decomposition shipped with the asset, so a fresh machine need not run HACD.
std::string shippedDecompositionPath(const ObjectSpec& spec);
/// Writes the asset's pieces to shippedDecompositionPath (atomically) for a `convex_decomposition` object and
/// returns true; returns false, writing nothing, for other collision models. Throws std::runtime_error on I/O.
bool writeShippedDecomposition(const ObjectAsset& asset);

}  // namespace graspbench::sim
