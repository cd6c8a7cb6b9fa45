#include "graspbench/sim/mesh.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <HACD/hacdHACD.h>
#include <LinearMath/btConvexHullComputer.h>

namespace graspbench::sim {
namespace fs = std::filesystem;

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

namespace {

/// Reads `path` with assimp; `flags` on top of triangulation and vertex welding.
const aiScene* readScene(Assimp::Importer& importer, const std::string& path, double scale, unsigned flags) {
  if (!fs::exists(path)) throw std::runtime_error(path + ": mesh file not found");
  if (!(scale > 0) || !std::isfinite(scale))
    throw std::runtime_error(path + ": scale must be a finite number > 0, got " + std::to_string(scale));
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                     aiProcess_GenSmoothNormals | aiProcess_SortByPType | flags);
  if (!scene || !scene->mRootNode) throw std::runtime_error(path + ": cannot read mesh: " + importer.GetErrorString());
  return scene;
}

/// Appends sub-mesh `m` of the scene to `mesh`, its vertices mapped through `transform` and scaled.
void appendSubMesh(const aiScene* scene, unsigned m, const aiMatrix4x4& transform, double scale,
                   const std::string& path, TriangleMesh& mesh) {
  const aiMesh* sub = scene->mMeshes[m];
  if (!(sub->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) return;
  aiMatrix3x3 normal_transform(transform);
  normal_transform.Inverse().Transpose();
  const int base = static_cast<int>(mesh.vertices.size());
  for (unsigned i = 0; i < sub->mNumVertices; ++i) {
    const aiVector3D p = transform * sub->mVertices[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw std::runtime_error(path + ": vertex " + std::to_string(i) + " of mesh " + std::to_string(m) +
                               " is not finite (NaN or infinity)");
    mesh.vertices.emplace_back(scale * p.x, scale * p.y, scale * p.z);
    if (sub->HasNormals()) {
      const aiVector3D q = normal_transform * sub->mNormals[i];
      Eigen::Vector3d n(q.x, q.y, q.z);
      mesh.normals.push_back(n.allFinite() && n.norm() > 0 ? n.normalized() : Eigen::Vector3d::UnitZ());
    } else {
      mesh.normals.push_back(Eigen::Vector3d::UnitZ());
    }
    if (sub->HasTextureCoords(0)) mesh.texcoords.emplace_back(sub->mTextureCoords[0][i].x, sub->mTextureCoords[0][i].y);
  }
  for (unsigned f = 0; f < sub->mNumFaces; ++f) {
    const aiFace& face = sub->mFaces[f];
    if (face.mNumIndices != 3) continue;
    mesh.triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]);
  }
  if (sub->mMaterialIndex < scene->mNumMaterials) {
    const aiMaterial* material = scene->mMaterials[sub->mMaterialIndex];
    aiColor3D diffuse;
    aiString material_name;
    material->Get(AI_MATKEY_NAME, material_name);
    // assimp invents a default material for files without one (unnamed for PLY); that is not the file's colour.
    const bool invented = material_name.length == 0 || std::string(material_name.C_Str()) == AI_DEFAULT_MATERIAL_NAME;
    if (!invented && !mesh.material_color && material->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS)
      mesh.material_color = Eigen::Vector3d(diffuse.r, diffuse.g, diffuse.b);
    aiString texture;
    if (mesh.texture_path.empty() && material->GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS) {
      fs::path tex = fs::path(path).parent_path() / texture.C_Str();
      if (fs::exists(tex)) mesh.texture_path = fs::absolute(tex).string();
    }
  }
}

void finishMesh(TriangleMesh& mesh, const std::string& what) {
  // Texture coordinates are kept only when every vertex has them.
  if (mesh.texcoords.size() != mesh.vertices.size()) mesh.texcoords.clear();
  if (mesh.triangles.empty()) throw std::runtime_error(what + " has no triangles");
}

/// Depth-first over the node graph, so every mesh gets its node's accumulated transform.
void collectParts(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, double scale,
                  const std::string& path, std::vector<TriangleMesh>& parts) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    TriangleMesh part;
    part.source = path + " (mesh '" + std::string(scene->mMeshes[node->mMeshes[k]]->mName.C_Str()) + "')";
    appendSubMesh(scene, node->mMeshes[k], transform, scale, path, part);
    if (part.triangles.empty()) continue;  // points or lines only
    finishMesh(part, part.source);
    parts.push_back(std::move(part));
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    collectParts(scene, node->mChildren[c], transform, scale, path, parts);
}

}  // namespace

