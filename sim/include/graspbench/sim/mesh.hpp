#pragma once
// Triangle meshes loaded from files (any format assimp reads), their mass properties and collision hulls.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace graspbench::sim {

/// A triangle mesh in metres. All sub-meshes of a file are merged, node transforms baked in.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3d> normals;           ///< per vertex; same size as vertices
  std::vector<Eigen::Vector2f> texcoords;         ///< per vertex, or empty
  std::vector<Eigen::Vector3i> triangles;         ///< vertex indices, counter-clockwise seen from outside
  std::optional<Eigen::Vector3d> material_color;  ///< the file's diffuse colour, when it has one
  std::string texture_path;                       ///< absolute path of the diffuse texture, or empty
  std::string source;                             ///< file it came from (for messages)

  Eigen::AlignedBox3d bounds() const;
};

/// Loads `path` with assimp and multiplies coordinates by `scale`.
/// Throws std::runtime_error "<path>: <problem>" when the file is missing, unreadable, has no triangles,
/// or has a non-finite vertex.
TriangleMesh loadMesh(const std::string& path, double scale = 1.0);

/// Loads every mesh of a file as its own TriangleMesh (an OBJ's `o`/`g` groups, the meshes of a glTF or
/// Collada scene), node transforms applied, in the file's node order. Same errors as loadMesh.
std::vector<TriangleMesh> loadMeshParts(const std::string& path, double scale = 1.0);

/// Volume, centre of mass and inertia of a closed mesh of uniform density (signed tetrahedra, so
/// concave meshes are exact). A mesh wound inside-out is accepted and flipped.
struct MassProperties {
  double volume = 0;  ///< m³
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_per_mass = Eigen::Matrix3d::Zero();  ///< about the COM, mesh axes, divided by mass (m²)
};
/// Throws std::runtime_error naming the mesh when its volume is below 1e-9 m³ (flat or open meshes).
MassProperties computeMassProperties(const TriangleMesh& mesh);

/// A convex piece as a point set (its hull vertices).
using ConvexPiece = std::vector<Eigen::Vector3d>;

/// Vertices of the convex hull of the mesh (Bullet's btConvexHullComputer).
ConvexPiece convexHull(const TriangleMesh& mesh);

/// Bullet keeps a hull's colliding surface this far outside its vertices (TrialWorld sets it on every object
/// hull; Bullet's default of 4 cm would make small objects float).
inline constexpr double kObjectCollisionMargin = 1e-3;  // m
/// How far a simplified hull may fall inside the exact one: the margin, so that the simplified hull with its
/// margin still covers the exact hull, and an object never collides as smaller than it is.
inline constexpr double kHullSimplificationTolerance = kObjectCollisionMargin;  // m

/// A subset of `piece`'s vertices whose hull leaves no vertex of `piece` more than `tolerance` outside any of its
/// faces' planes. Greedy: from the extreme points along the axes, each round adds, for every face some vertex lies
/// more than `tolerance` above, the one farthest above it (as quickhull picks). The hull shrinks by at most about
/// `tolerance` and never grows. A piece with 8 vertices or fewer, or a flat one, comes back unchanged.
/// Why: Bullet's support-point search visits every vertex of a hull, every GJK iteration (a turned ball has 922).
ConvexPiece simplifiedHull(const ConvexPiece& piece, double tolerance = kHullSimplificationTolerance);

/// Options for approximate convex decomposition with HACD.
struct DecompositionOptions {
  int min_clusters = 2;  ///< HACD stops merging below this many pieces
  double concavity =
      0.01;  ///< allowed concavity per piece, fraction of the mesh's size (looser: fewer pieces, faster contacts)
  int max_vertices_per_hull = 64;
};
/// Convex pieces covering the mesh (HACD from Bullet's extras). Falls back to the single hull when HACD
/// returns nothing usable, with a warning on stderr.
std::vector<ConvexPiece> convexDecomposition(const TriangleMesh& mesh, const DecompositionOptions& options = {});

}  // namespace graspbench::sim
