// Writing meshes through assimp (export.hpp).

#include "make_objects/export.hpp"

#include <assimp/material.h>

#include <stdexcept>

namespace make_objects {

namespace {

/// One mesh with material 0, its arrays allocated with new[] as ~aiMesh expects; normals only when asked.
aiMesh* to_ai_mesh(const Mesh& m, const std::string& name, bool with_normals) {
  auto* mesh = new aiMesh();
  mesh->mName = aiString(name);
  mesh->mMaterialIndex = 0;
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh->mNumVertices = static_cast<unsigned int>(m.p.size());
  mesh->mVertices = new aiVector3D[m.p.size()];
  if (with_normals) mesh->mNormals = new aiVector3D[m.p.size()];
  for (std::size_t i = 0; i < m.p.size(); ++i) {
    mesh->mVertices[i] =
        aiVector3D(static_cast<float>(m.p[i].x()), static_cast<float>(m.p[i].y()), static_cast<float>(m.p[i].z()));
    if (with_normals)
      mesh->mNormals[i] =
          aiVector3D(static_cast<float>(m.n[i].x()), static_cast<float>(m.n[i].y()), static_cast<float>(m.n[i].z()));
  }
  mesh->mNumFaces = static_cast<unsigned int>(m.f.size());
  mesh->mFaces = new aiFace[m.f.size()];
  for (std::size_t i = 0; i < m.f.size(); ++i) {
    mesh->mFaces[i].mNumIndices = 3;
    mesh->mFaces[i].mIndices = new unsigned int[3]{m.f[i][0], m.f[i][1], m.f[i][2]};
  }
  return mesh;
}

}  // namespace

std::unique_ptr<aiScene> to_scene(const Mesh& m, const std::string& name, const Vector3d& color) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode(name);
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned int[1]{0};

  auto* mat = new aiMaterial();
  const aiString mat_name(name + "_material");
  mat->AddProperty(&mat_name, AI_MATKEY_NAME);
  const aiColor3D diffuse(static_cast<float>(color.x()), static_cast<float>(color.y()), static_cast<float>(color.z()));
  mat->AddProperty(&diffuse, 1, AI_MATKEY_COLOR_DIFFUSE);
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial* [1] { mat };

  aiMesh* mesh = to_ai_mesh(m, name, true);
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh* [1] { mesh };
  return scene;
}

std::unique_ptr<aiScene> parts_scene(const std::vector<Mesh>& parts, const std::string& name) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode(name + "_collision");
  auto* mat = new aiMaterial();
  const aiString mat_name(name + "_collision_material");
  mat->AddProperty(&mat_name, AI_MATKEY_NAME);
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial* [1] { mat };
  const auto n = static_cast<unsigned int>(parts.size());
  scene->mNumMeshes = n;
  scene->mMeshes = new aiMesh*[n];
  scene->mRootNode->mNumChildren = n;
  scene->mRootNode->mChildren = new aiNode*[n];
  for (unsigned int k = 0; k < n; ++k) {
    const Mesh& m = parts[k];
    aiMesh* mesh = to_ai_mesh(m, "part_" + std::to_string(k), false);
    scene->mMeshes[k] = mesh;
    auto* node = new aiNode("part_" + std::to_string(k));
    node->mParent = scene->mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned int[1]{k};
    scene->mRootNode->mChildren[k] = node;
  }
  return scene;
}

void write_scene(Assimp::Exporter& exporter, const aiScene& scene, const std::string& format,
                 const std::filesystem::path& path) {
  if (exporter.Export(&scene, format, path.string()) != aiReturn_SUCCESS)
    throw std::runtime_error(path.string() + ": assimp export failed: " + exporter.GetErrorString());
}

}  // namespace make_objects
