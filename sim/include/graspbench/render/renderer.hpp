#pragma once
/// \file renderer.hpp
/// Off-screen RGB-D + instance-mask rendering through OSMesa (OpenGL 3.3 core, llvmpipe). No display needed.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "graspbench/render/camera.hpp"
#include "graspbench/render/frame.hpp"

namespace graspbench::sim {

/// A triangle mesh in its own frame (metres), as uploaded to the renderer.
struct RenderMesh {
  std::vector<Eigen::Vector3f> positions;  ///< per vertex, metres, mesh frame
  /// Per vertex, unit length, mesh frame. Empty: flat shading from each triangle's geometric normal.
  std::vector<Eigen::Vector3f> normals;
  /// Optional, per vertex; OpenGL/OBJ convention: (0, 0) at the texture's bottom-left, (1, 1) at its top-right.
  std::vector<Eigen::Vector2f> texcoords;
  std::vector<uint32_t> indices;                 ///< three per triangle, into positions
  Eigen::Vector4f color{0.7f, 0.7f, 0.7f, 1.f};  ///< RGBA in [0, 1], used when there is no texture
  cv::Mat texture;  ///< optional CV_8UC3, R, G, B order, row 0 at the top; used when texcoords are given
};

/// Index of a mesh uploaded with Renderer::addMesh (valid for that renderer only).
using MeshId = int;

/// One mesh drawn at one pose.
struct DrawItem {
  MeshId mesh = 0;                                                    ///< from Renderer::addMesh
  Eigen::Isometry3d world_from_mesh = Eigen::Isometry3d::Identity();  ///< pose of the mesh frame in the world
  /// Per-axis scale applied in the mesh frame before the pose; non-zero, negative values mirror the mesh.
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  uint16_t instance_id = 0;  ///< written to Frame::mask where this item is visible (0 = counts as background)
};

/// Image size and shading. Colour output is Lambert shading of the albedo under one directional light plus
/// ambient light, evaluated per vertex and clamped to [0, 1]; lighting is two-sided (a surface is lit from the
/// side the camera sees).
struct RendererOptions {
  int width = 640;   ///< image width, pixels; cameras given to render() must have this width
  int height = 480;  ///< image height, pixels
  /// Direction towards the light in the camera frame (x right, y down, z forward); normalised internally.
  /// The default lights from above and slightly left of the camera.
  Eigen::Vector3f light_direction_camera{-0.3f, -0.8f, -0.5f};
  float ambient = 0.35f;  ///< ambient light intensity (unitless, fraction of albedo)
  float diffuse = 0.65f;  ///< directional light intensity (unitless, fraction of albedo at normal incidence)
  Eigen::Vector3f background{0.f, 0.f, 0.f};  ///< RGB in [0, 1] where nothing is drawn
  /// Skip triangles that face away from the camera, for meshes where that cannot change the image: addMesh checks
  /// that the mesh is closed and consistently wound (after welding vertices closer than a millionth of the mesh's
  /// size, every edge is used once in each direction) and takes the winding's orientation from the sign of its
  /// volume. Other meshes are always drawn two-sided. On llvmpipe this halves the per-triangle cost of closed meshes.
  bool cull_back_faces = true;
  /// Skip items whose bounding sphere lies wholly outside the camera's view (between near and far, inside the
  /// image borders) before they reach OpenGL. Never changes the images; saves vertex work for off-screen items.
  bool frustum_culling = true;
};

/// Owns one OSMesa OpenGL context with an off-screen framebuffer (RGBA8 colour, R16UI instance id, 32-bit float
/// depth); each render() is one geometry pass. Not thread-safe: use one Renderer per thread. Several renderers may
/// exist in one process and on different threads; every call makes its own context current on the calling thread.
class Renderer {
 public:
  /// Creates the context; throws std::runtime_error when OSMesa cannot give an OpenGL 3.3 core context, and
  /// std::invalid_argument for a non-positive size.
  explicit Renderer(const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Uploads the mesh to OpenGL vertex buffers once and returns its id. Throws std::invalid_argument for bad meshes
  /// (index out of range, index count not a multiple of 3, normals/texcoords count mismatch, bad texture type).
  MeshId addMesh(const RenderMesh& mesh);

  /// Number of meshes uploaded so far.
  int meshCount() const;

  /// Renders the items as seen by `camera` (whose width/height must equal the options'). Depth comes from the
  /// 32-bit depth buffer, linearised with the camera's near/far planes. Throws std::invalid_argument for an
  /// invalid camera, a size mismatch, an unknown mesh id or a zero scale.
  Frame render(const PinholeCamera& camera, const std::vector<DrawItem>& items);

  /// The same, writing into `out` and reusing its image buffers when they already have the right size and type
  /// (no allocation and no fresh pages per frame: use this in loops). Buffers shared with other cv::Mat headers
  /// are overwritten in place.
  void render(const PinholeCamera& camera, const std::vector<DrawItem>& items, Frame& out);

  /// Whether mesh `id` was found closed and consistently wound, so that its back faces are culled.
  bool meshIsClosed(MeshId id) const;

  /// How many items the last render() handed to OpenGL (the rest were outside the view; see frustum_culling).
  int lastDrawnItemCount() const;

  /// The OpenGL renderer and version strings, e.g. "llvmpipe (LLVM 15, 256 bits) / 4.5 (Core Profile) Mesa 22.3.6".
  std::string glInfo() const;

  const RendererOptions& options() const { return options_; }

 private:
  struct Impl;
  RendererOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// An axis-aligned box centred at the origin with the given edge lengths (metres), 12 triangles with flat normals.
RenderMesh makeBoxMesh(const Eigen::Vector3f& size, const Eigen::Vector4f& color = {0.7f, 0.7f, 0.7f, 1.f});
/// A UV sphere of `radius` metres centred at the origin: 2·segments·(rings − 1) triangles, smooth normals.
RenderMesh makeSphereMesh(float radius, int segments, int rings,
                          const Eigen::Vector4f& color = {0.7f, 0.7f, 0.7f, 1.f});
/// A closed cylinder along z, centred at the origin: 4·segments triangles, smooth sides, flat caps.
RenderMesh makeCylinderMesh(float radius, float length, int segments,
                            const Eigen::Vector4f& color = {0.7f, 0.7f, 0.7f, 1.f});

}  // namespace graspbench::sim