TriangleMesh loadMesh(const std::string& path, double scale) {
  Assimp::Importer importer;
  const aiScene* scene = readScene(importer, path, scale, aiProcess_PreTransformVertices);
  TriangleMesh mesh;
  mesh.source = path;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) appendSubMesh(scene, m, aiMatrix4x4(), scale, path, mesh);
  finishMesh(mesh, path + ": mesh");
  return mesh;
}

std::vector<TriangleMesh> loadMeshParts(const std::string& path, double scale) {
  Assimp::Importer importer;
  // No PreTransformVertices here: it merges meshes that share a material, and each mesh is one part.
  const aiScene* scene = readScene(importer, path, scale, 0);
  std::vector<TriangleMesh> parts;
  collectParts(scene, scene->mRootNode, aiMatrix4x4(), scale, path, parts);
  if (parts.empty()) throw std::runtime_error(path + ": mesh has no triangles");
  return parts;
}

MassProperties computeMassProperties(const TriangleMesh& mesh) {
  // Signed tetrahedra from the origin: volume, first and second moments (exact for closed meshes).
  double volume = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // ∫ x xᵀ dV
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const double v = a.dot(b.cross(c)) / 6.0;
    volume += v;
    first += v * (a + b + c) / 4.0;
    // ∫_tet x xᵀ = v/20 (Σ_i x_i x_iᵀ + (Σ x_i)(Σ x_i)ᵀ), with the fourth vertex at the origin.
    const Eigen::Vector3d s = a + b + c;
    second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (volume < 0) {  // wound inside-out: every moment flips sign together
    volume = -volume;
    first = -first;
    second = -second;
  }
  if (volume < 1e-9)
    throw std::runtime_error(mesh.source + ": mesh encloses no volume (" + std::to_string(volume) +
                             " m^3); it must be a closed surface");
  MassProperties props;
  props.volume = volume;
  props.center_of_mass = first / volume;
  const Eigen::Matrix3d second_com = second / volume - props.center_of_mass * props.center_of_mass.transpose();
  props.inertia_per_mass = second_com.trace() * Eigen::Matrix3d::Identity() - second_com;
  return props;
}

ConvexPiece convexHull(const TriangleMesh& mesh) {
  std::vector<double> coords;
  coords.reserve(mesh.vertices.size() * 3);
  for (const auto& v : mesh.vertices) coords.insert(coords.end(), {v.x(), v.y(), v.z()});
  btConvexHullComputer hull;
  hull.compute(coords.data(), 3 * sizeof(double), static_cast<int>(mesh.vertices.size()), 0, 0);
  ConvexPiece piece;
  for (int i = 0; i < hull.vertices.size(); ++i)
    piece.emplace_back(hull.vertices[i].x(), hull.vertices[i].y(), hull.vertices[i].z());
  if (piece.size() < 4) throw std::runtime_error(mesh.source + ": convex hull is degenerate (flat mesh)");
  return piece;
}

