// Object assets: the decomposition cache returns exactly what HACD computed, and ignores a damaged file;
// authored convex parts keep concave objects hollow where the mesh is; mass from density.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <sstream>

#include <LinearMath/btConvexHullComputer.h>

#include "graspbench/sim/object_asset.hpp"

#include "support/test_scratch.hpp"

using namespace graspbench::sim;
namespace fs = std::filesystem;

namespace {

/// A copy of a shipped convex_decomposition object (YAML and mesh) in `dir`, without its shipped decomposition.
std::string copyWithoutShippedHulls(const fs::path& dir, const std::string& name) {
  const fs::path from = fs::path(GRASPBENCH_SOURCE_DIR) / "assets/objects/train";
  fs::copy_file(from / (name + ".yaml"), dir / (name + ".yaml"));
  fs::copy_file(from / (name + ".obj"), dir / (name + ".obj"));
  if (fs::exists(from / (name + ".mtl"))) fs::copy_file(from / (name + ".mtl"), dir / (name + ".mtl"));
  return (dir / (name + ".yaml")).string();
}

void expectSamePieces(const ObjectAsset& a, const ObjectAsset& b) {
  ASSERT_EQ(a.collision_pieces.size(), b.collision_pieces.size());
  for (size_t p = 0; p < a.collision_pieces.size(); ++p) {
    ASSERT_EQ(a.collision_pieces[p].size(), b.collision_pieces[p].size());
    for (size_t v = 0; v < a.collision_pieces[p].size(); ++v)
      EXPECT_EQ(a.collision_pieces[p][v], b.collision_pieces[p][v]);  // bitwise, not approximately
  }
}

}  // namespace

TEST(ObjectAsset, DecompositionCacheRoundTripsExactly) {
  const graspbench_test::ScratchDir scratch;
  const fs::path cache = scratch / "cache";
  setenv("GRASPBENCH_CACHE_DIR", cache.c_str(), 1);
  const std::string banana = copyWithoutShippedHulls(scratch.path(), "banana_01");
  const ObjectAsset computed = loadObjectAsset(banana);
  ASSERT_EQ(computed.spec.collision, CollisionModel::ConvexDecomposition);
  ASSERT_GT(computed.collision_pieces.size(), 1u);  // a banana is concave: several pieces
  ASSERT_EQ(std::distance(fs::directory_iterator(cache), fs::directory_iterator()), 1);
  expectSamePieces(loadObjectAsset(banana), computed);
  // A damaged cache file is recomputed, not trusted.
  for (const auto& e : fs::directory_iterator(cache)) std::ofstream(e.path()) << "graspbench-hulls-v1 3\n7\n0 0 nan\n";
  const ObjectAsset recomputed = loadObjectAsset(banana);
  EXPECT_EQ(recomputed.collision_pieces.size(), computed.collision_pieces.size());
  unsetenv("GRASPBENCH_CACHE_DIR");
}

// Every shipped convex_decomposition object loads its pieces from <mesh>.hulls without running HACD (nothing is
// written to an empty cache), and they are bitwise what HACD computes; a file whose key does not match the mesh
// is ignored, and one whose key matches is trusted as it stands.
TEST(ObjectAsset, ShippedDecompositionIsUsedOnlyWhenItsKeyMatches) {
  const graspbench_test::ScratchDir scratch;
  const fs::path cache = scratch / "cache";
  setenv("GRASPBENCH_CACHE_DIR", cache.c_str(), 1);
  const std::string shipped_yaml = std::string(GRASPBENCH_SOURCE_DIR) + "/assets/objects/train/banana_01.yaml";
  const ObjectAsset shipped = loadObjectAsset(shipped_yaml);
  ASSERT_TRUE(fs::exists(shippedDecompositionPath(shipped.spec)));
  EXPECT_FALSE(fs::exists(cache)) << "a shipped decomposition must not need HACD or the cache";

  const std::string copy = copyWithoutShippedHulls(scratch.path(), "banana_01");
  const ObjectAsset computed = loadObjectAsset(copy);  // HACD, then cached
  expectSamePieces(shipped, computed);

  // A key that matches is trusted: write the computed pieces with one vertex moved, and they load as written.
  ObjectAsset edited = computed;
  edited.collision_pieces[0][0].x() += 0.001;
  ASSERT_TRUE(writeShippedDecomposition(edited));
  fs::remove_all(cache);
  expectSamePieces(loadObjectAsset(copy), edited);

  // A key from other mesh bytes is ignored: the pieces are HACD's again.
  std::ofstream(scratch / "banana_01.obj", std::ios::app) << "# one more comment line changes the mesh bytes\n";
  const ObjectAsset stale = loadObjectAsset(copy);
  EXPECT_NE(stale.collision_pieces[0][0].x(), edited.collision_pieces[0][0].x());
  unsetenv("GRASPBENCH_CACHE_DIR");
}

