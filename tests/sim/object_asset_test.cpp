// Object assets: the decomposition cache returns exactly what HACD computed, and ignores a damaged file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "graspbench/sim/object_asset.hpp"

using namespace graspbench::sim;
namespace fs = std::filesystem;

TEST(ObjectAsset, DecompositionCacheRoundTripsExactly) {
  const fs::path cache = fs::path(::testing::TempDir()) / "graspbench_hull_cache_test";
  fs::remove_all(cache);
  setenv("GRASPBENCH_CACHE_DIR", cache.c_str(), 1);
  const std::string mug = std::string(GRASPBENCH_SOURCE_DIR) + "/assets/objects/train/mug_01.yaml";
  const ObjectAsset computed = loadObjectAsset(mug);
  ASSERT_GT(computed.collision_pieces.size(), 1u);  // a mug is concave: several pieces
  ASSERT_EQ(std::distance(fs::directory_iterator(cache), fs::directory_iterator()), 1);
  const ObjectAsset cached = loadObjectAsset(mug);
  ASSERT_EQ(cached.collision_pieces.size(), computed.collision_pieces.size());
  for (size_t p = 0; p < cached.collision_pieces.size(); ++p) {
    ASSERT_EQ(cached.collision_pieces[p].size(), computed.collision_pieces[p].size());
    for (size_t v = 0; v < cached.collision_pieces[p].size(); ++v)
      EXPECT_EQ(cached.collision_pieces[p][v], computed.collision_pieces[p][v]);  // bitwise, not approximately
  }
  // A damaged cache file is recomputed, not trusted.
  for (const auto& e : fs::directory_iterator(cache)) std::ofstream(e.path()) << "graspbench-hulls-v1 3\n7\n0 0 nan\n";
  const ObjectAsset recomputed = loadObjectAsset(mug);
  EXPECT_EQ(recomputed.collision_pieces.size(), computed.collision_pieces.size());
  unsetenv("GRASPBENCH_CACHE_DIR");
}

TEST(ObjectAsset, MassFromDensityTimesVolume) {
  const fs::path dir = fs::path(::testing::TempDir()) / "graspbench_density_test";
  fs::create_directories(dir);
  fs::copy_file(std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/objects/cube_50mm.obj", dir / "cube.obj",
                fs::copy_options::overwrite_existing);
  std::ofstream(dir / "cube.yaml") << "mesh: cube.obj\ndensity: 800\nfriction: 0.6\n";
  const ObjectAsset cube = loadObjectAsset((dir / "cube.yaml").string());
  EXPECT_NEAR(cube.mass, 800 * 0.05 * 0.05 * 0.05, 1e-6);  // 0.1 kg
  EXPECT_DOUBLE_EQ(cube.spec.friction, 0.6);
  EXPECT_NEAR(cube.extent.x(), 0.05, 1e-7);
}
