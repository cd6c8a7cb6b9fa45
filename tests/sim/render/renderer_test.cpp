#include "graspbench/render/renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <set>
#include <opencv2/imgproc.hpp>
#include <thread>

using namespace graspbench::sim;

namespace {

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

bool sameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size == b.size && a.type() == b.type() && std::equal(a.datastart, a.dataend, b.datastart);
}

// Projected corners of an axis-aligned box (size, centre) in the camera's image: its convex hull is the silhouette.
std::vector<cv::Point2f> projectedCorners(const PinholeCamera& camera, const Eigen::Isometry3d& pose,
                                          const Eigen::Vector3d& size) {
  std::vector<cv::Point2f> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d local((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                                (i & 4 ? 0.5 : -0.5) * size.z());
    const auto p = camera.project(pose * local);
    corners.emplace_back(static_cast<float>(p->x()), static_cast<float>(p->y()));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(corners, hull);
  return hull;
}

}  // namespace

TEST(Renderer, ReportsLlvmpipeCoreContext) {
  Renderer renderer;
  const std::string info = renderer.glInfo();
  EXPECT_NE(info.find("Core Profile"), std::string::npos) << info;
}

TEST(Renderer, WorksWithDisplayUnset) {
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  RendererOptions options;
  options.width = 64;
  options.height = 48;
  Renderer renderer(options);
  PinholeCamera camera;
  camera.width = 64;
  camera.height = 48;
  camera.fx = camera.fy = 60;
  camera.cx = 31.5;
  camera.cy = 23.5;
  const MeshId wall = renderer.addMesh(makeBoxMesh({4.f, 4.f, 0.1f}));
  const Frame frame = renderer.render(camera, {{wall, at(0, 0, 2.05), Eigen::Vector3d::Ones(), 5}});
  EXPECT_EQ(cv::countNonZero(frame.mask == 5), 64 * 48);
  EXPECT_NEAR(frame.depth.at<float>(10, 10), 2.0, 1e-3);
}

TEST(Renderer, FrontoParallelPlaneDepthWithinOneMillimetre) {
  Renderer renderer;
  PinholeCamera camera;
  const MeshId wall = renderer.addMesh(makeBoxMesh({10.f, 10.f, 0.02f}));
  for (double distance : {0.45, 1.0, 2.5}) {
    const Frame frame = renderer.render(camera, {{wall, at(0.0, 0.0, distance + 0.01), Eigen::Vector3d::Ones(), 1}});
    double min_depth = 0, max_depth = 0;
    cv::minMaxLoc(frame.depth, &min_depth, &max_depth);
    EXPECT_NEAR(min_depth, distance, 1e-3) << "at " << distance << " m";
    EXPECT_NEAR(max_depth, distance, 1e-3) << "at " << distance << " m";
    EXPECT_EQ(cv::countNonZero(frame.mask == 1), camera.width * camera.height);
  }
}

TEST(Renderer, DeprojectedTablePixelsLieOnTheTablePlane) {
  Renderer renderer;
  PinholeCamera camera;
  camera.world_from_camera = PinholeCamera::lookAt({0.55, -0.35, 0.75}, {0.0, 0.05, 0.0}, {0, 0, 1});
  // Table top at z = 0 (a 3 m × 3 m slab 5 cm thick).
  const MeshId table = renderer.addMesh(makeBoxMesh({3.f, 3.f, 0.05f}));
  const Frame frame = renderer.render(camera, {{table, at(0, 0, -0.025), Eigen::Vector3d::Ones(), 1}});
  int hits = 0;
  double worst = 0.0;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const float z = frame.depth.at<float>(v, u);
      if (z <= 0.f) continue;
      ++hits;
      worst = std::max(worst, std::abs(camera.deproject(u, v, z).z()));
    }
  }
  EXPECT_EQ(hits, camera.width * camera.height);  // the slab fills the view from this pose
  EXPECT_LT(worst, 1e-3) << "largest distance of a deprojected pixel from the table plane, m";
}