TEST(ObjectAsset, MassFromDensityTimesVolume) {
  const graspbench_test::ScratchDir scratch;
  const fs::path dir = scratch.path();
  fs::copy_file(std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/objects/cube_50mm.obj", dir / "cube.obj",
                fs::copy_options::overwrite_existing);
  std::ofstream(dir / "cube.yaml") << "mesh: cube.obj\ndensity: 800\nfriction: 0.6\n";
  const ObjectAsset cube = loadObjectAsset((dir / "cube.yaml").string());
  EXPECT_NEAR(cube.mass, 800 * 0.05 * 0.05 * 0.05, 1e-6);  // 0.1 kg
  EXPECT_DOUBLE_EQ(cube.spec.friction, 0.6);
  EXPECT_NEAR(cube.extent.x(), 0.05, 1e-7);
}

namespace {

/// A convex piece as half-spaces n.x + d <= 0, with its volume.
struct HalfSpaces {
  std::vector<Eigen::Vector4d> planes;
  double volume = 0;
  bool contains(const Eigen::Vector3d& p) const {
    for (const auto& pl : planes)
      if (pl.head<3>().dot(p) + pl[3] > 1e-9) return false;
    return true;
  }
};

HalfSpaces halfSpaces(const ConvexPiece& piece) {
  std::vector<double> coords;
  for (const auto& v : piece) coords.insert(coords.end(), {v.x(), v.y(), v.z()});
  btConvexHullComputer hull;
  hull.compute(coords.data(), 3 * sizeof(double), static_cast<int>(piece.size()), 0, 0);
  auto vertex = [&](int i) {
    return Eigen::Vector3d(hull.vertices[i].x(), hull.vertices[i].y(), hull.vertices[i].z());
  };
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int i = 0; i < hull.vertices.size(); ++i) centre += vertex(i);
  centre /= hull.vertices.size();
  HalfSpaces out;
  for (int f = 0; f < hull.faces.size(); ++f) {
    std::vector<Eigen::Vector3d> polygon;
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* e = first;
    do {
      polygon.push_back(vertex(e->getSourceVertex()));
      e = e->getNextEdgeOfFace();
    } while (e != first);
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (size_t i = 1; i + 1 < polygon.size(); ++i) {
      normal += (polygon[i] - polygon[0]).cross(polygon[i + 1] - polygon[0]);
      out.volume += std::abs((polygon[0] - centre).dot((polygon[i] - centre).cross(polygon[i + 1] - centre))) / 6;
    }
    normal.normalize();
    if (normal.dot(polygon[0] - centre) < 0) normal = -normal;
    out.planes.emplace_back(normal.x(), normal.y(), normal.z(), -normal.dot(polygon[0]));
  }
  return out;
}

struct Collision {
  std::vector<HalfSpaces> pieces;
  double volume = 0;
  explicit Collision(const ObjectAsset& asset) {
    for (const auto& p : asset.collision_pieces) {
      pieces.push_back(halfSpaces(p));
      volume += pieces.back().volume;
    }
  }
  bool solidAt(const Eigen::Vector3d& p) const {
    return std::any_of(pieces.begin(), pieces.end(), [&](const HalfSpaces& h) { return h.contains(p); });
  }
};

ObjectAsset shippedObject(const std::string& name) {
  return loadObjectAsset(std::string(GRASPBENCH_SOURCE_DIR) + "/assets/objects/" + name + ".yaml");
}

}  // namespace

TEST(ObjectAsset, AuthoredPartsKeepTheLShapesInnerCornerEmpty) {
  const ObjectAsset l = shippedObject("test/lshape_03");
  ASSERT_EQ(l.spec.collision, CollisionModel::ConvexParts);
  const Collision collision(l);
  EXPECT_EQ(collision.pieces.size(), 2u);
  // The L's outline runs (0,0) (a,0) (a,w) (w,w) (w,c) (0,c): the corner (a, c) of its box is empty.
  const Eigen::AlignedBox3d box = l.mesh.bounds();
  const double mid_z = box.center().z(), mm = 1e-3;
  EXPECT_FALSE(collision.solidAt({box.max().x() - 5 * mm, box.max().y() - 5 * mm, mid_z}));
  EXPECT_TRUE(collision.solidAt({box.max().x() - 5 * mm, box.min().y() + 5 * mm, mid_z}));  // in one arm
  EXPECT_TRUE(collision.solidAt({box.min().x() + 5 * mm, box.max().y() - 5 * mm, mid_z}));  // in the other
  EXPECT_NEAR(collision.volume / l.volume, 1.0, 1e-3);                                      // two boxes, exactly the L
}