ConvexPiece simplifiedHull(const ConvexPiece& piece, double tolerance) {
  if (piece.size() <= 8) return piece;
  std::vector<char> chosen(piece.size(), 0);
  std::vector<size_t> selected;
  auto choose = [&](size_t i) {
    if (!chosen[i]) chosen[i] = 1, selected.push_back(i);
  };
  for (int axis = 0; axis < 3; ++axis) {
    size_t lo = 0, hi = 0;
    for (size_t i = 1; i < piece.size(); ++i) {
      if (piece[i][axis] < piece[lo][axis]) lo = i;
      if (piece[i][axis] > piece[hi][axis]) hi = i;
    }
    choose(lo), choose(hi);
  }
  for (;;) {  // each round adds a vertex or ends
    std::vector<double> coords;
    coords.reserve(3 * selected.size());
    for (size_t i : selected) coords.insert(coords.end(), {piece[i].x(), piece[i].y(), piece[i].z()});
    btConvexHullComputer hull;
    hull.compute(coords.data(), 3 * sizeof(double), static_cast<int>(selected.size()), 0, 0);
    if (hull.faces.size() < 4) return piece;  // flat so far: keep the exact piece
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int i = 0; i < hull.vertices.size(); ++i)
      centre += Eigen::Vector3d(hull.vertices[i].x(), hull.vertices[i].y(), hull.vertices[i].z());
    centre /= hull.vertices.size();
    std::vector<Eigen::Vector3d> normals, origins;
    for (int f = 0; f < hull.faces.size(); ++f) {
      const btConvexHullComputer::Edge* e = &hull.edges[hull.faces[f]];
      const btVector3& a = hull.vertices[e->getSourceVertex()];
      e = e->getNextEdgeOfFace();
      const btVector3& b = hull.vertices[e->getSourceVertex()];
      const btVector3& c = hull.vertices[e->getNextEdgeOfFace()->getSourceVertex()];
      const Eigen::Vector3d pa(a.x(), a.y(), a.z()), pb(b.x(), b.y(), b.z()), pc(c.x(), c.y(), c.z());
      Eigen::Vector3d n = (pb - pa).cross(pc - pa);
      if (n.norm() < 1e-15) continue;
      n.normalize();
      if (n.dot(pa - centre) < 0) n = -n;
      normals.push_back(n), origins.push_back(pa);
    }
    // Each face's farthest vertex above it, among those more than `tolerance` above.
    std::vector<double> best(normals.size(), tolerance);
    std::vector<size_t> farthest(normals.size(), piece.size());
    for (size_t i = 0; i < piece.size(); ++i) {
      if (chosen[i]) continue;
      for (size_t f = 0; f < normals.size(); ++f) {
        const double d = normals[f].dot(piece[i] - origins[f]);
        if (d > best[f]) best[f] = d, farthest[f] = i;
      }
    }
    const size_t before = selected.size();
    for (size_t i : farthest)
      if (i < piece.size()) choose(i);
    if (selected.size() == before) break;
  }
  ConvexPiece out;
  out.reserve(selected.size());
  for (size_t i = 0; i < piece.size(); ++i)
    if (chosen[i]) out.push_back(piece[i]);  // the piece's own order, so results do not depend on the rounds
  return out;
}

std::vector<ConvexPiece> convexDecomposition(const TriangleMesh& mesh, const DecompositionOptions& options) {
  std::vector<HACD::Vec3<HACD::Real>> points;
  points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<HACD::Vec3<long>> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);

  HACD::HACD hacd;
  hacd.SetPoints(points.data());
  hacd.SetNPoints(points.size());
  hacd.SetTriangles(triangles.data());
  hacd.SetNTriangles(triangles.size());
  hacd.SetCompacityWeight(0.1);
  hacd.SetVolumeWeight(0.0);
  hacd.SetNClusters(static_cast<size_t>(options.min_clusters));
  hacd.SetNVerticesPerCH(static_cast<size_t>(options.max_vertices_per_hull));
  // HACD normalises coordinates to a 0..1000 box internally; concavity is in those units.
  hacd.SetConcavity(options.concavity * 1000.0);
  hacd.SetAddExtraDistPoints(false);
  hacd.SetAddNeighboursDistPoints(false);
  hacd.SetAddFacesPoints(false);
  std::vector<ConvexPiece> pieces;
  if (hacd.Compute()) {
    for (size_t c = 0; c < hacd.GetNClusters(); ++c) {
      const size_t np = hacd.GetNPointsCH(c), nt = hacd.GetNTrianglesCH(c);
      std::vector<HACD::Vec3<HACD::Real>> hull_points(np);
      std::vector<HACD::Vec3<long>> hull_triangles(nt);
      if (!hacd.GetCH(c, hull_points.data(), hull_triangles.data()) || np < 4) continue;
      ConvexPiece piece;
      for (const auto& p : hull_points) piece.emplace_back(p.X(), p.Y(), p.Z());
      pieces.push_back(std::move(piece));
    }
  }
  if (pieces.empty()) {
    std::cerr << "warning: " << mesh.source << ": convex decomposition failed; using the convex hull\n";
    pieces.push_back(convexHull(mesh));
  }
  return pieces;
}

}  // namespace graspbench::sim