TEST(Renderer, BoxCoversThePixelExtentTheIntrinsicsPredict) {
  Renderer renderer;
  PinholeCamera camera;
  camera.fx = 600.0;
  camera.fy = 580.0;
  camera.cx = 330.0;
  camera.cy = 230.0;
  const Eigen::Vector3d size(0.2, 0.1, 0.1);
  const MeshId box = renderer.addMesh(makeBoxMesh(size.cast<float>()));
  Eigen::Isometry3d pose = at(0.05, -0.03, 1.05);
  pose.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const Frame frame = renderer.render(camera, {{box, pose, Eigen::Vector3d::Ones(), 9}});

  const std::vector<cv::Point2f> hull = projectedCorners(camera, pose, size);
  float u_min = 1e9f, u_max = -1e9f, v_min = 1e9f, v_max = -1e9f;
  for (const cv::Point2f& p : hull) {
    u_min = std::min(u_min, p.x);
    u_max = std::max(u_max, p.x);
    v_min = std::min(v_min, p.y);
    v_max = std::max(v_max, p.y);
  }
  const cv::Rect drawn = cv::boundingRect(frame.mask == 9);
  // Pixel centres sit at integers: the first covered column is the first integer inside the silhouette.
  EXPECT_NEAR(drawn.x, std::ceil(u_min), 1.0);
  EXPECT_NEAR(drawn.y, std::ceil(v_min), 1.0);
  EXPECT_NEAR(drawn.x + drawn.width - 1, std::floor(u_max), 1.0);
  EXPECT_NEAR(drawn.y + drawn.height - 1, std::floor(v_max), 1.0);
  // Covered area: the silhouette's area, within half a pixel along its perimeter.
  const double area = cv::contourArea(hull);
  EXPECT_NEAR(cv::countNonZero(frame.mask == 9), area, 0.5 * cv::arcLength(hull, true));
}

TEST(Renderer, MaskIdsMatchDrawnItemsAndOcclusion) {
  Renderer renderer;
  PinholeCamera camera;
  const MeshId box = renderer.addMesh(makeBoxMesh({0.1f, 0.1f, 0.1f}));
  const MeshId ball = renderer.addMesh(makeSphereMesh(0.05f, 48, 24));
  const MeshId wall = renderer.addMesh(makeBoxMesh({10.f, 10.f, 0.02f}));
  const std::vector<DrawItem> items = {
      {wall, at(0, 0, 2.01), Eigen::Vector3d::Ones(), 0},  // background-class wall (id 0)
      {box, at(-0.3, 0.0, 1.0), Eigen::Vector3d::Ones(), 3},
      {ball, at(0.3, 0.1, 1.0), Eigen::Vector3d::Ones(), 7},
      {box, at(0.0, -0.2, 1.2), Eigen::Vector3d(2.0, 1.0, 1.0), 11},  // 0.2 m wide: scaled
      {ball, at(0.05, -0.2, 0.8), Eigen::Vector3d::Ones(), 12},       // in front of item 11, overlapping it
  };
  const Frame frame = renderer.render(camera, items);
  std::map<int, int> counts;
  for (int v = 0; v < frame.mask.rows; ++v)
    for (int u = 0; u < frame.mask.cols; ++u) ++counts[frame.mask.at<uint16_t>(v, u)];
  ASSERT_EQ(counts.size(), 5u);
  for (int id : {0, 3, 7, 11, 12}) EXPECT_GT(counts[id], 0) << id;

  auto pixel = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d uv = *camera.project(p);
    return cv::Point(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
  };
  EXPECT_EQ(frame.mask.at<uint16_t>(pixel({-0.3, 0.0, 1.0})), 3);
  EXPECT_NEAR(frame.depth.at<float>(pixel({-0.3, 0.0, 1.0})), 0.95, 1e-3);  // front face of the box
  EXPECT_EQ(frame.mask.at<uint16_t>(pixel({0.3, 0.1, 1.0})), 7);
  // The ray to the ball's centre c meets it at |c| − r along the ray: depth (|c| − r)·c_z/|c|.
  const double c_norm = Eigen::Vector3d(0.3, 0.1, 1.0).norm();
  EXPECT_NEAR(frame.depth.at<float>(pixel({0.3, 0.1, 1.0})), (c_norm - 0.05) / c_norm, 1e-3);
  EXPECT_EQ(frame.mask.at<uint16_t>(pixel({0.05, -0.2, 0.8})), 12);   // the ball hides the scaled box
  EXPECT_EQ(frame.mask.at<uint16_t>(pixel({-0.07, -0.2, 1.1})), 11);  // the scaled box reaches x = -0.1
  EXPECT_EQ(frame.mask.at<uint16_t>(pixel({-0.13, -0.2, 1.1})), 0);
  EXPECT_NEAR(frame.depth.at<float>(pixel({0.0, 0.3, 2.0})), 2.0, 1e-3);

  // The sphere of radius r at distance d covers a disc of radius f·r / sqrt(d² − r²) pixels.
  const double r_px = camera.fx * 0.05 / std::sqrt(1.0 - 0.05 * 0.05);
  EXPECT_NEAR(counts[7], std::numbers::pi * r_px * r_px,
              2.0 * std::numbers::pi * r_px * 0.5 + 0.01 * std::numbers::pi * r_px * r_px);
}

