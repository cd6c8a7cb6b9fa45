#pragma once
/// \file export.hpp
/// Writing meshes through assimp: an object's render mesh (one mesh, one coloured material, vertex normals) and
/// its collision parts (one mesh per part).

#include "make_objects/mesh_primitives.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/scene.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace make_objects {

/// Builds a one-mesh aiScene named `name` with vertex normals and one material of diffuse `color` (RGB in
/// [0, 1]). Arrays are allocated with new[] because ~aiScene/~aiMesh/~aiNode release them with delete[].
std::unique_ptr<aiScene> to_scene(const Mesh& m, const std::string& name, const Vector3d& color);

/// A scene with one node and one mesh per collision part (named part_0, part_1, ...), so a reader that keeps
/// meshes apart sees each part on its own. Normals are left out: collision parts are never shaded.
std::unique_ptr<aiScene> parts_scene(const std::vector<Mesh>& parts, const std::string& name);

/// Writes `scene` to `path` in assimp's export `format` (obj, objnomtl, stl, ply); throws std::runtime_error
/// naming the file and assimp's reason when the export fails.
void write_scene(Assimp::Exporter& exporter, const aiScene& scene, const std::string& format,
                 const std::filesystem::path& path);

}  // namespace make_objects