TEST(ObjectAsset, AuthoredPartsKeepTheMugsCavityOpen) {
  const ObjectAsset mug = shippedObject("test/mug_03");
  ASSERT_EQ(mug.spec.collision, CollisionModel::ConvexParts);
  const Collision collision(mug);
  const Eigen::AlignedBox3d box = mug.mesh.bounds();
  // The body (radius 30-33 mm, wall 4.5 mm) spans from min x; the handle sticks out towards +x.
  const double mm = 1e-3, axis_x = box.min().x() + 31.5 * mm;
  const double y = box.center().y(), base = box.min().z();
  EXPECT_FALSE(collision.solidAt({axis_x, y, base + 0.5 * box.sizes().z()}));  // the cavity
  EXPECT_FALSE(collision.solidAt({axis_x + 20 * mm, y, base + 20 * mm}));      // near the wall, inside
  EXPECT_TRUE(collision.solidAt({axis_x, y, base + 3 * mm}));                  // the 6 mm thick base
  // The wall, 3 mm off the seam between two sectors (which meet within a few micrometres).
  EXPECT_TRUE(collision.solidAt({box.min().x() + 2 * mm, y + 3 * mm, base + 0.5 * box.sizes().z()}));
  // Sectors and handle runs cut chords across the curved inner wall: a few percent more than the mesh.
  EXPECT_GT(collision.volume / mug.volume, 1.0);
  EXPECT_LT(collision.volume / mug.volume, 1.05);
}

TEST(ObjectAsset, AuthoredPartsCoverTheBowlAndTorusWithinAFewPercent) {
  for (const char* name : {"test/bowl_04", "test/torus_03", "train/bowl_01"}) {
    const ObjectAsset asset = shippedObject(name);
    ASSERT_EQ(asset.spec.collision, CollisionModel::ConvexParts) << name;
    const Collision collision(asset);
    EXPECT_GT(collision.volume / asset.volume, 0.995) << name;
    EXPECT_LT(collision.volume / asset.volume, 1.08) << name;
    // Both are open in the middle of the top view: a bowl's cavity, a torus's hole.
    const Eigen::AlignedBox3d box = asset.mesh.bounds();
    EXPECT_FALSE(collision.solidAt({box.center().x(), box.center().y(), box.min().z() + 0.7 * box.sizes().z()}))
        << name;
  }
}

TEST(ObjectAsset, ConvexPartsNeedACollisionMeshInTheMeshsUnits) {
  const graspbench_test::ScratchDir scratch;
  const fs::path dir = scratch.path();
  const std::string cube = std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/objects/cube_50mm.obj";
  fs::copy_file(cube, dir / "cube.obj", fs::copy_options::overwrite_existing);
  auto message = [&](const std::string& yaml) -> std::string {
    std::ofstream(dir / "cube.yaml") << yaml;
    try {
      loadObjectAsset((dir / "cube.yaml").string());
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message("mesh: cube.obj\nmass: 0.1\ncollision: convex_parts\n").find("collision_mesh"), std::string::npos);
  EXPECT_NE(
      message("mesh: cube.obj\nmass: 0.1\ncollision_mesh: cube.obj\n").find("only used with collision: convex_parts"),
      std::string::npos);
  EXPECT_NE(message("mesh: cube.obj\nmass: 0.1\ncollision: convex_parts\ncollision_mesh: none.obj\n").find("not found"),
            std::string::npos);
  // The same cube as its own single part loads; scaled to millimetres it reaches far outside the mesh.
  EXPECT_EQ(message("mesh: cube.obj\nmass: 0.1\ncollision: convex_parts\ncollision_mesh: cube.obj\n"), "");
  std::ifstream in(cube);
  std::ofstream big(dir / "cube_mm.obj");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) == 0) {
      std::istringstream v(line.substr(2));
      double x, y, z;
      v >> x >> y >> z;
      big << "v " << x * 1000 << " " << y * 1000 << " " << z * 1000 << "\n";
    } else {
      big << line << "\n";
    }
  }
  big.close();
  const std::string units =
      message("mesh: cube.obj\nmass: 0.1\ncollision: convex_parts\ncollision_mesh: cube_mm.obj\n");
  EXPECT_NE(units.find("cube_mm.obj"), std::string::npos) << units;
  EXPECT_NE(units.find("outside the bounding box"), std::string::npos) << units;
}