TEST(Renderer, LambertShadingOfAFacingPlane) {
  RendererOptions options;
  options.width = 80;
  options.height = 60;
  Renderer renderer(options);
  PinholeCamera camera;
  camera.width = 80;
  camera.height = 60;
  camera.cx = 39.5;
  camera.cy = 29.5;
  const MeshId wall = renderer.addMesh(makeBoxMesh({10.f, 10.f, 0.02f}, {0.8f, 0.4f, 0.2f, 1.f}));
  const MeshId wall_flat = [&] {
    RenderMesh m = makeBoxMesh({10.f, 10.f, 0.02f}, {0.8f, 0.4f, 0.2f, 1.f});
    m.normals.clear();  // flat normals computed by the renderer must agree
    return renderer.addMesh(m);
  }();
  const Eigen::Vector3f l = options.light_direction_camera.normalized();
  const float shade = options.ambient + options.diffuse * std::max(0.f, l.dot(Eigen::Vector3f(0, 0, -1)));
  for (MeshId id : {wall, wall_flat}) {
    const Frame frame = renderer.render(camera, {{id, at(0, 0, 1.01), Eigen::Vector3d::Ones(), 1}});
    const cv::Vec3b c = frame.rgb.at<cv::Vec3b>(30, 40);
    EXPECT_NEAR(c[0], 255.f * 0.8f * shade, 1.0);  // R first
    EXPECT_NEAR(c[1], 255.f * 0.4f * shade, 1.0);
    EXPECT_NEAR(c[2], 255.f * 0.2f * shade, 1.0);
  }
  // Nothing drawn: background colour, depth 0, id 0.
  const Frame empty = renderer.render(camera, {});
  EXPECT_EQ(cv::countNonZero(empty.depth), 0);
  EXPECT_EQ(cv::countNonZero(empty.mask), 0);
  EXPECT_EQ(cv::countNonZero(empty.rgb.reshape(1)), 0);
}

TEST(Renderer, TextureOrientation) {
  RendererOptions options;
  options.width = 80;
  options.height = 60;
  options.ambient = 1.f;
  options.diffuse = 0.f;
  Renderer renderer(options);
  PinholeCamera camera;
  camera.width = 80;
  camera.height = 60;
  camera.cx = 39.5;
  camera.cy = 29.5;
  // A quad facing the camera; world +x right and −y up in the image. Texture: top half red, bottom-right blue,
  // bottom-left green (row 0 = top of the texture image).
  cv::Mat texture(64, 64, CV_8UC3, cv::Scalar(255, 0, 0));
  texture(cv::Rect(0, 32, 32, 32)).setTo(cv::Scalar(0, 255, 0));
  texture(cv::Rect(32, 32, 32, 32)).setTo(cv::Scalar(0, 0, 255));
  RenderMesh quad;
  quad.positions = {
      {-1, 1, 0}, {1, 1, 0}, {1, -1, 0}, {-1, -1, 0}};  // bottom-left, bottom-right, top-right, top-left in the image
  quad.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};    // OBJ convention: v = 0 at the bottom
  quad.indices = {0, 1, 2, 0, 2, 3};
  quad.texture = texture;
  const MeshId id = renderer.addMesh(quad);
  const Frame frame = renderer.render(camera, {{id, at(0, 0, 0.5), Eigen::Vector3d::Ones(), 2}});
  EXPECT_EQ(frame.rgb.at<cv::Vec3b>(10, 40), cv::Vec3b(255, 0, 0));  // top: red
  EXPECT_EQ(frame.rgb.at<cv::Vec3b>(50, 10), cv::Vec3b(0, 255, 0));  // bottom-left: green
  EXPECT_EQ(frame.rgb.at<cv::Vec3b>(50, 70), cv::Vec3b(0, 0, 255));  // bottom-right: blue

  RenderMesh broken = quad;
  broken.indices.push_back(9);
  EXPECT_THROW(renderer.addMesh(broken), std::invalid_argument);
}

