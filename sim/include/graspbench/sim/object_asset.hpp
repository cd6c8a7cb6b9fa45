#pragma once
// Object assets: a mesh file plus a YAML file of physical properties beside it, or a single-link URDF
// (docs/objects.md).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspbench/sim/mesh.hpp"

namespace graspbench::sim {

/// How an object collides: the hull of its mesh, an automatic decomposition of the mesh (HACD, cached), or
/// convex parts given by the asset's author (a YAML object's collision mesh, one convex part per mesh in it; a
/// URDF object's <collision> elements, one part per mesh group or primitive).
enum class CollisionModel { ConvexHull, ConvexDecomposition, ConvexParts };

/// Which kind of file describes an object.
enum class ObjectFormat { Yaml, Urdf };

/// What an object's YAML file (or URDF file, see loadUrdfObjectAsset) says.
struct ObjectSpec {
  ObjectFormat format = ObjectFormat::Yaml;
  std::string name;
  std::string yaml_path;          ///< absolute path of the YAML file; empty for a URDF object
  std::string mesh_path;          ///< absolute path of the mesh, resolved relative to the YAML file (URDF
                                  ///< object: its first visual mesh, empty when the visuals are primitives)
  double scale = 1.0;             ///< mesh units -> metres (URDF objects: 1, their scales are per mesh)
  std::optional<double> mass;     ///< kg; exactly one of mass and density is set
  std::optional<double> density;  ///< kg/m³
  double friction = 0.8;          ///< Coulomb coefficient (Bullet multiplies it with the other body's)
  double rolling_friction = 0.0;
  double spinning_friction = 0.0;
  double restitution = 0.0;
  Eigen::Vector3d color{0.7, 0.7, 0.7};  ///< RGB in [0, 1], used when the mesh has no material colour
  CollisionModel collision = CollisionModel::ConvexHull;
  std::string collision_mesh_path;  ///< absolute; set exactly when a YAML object's collision is ConvexParts
  std::vector<std::string> tags;

  // URDF objects only (format == Urdf).
  std::string urdf_path;                     ///< absolute path of the URDF file
  std::string urdf_link;                     ///< name of its one link
  std::string tags_path;                     ///< absolute path of its tags sidecar (urdfTagsSidecarPath), empty if none
  std::vector<std::string> urdf_mesh_paths;  ///< every mesh file its visuals and collisions name, in document
                                             ///< order (visuals first), without repeats

  /// The file that describes the object: yaml_path or urdf_path.
  const std::string& sourcePath() const { return format == ObjectFormat::Urdf ? urdf_path : yaml_path; }
};

/// Parses an object YAML file; throws InputError listing every problem (file, key, line).
ObjectSpec loadObjectSpec(const std::string& yaml_path);

/// An object ready to instantiate: mesh, mass properties and convex collision pieces, all expressed in the
/// object's body frame, whose origin is the centre of mass and whose axes are the mesh's axes.
struct ObjectAsset {
  ObjectSpec spec;
  TriangleMesh mesh;                                      ///< vertices relative to the centre of mass
  Eigen::Vector3d mesh_offset = Eigen::Vector3d::Zero();  ///< centre of mass in the mesh file's coordinates (URDF:
                                                          ///< in the link frame)
  double mass = 0;                                        ///< kg
  double volume = 0;  ///< m³ enclosed by the mesh (URDF objects: by the visual mesh, 0 if open)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the COM, body axes, kg·m²
  std::vector<ConvexPiece> collision_pieces;          ///< body frame
  /// What Bullet collides with: each piece through simplifiedHull (within kHullSimplificationTolerance of it).
  /// The pieces themselves stay exact for grasp planning, placement and heights.
  std::vector<ConvexPiece> collision_hulls;
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();  ///< bounding-box size, m
  bool hasTag(const std::string& tag) const;
};

/// Loads the spec, its mesh and builds the collision pieces. Throws InputError/runtime_error naming the files.
/// A path ending in `.urdf` (any case) is loaded with loadUrdfObjectAsset instead.
/// A `convex_decomposition` object takes its pieces from, in order: the decomposition shipped beside its mesh
/// (shippedDecompositionPath) when that file's key matches the mesh bytes and options, the user's cache
/// folder, or HACD (seconds per mesh), whose result then goes into the cache.
ObjectAsset loadObjectAsset(const std::string& yaml_path);

/// Whether `path` names a URDF file (extension `.urdf`, any case).
bool isUrdfFile(const std::string& path);
/// Whether `path` names a URDF object's tags sidecar (a file name ending in `.tags.yaml`): never an object itself.
bool isTagsSidecar(const std::string& path);
/// `<folder>/<stem>.tags.yaml` beside `<folder>/<stem>.urdf`: the sidecar holding that URDF object's tags.
std::string urdfTagsSidecarPath(const std::string& urdf_path);

/// Loads a single-link URDF object (the pybullet convention, docs/objects.md):
/// - mass, centre of mass and inertia from the link's <inertial> (mass > 0, inertia positive definite);
/// - friction from its <contact>: lateral_friction (default 0.5), rolling_friction, spinning_friction and
///   restitution (default 0), each a `value` attribute, read with TinyXML because urdfdom skips <contact>;
/// - the visual mesh from its <visual> elements (meshes with their per-axis scale, and tessellated boxes,
///   cylinders and spheres) with each one's <origin>; a link without visuals is drawn from its collisions;
/// - collision pieces from its <collision> elements: one convex hull per mesh in a mesh file (an OBJ's `o`/`g`
///   groups, as convex decomposition tools write them; no decomposition is run), and one per primitive;
/// - name and tags from the sidecar urdfTagsSidecarPath (keys `name`, `tags`) when it exists; else the name is the
///   URDF file's stem and there are no tags.
/// The body frame is the link frame moved to the centre of mass (axes unchanged); mesh_offset is the centre of
/// mass in the link frame. Throws InputError naming the file, the element (line when known) and what was expected
/// (e.g. a URDF with several links, a missing <inertial>, mass <= 0, a friction < 0, no <collision>).
ObjectAsset loadUrdfObjectAsset(const std::string& urdf_path);

/// `<mesh file>.hulls`: a decomposition shipped with the asset, so a fresh machine need not run HACD.
std::string shippedDecompositionPath(const ObjectSpec& spec);
/// Writes the asset's pieces to shippedDecompositionPath (atomically) for a `convex_decomposition` object and
/// returns true; returns false, writing nothing, for other collision models. Throws std::runtime_error on I/O.
bool writeShippedDecomposition(const ObjectAsset& asset);

}  // namespace graspbench::sim
