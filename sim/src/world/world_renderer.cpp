#include "graspbench/sim/world_renderer.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graspbench/render/sensor_noise.hpp"

namespace graspbench::sim {

RenderMesh toRenderMesh(const ObjectAsset& asset) {
  const TriangleMesh& m = asset.mesh;
  RenderMesh out;
  out.positions.reserve(m.vertices.size());
  for (const auto& v : m.vertices) out.positions.push_back(v.cast<float>());
  for (const auto& n : m.normals) out.normals.push_back(n.cast<float>());
  for (const auto& t : m.triangles)
    out.indices.insert(out.indices.end(), {uint32_t(t[0]), uint32_t(t[1]), uint32_t(t[2])});
  const Eigen::Vector3d c = m.material_color.value_or(asset.spec.color);
  out.color = Eigen::Vector4f(float(c.x()), float(c.y()), float(c.z()), 1.f);
  if (!m.texture_path.empty() && !m.texcoords.empty()) {
    cv::Mat bgr = cv::imread(m.texture_path, cv::IMREAD_COLOR);
    if (!bgr.empty()) {
      cv::cvtColor(bgr, out.texture, cv::COLOR_BGR2RGB);
      out.texcoords = m.texcoords;
    }
  }
  return out;
}

namespace {

RenderMesh geometryMesh(const Geometry& g, Eigen::Vector3d& scale) {
  const Eigen::Vector4f color = g.rgba.cast<float>();
  scale = Eigen::Vector3d::Ones();
  switch (g.type) {
    case Geometry::Type::Box:
      return makeBoxMesh(g.box_size.cast<float>(), color);
    case Geometry::Type::Cylinder:
      return makeCylinderMesh(float(g.radius), float(g.length), 32, color);
    case Geometry::Type::Sphere:
      return makeSphereMesh(float(g.radius), 24, 12, color);
    case Geometry::Type::Mesh: {
      TriangleMesh mesh = loadMesh(g.mesh_path, 1.0);
      RenderMesh out;
      for (const auto& v : mesh.vertices) out.positions.push_back(v.cast<float>());
      for (const auto& n : mesh.normals) out.normals.push_back(n.cast<float>());
      for (const auto& t : mesh.triangles)
        out.indices.insert(out.indices.end(), {uint32_t(t[0]), uint32_t(t[1]), uint32_t(t[2])});
      out.color = color;
      scale = g.mesh_scale;
      return out;
    }
  }
  return {};
}

}  // namespace

WorldRenderer::WorldRenderer(const Scene& scene, const RendererOptions& options)
    : scene_(scene), renderer_([&] {
        RendererOptions o = options;
        o.width = scene.camera.width;
        o.height = scene.camera.height;
        return o;
      }()) {
  const Eigen::Vector3d tc = scene.table.color;
  table_ = renderer_.addMesh(
      makeBoxMesh(scene.table.size.cast<float>(), Eigen::Vector4f(float(tc.x()), float(tc.y()), float(tc.z()), 1.f)));
  const RobotModel& model = *scene.robot_model;
  for (int l = 0; l < static_cast<int>(model.links.size()); ++l)
    for (const Geometry& g : model.links[l].visuals) {
      Eigen::Vector3d scale;
      RenderMesh mesh = geometryMesh(g, scale);
      robot_visuals_.push_back({l, renderer_.addMesh(mesh), g.origin, scale});
    }
  for (const auto& asset : scene.objects) object_meshes_[asset.get()] = renderer_.addMesh(toRenderMesh(*asset));
}

WorldRenderer::~WorldRenderer() = default;

Frame WorldRenderer::render(const TrialWorld& world) {
  std::vector<DrawItem> items;
  DrawItem table;
  table.mesh = table_;
  table.world_from_mesh = Eigen::Isometry3d(Eigen::Translation3d(scene_.table.position));
  table.instance_id = mask_id::kTable;
  items.push_back(table);
  const Robot& robot = world.robot();
  for (const auto& v : robot_visuals_) {
    DrawItem item;
    item.mesh = v.mesh;
    item.world_from_mesh = robot.linkPose(v.link) * v.link_from_visual;
    item.scale = v.scale;
    item.instance_id = mask_id::kRobot;
    items.push_back(item);
  }
  for (int i = 0; i < world.objectCount(); ++i) {
    if (world.object(i).removed) continue;
    DrawItem item;
    item.mesh = object_meshes_.at(&world.objectAsset(i));
    item.world_from_mesh = world.objectPose(i);
    item.instance_id = static_cast<uint16_t>(mask_id::kFirstObject + i);
    items.push_back(item);
  }
  return renderer_.render(scene_.camera, items);
}

Frame WorldRenderer::render(const TrialWorld& world, std::mt19937_64& rng) {
  Frame frame = render(world);
  applyDepthNoise(frame, scene_.noise, rng);
  return frame;
}

}  // namespace graspbench::sim