TEST(Renderer, SameStateGivesIdenticalBytes) {
  Renderer renderer;
  PinholeCamera camera;
  camera.world_from_camera = PinholeCamera::lookAt({0.5, 0.4, 0.6}, {0, 0, 0.05}, {0, 0, 1});
  const MeshId table = renderer.addMesh(makeBoxMesh({1.f, 1.f, 0.05f}, {0.6f, 0.5f, 0.4f, 1.f}));
  const MeshId can = renderer.addMesh(makeCylinderMesh(0.03f, 0.12f, 64, {0.9f, 0.1f, 0.1f, 1.f}));
  const std::vector<DrawItem> items = {{table, at(0, 0, -0.025), Eigen::Vector3d::Ones(), 1},
                                       {can, at(0.02, -0.03, 0.06), Eigen::Vector3d::Ones(), 2}};
  const Frame a = renderer.render(camera, items);
  const Frame b = renderer.render(camera, items);
  EXPECT_TRUE(sameBytes(a.rgb, b.rgb));
  EXPECT_TRUE(sameBytes(a.depth, b.depth));
  EXPECT_TRUE(sameBytes(a.mask, b.mask));
  EXPECT_GT(cv::countNonZero(a.mask == 2), 100);
}

TEST(Renderer, RejectsBadInput) {
  Renderer renderer;
  PinholeCamera camera;
  const MeshId box = renderer.addMesh(makeBoxMesh({0.1f, 0.1f, 0.1f}));
  PinholeCamera small = camera;
  small.width = 320;
  small.cx = 159.5;
  EXPECT_THROW(renderer.render(small, {}), std::invalid_argument);
  PinholeCamera bad = camera;
  bad.fx = -1;
  EXPECT_THROW(renderer.render(bad, {}), std::invalid_argument);
  EXPECT_THROW(renderer.render(camera, {{box + 1, at(0, 0, 1)}}), std::invalid_argument);
  EXPECT_THROW(renderer.render(camera, {{box, at(0, 0, 1), Eigen::Vector3d(1, 0, 1)}}), std::invalid_argument);
  RendererOptions zero;
  zero.width = 0;
  EXPECT_THROW(Renderer{zero}, std::invalid_argument);
}

TEST(Renderer, SeveralRenderersAlternateAndRunOnThreads) {
  auto scene = [](Renderer& r, float size, uint16_t id) {
    const MeshId m = r.addMesh(makeBoxMesh({size, size, size}));
    return std::vector<DrawItem>{{m, at(0, 0, 1.0), Eigen::Vector3d::Ones(), id}};
  };
  RendererOptions small_options;
  small_options.width = 320;
  small_options.height = 240;
  PinholeCamera big_camera, small_camera;
  small_camera.width = 320;
  small_camera.height = 240;
  small_camera.cx = 159.5;
  small_camera.cy = 119.5;
  small_camera.fx = small_camera.fy = 285.15;

  Renderer a, b(small_options);
  const auto items_a = scene(a, 0.2f, 4);
  const auto items_b = scene(b, 0.1f, 6);
  const Frame ref_a = a.render(big_camera, items_a);
  const Frame ref_b = b.render(small_camera, items_b);
  for (int i = 0; i < 3; ++i) {
    const Frame fb = b.render(small_camera, items_b);
    const Frame fa = a.render(big_camera, items_a);
    EXPECT_TRUE(sameBytes(fa.depth, ref_a.depth));
    EXPECT_TRUE(sameBytes(fb.depth, ref_b.depth));
    EXPECT_TRUE(sameBytes(fb.mask, ref_b.mask));
  }
  // 0.2 m box at 0.9 m (front face): 570.3 · 0.2 / 0.9 ≈ 126.7 px wide; the 0.1 m one on half the focal length ≈ 31.7.
  EXPECT_NEAR(cv::boundingRect(ref_a.mask == 4).width, 570.3 * 0.2 / 0.9, 1.0);
  EXPECT_NEAR(cv::boundingRect(ref_b.mask == 6).width, 285.15 * 0.1 / 0.95, 1.0);

  // Each thread owns one renderer; results must equal those made on the main thread.
  bool ok[2] = {false, false};
  std::thread t0([&] {
    Renderer r;
    const auto items = scene(r, 0.2f, 4);
    bool same = true;
    for (int i = 0; i < 5; ++i) same = same && sameBytes(r.render(big_camera, items).depth, ref_a.depth);
    ok[0] = same;
  });
  std::thread t1([&] {
    Renderer r(small_options);
    const auto items = scene(r, 0.1f, 6);
    bool same = true;
    for (int i = 0; i < 5; ++i) same = same && sameBytes(r.render(small_camera, items).mask, ref_b.mask);
    ok[1] = same;
  });
  t0.join();
  t1.join();
  EXPECT_TRUE(ok[0]);
  EXPECT_TRUE(ok[1]);
}

