#pragma once
// Draws a TrialWorld from the scene's camera: the table, the robot's URDF visuals and the objects' meshes.

#include <map>
#include <memory>
#include <random>
#include <vector>

#include "graspbench/render/frame.hpp"
#include "graspbench/render/renderer.hpp"
#include "graspbench/sim/world.hpp"

namespace graspbench::sim {

/// Instance ids written into Frame::mask.
namespace mask_id {
constexpr uint16_t kBackground = 0;
constexpr uint16_t kTable = 1;
constexpr uint16_t kRobot = 2;
constexpr uint16_t kFirstObject = 10;  ///< object i of the world has id kFirstObject + i
}  // namespace mask_id

/// Owns a Renderer (one OSMesa context: one WorldRenderer per thread) and uploads each mesh once; a mesh
/// is identified by the scene asset it comes from, so rendering many trials of one scene re-uploads nothing.
class WorldRenderer {
 public:
  explicit WorldRenderer(const Scene& scene, const RendererOptions& options = {});
  ~WorldRenderer();
  /// Renders the world as it is now (noise-free).
  Frame render(const TrialWorld& world);
  /// Renders and applies the scene's sensor noise model (if enabled) with `rng`.
  Frame render(const TrialWorld& world, std::mt19937_64& rng);

 private:
  const Scene& scene_;
  Renderer renderer_;
  MeshId table_ = -1;
  struct RobotVisual {
    int link;
    MeshId mesh;
    Eigen::Isometry3d link_from_visual;
    Eigen::Vector3d scale;
  };
  std::vector<RobotVisual> robot_visuals_;
  std::map<const ObjectAsset*, MeshId> object_meshes_;
};

/// The render mesh of an object asset (body-frame vertices, its colour or texture).
RenderMesh toRenderMesh(const ObjectAsset& asset);

}  // namespace graspbench::sim