TEST(Renderer, FrustumCullingNeverChangesTheImage) {
  PinholeCamera camera;
  camera.world_from_camera = PinholeCamera::lookAt({0.7, 0.0, 0.6}, {0.0, 0.0, 0.0}, {0, 0, 1});
  RendererOptions on, off;
  off.frustum_culling = false;
  Renderer a(on), b(off);
  std::vector<DrawItem> items;
  for (Renderer* r : {&a, &b}) {
    const MeshId ball = r->addMesh(makeSphereMesh(0.05f, 24, 12));
    const MeshId rod = r->addMesh(makeCylinderMesh(0.02f, 0.6f, 24));
    items.clear();
    uint16_t id = 1;
    // A grid of items in, across and beyond every side of the view, behind the camera and past the far plane.
    for (double x = -2.0; x <= 2.0; x += 0.25)
      for (double y = -1.5; y <= 1.5; y += 0.25) items.push_back({ball, at(x, y, 0.05), Eigen::Vector3d::Ones(), id++});
    items.push_back({ball, at(1.2, 0.0, 1.0), Eigen::Vector3d::Ones(), id++});         // behind the camera
    items.push_back({ball, at(-6.0, 0.0, -2.0), Eigen::Vector3d::Ones(), id++});       // beyond far
    items.push_back({rod, at(0.0, 0.45, 0.1), Eigen::Vector3d(1.0, 1.0, 3.0), id++});  // scaled, crossing a border
  }
  const Frame fa = a.render(camera, items), fb = b.render(camera, items);
  EXPECT_TRUE(sameBytes(fa.rgb, fb.rgb));
  EXPECT_TRUE(sameBytes(fa.depth, fb.depth));
  EXPECT_TRUE(sameBytes(fa.mask, fb.mask));
  EXPECT_GT(cv::countNonZero(fa.mask == items.back().instance_id), 0);
  EXPECT_EQ(b.lastDrawnItemCount(), static_cast<int>(items.size()));
  // Every item that shows in the mask was drawn; most of the grid was skipped.
  std::set<uint16_t> visible(fa.mask.begin<uint16_t>(), fa.mask.end<uint16_t>());
  visible.erase(0);
  EXPECT_GE(a.lastDrawnItemCount(), static_cast<int>(visible.size()));
  EXPECT_LT(a.lastDrawnItemCount(), static_cast<int>(items.size()) / 2);
  EXPECT_LE(a.lastDrawnItemCount(), static_cast<int>(visible.size()) + 12);  // only spheres grazing the borders
}

TEST(Renderer, BackFaceCullingOnlyForClosedMeshesAndNeverChangesTheImage) {
  PinholeCamera camera;
  camera.world_from_camera = PinholeCamera::lookAt({0.6, -0.3, 0.5}, {0.0, 0.0, 0.05}, {0, 0, 1});
  RendererOptions on, off;
  off.cull_back_faces = false;
  Renderer a(on), b(off);
  RenderMesh inward = makeSphereMesh(0.05f, 32, 16);
  for (size_t t = 0; t < inward.indices.size(); t += 3) std::swap(inward.indices[t + 1], inward.indices[t + 2]);
  RenderMesh quad;  // an open surface, seen from its back
  quad.positions = {{-0.1f, -0.1f, 0.f}, {0.1f, -0.1f, 0.f}, {0.1f, 0.1f, 0.f}, {-0.1f, 0.1f, 0.f}};
  quad.indices = {0, 2, 1, 0, 3, 2};  // normal -z: faces away from the camera above
  RenderMesh flat_box = makeBoxMesh({0.08f, 0.05f, 0.03f});
  flat_box.normals.clear();
  std::vector<DrawItem> items;
  for (Renderer* r : {&a, &b}) {
    const MeshId sphere = r->addMesh(makeSphereMesh(0.05f, 32, 16));
    const MeshId can = r->addMesh(makeCylinderMesh(0.03f, 0.1f, 40));
    const MeshId box = r->addMesh(makeBoxMesh({0.06f, 0.04f, 0.02f}));
    const MeshId in = r->addMesh(inward);
    const MeshId open = r->addMesh(quad);
    const MeshId flat = r->addMesh(flat_box);
    EXPECT_TRUE(r->meshIsClosed(sphere));
    EXPECT_TRUE(r->meshIsClosed(can));
    EXPECT_TRUE(r->meshIsClosed(box));
    EXPECT_TRUE(r->meshIsClosed(in));
    EXPECT_TRUE(r->meshIsClosed(flat));
    EXPECT_FALSE(r->meshIsClosed(open));
    items = {{open, at(0.0, 0.0, 0.0), Eigen::Vector3d::Ones(), 1},
             {sphere, at(0.05, 0.05, 0.05), Eigen::Vector3d::Ones(), 2},
             {can, at(-0.05, 0.08, 0.05), Eigen::Vector3d::Ones(), 3},
             {box, at(0.1, -0.08, 0.02), Eigen::Vector3d(-1.5, 1.0, 1.0), 4},  // mirrored
             {in, at(-0.08, -0.06, 0.05), Eigen::Vector3d::Ones(), 5},
             {flat, at(0.12, 0.1, 0.02), Eigen::Vector3d::Ones(), 6}};
  }
  const Frame fa = a.render(camera, items), fb = b.render(camera, items);
  EXPECT_TRUE(sameBytes(fa.depth, fb.depth));
  EXPECT_TRUE(sameBytes(fa.mask, fb.mask));
  EXPECT_TRUE(sameBytes(fa.rgb, fb.rgb));
  for (uint16_t id = 1; id <= 6; ++id) EXPECT_GT(cv::countNonZero(fa.mask == id), 50) << id;
}

TEST(Renderer, RenderIntoAReusedFrame) {
  Renderer renderer;
  PinholeCamera camera;
  const MeshId ball = renderer.addMesh(makeSphereMesh(0.1f, 32, 16));
  const std::vector<DrawItem> items = {{ball, at(0.05, 0.0, 1.0), Eigen::Vector3d::Ones(), 3}};
  const Frame fresh = renderer.render(camera, items);
  Frame reused;
  renderer.render(camera, {}, reused);
  const uchar* depth_buffer = reused.depth.data;
  renderer.render(camera, items, reused);
  EXPECT_EQ(reused.depth.data, depth_buffer);  // same buffer, overwritten
  EXPECT_TRUE(sameBytes(reused.depth, fresh.depth));
  EXPECT_TRUE(sameBytes(reused.rgb, fresh.rgb));
  EXPECT_TRUE(sameBytes(reused.mask, fresh.mask));
  // A view into a larger image is not continuous; it is replaced rather than written past its rows.
  cv::Mat big(600, 800, CV_8UC3, cv::Scalar::all(7));
  Frame view;
  view.rgb = big(cv::Rect(10, 10, 640, 480));
  renderer.render(camera, items, view);
  EXPECT_TRUE(view.rgb.isContinuous());
  EXPECT_TRUE(sameBytes(view.rgb, fresh.rgb));
  EXPECT_EQ(cv::countNonZero(big.reshape(1) != 7), 0);
}
