// Golden hashes: a fixed run's complete trial records and a fixed noisy frame, hashed and compared with the
// values committed in tests/trials/data/golden_hashes.json. Any change to physics, rendering, sensor noise,
// detection, placement or seeding that alters a single bit of a result fails here (docs/hardening.md says
// what to do then). GRASPBENCH_UPDATE_GOLDEN=1 rewrites the file with the values of this build.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "graspbench/common/fnv1a.hpp"
#include "graspbench/sim/rng.hpp"
#include "graspbench/sim/world.hpp"
#include "graspbench/sim/world_renderer.hpp"
#include "graspbench/trials/runner.hpp"
#include "support/run_fixtures.hpp"

namespace graspbench {
namespace {

using nlohmann::json;

constexpr std::uint64_t kGoldenSeed = 7;
constexpr int kGoldenTrials = 3;

const std::string kGoldenFile = std::string(GRASPBENCH_SOURCE_DIR) + "/tests/trials/data/golden_hashes.json";

const sim::Scene& goldenScene() {
  static const sim::Scene scene =
      sim::Scene::load(std::string(GRASPBENCH_SOURCE_DIR) + "/tests/data/scenes/golden.yaml");
  return scene;
}

/// The committed values were made on x86-64 with AVX2 and FMA. Elsewhere llvmpipe generates other vector code
/// and glibc picks other variants of sin, cos and exp, which may move the last bit of a depth or a pose.
bool onReferencePlatform(std::string* why) {
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return true;
  *why = "this x86-64 CPU lacks AVX2 or FMA";
#else
  *why = "not an x86-64 machine";
#endif
  return false;
}

/// A float image hashed value by value as little-endian IEEE-754 bits (the same on every platform).
std::string hashFloatImage(const cv::Mat& image) {
  Fnv1a64 h;
  h.addValue(image.rows).addValue(image.cols);
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      std::uint32_t bits;
      const float v = image.at<float>(r, c);
      std::memcpy(&bits, &v, sizeof bits);
      const unsigned char le[4] = {static_cast<unsigned char>(bits), static_cast<unsigned char>(bits >> 8),
                                   static_cast<unsigned char>(bits >> 16), static_cast<unsigned char>(bits >> 24)};
      h.add(le, sizeof le);
    }
  return h.hex();
}

std::string hashByteImage(const cv::Mat& image) {
  Fnv1a64 h;
  h.addValue(image.rows).addValue(image.cols).addValue(image.type());
  for (int r = 0; r < image.rows; ++r) h.add(image.ptr(r), image.cols * image.elemSize());
  return h.hex();
}

/// A record without what legitimately differs between identical runs: wall-clock times and the provenance
/// (commit, paths). What is left is the outcome, forces, poses, rectangles and seeds.
json resultPart(json record) {
  record.erase("times");
  record.erase("wall_seconds");
  record.erase("provenance");
  for (json& attempt : record.contains("attempts") ? record["attempts"] : json::array()) {
    attempt.erase("times");
    attempt.erase("wall_seconds");
  }
  return record;
}

json committedValues() {
  std::ifstream in(kGoldenFile);
  if (!in) return json::object();
  return json::parse(in);
}

void updateIfAsked(const std::string& section, const json& values) {
  const char* update = std::getenv("GRASPBENCH_UPDATE_GOLDEN");
  if (!update || std::string(update) != "1") return;
  json all = committedValues();
  all[section] = values;
  all["reference_platform"] =
      "x86-64 with AVX2 and FMA; Debian 12: glibc 2.36, Mesa llvmpipe 22.3, Bullet 3.24, gcc 12";
  std::ofstream(kGoldenFile) << all.dump(2) << '\n';
}

TEST(Golden, TrialRecordsOfAFixedRunMatchTheCommittedHashes) {
  std::string why;
  if (!onReferencePlatform(&why)) GTEST_SKIP() << "golden values are for the reference platform: " << why;
  trials::RunOptions o;
  o.detector = "analytic";
  o.trials = kGoldenTrials;
  o.seed = kGoldenSeed;
  o.jobs = 1;
  o.thumbnails = false;
  o.out_dir = graspbench_test::freshRunDir("golden").string();
  trials::runTrials(goldenScene(), o);

  json actual = json::object();
  std::ifstream records(std::filesystem::path(o.out_dir) / "trials.jsonl");
  std::map<int, json> by_trial;
  for (std::string line; std::getline(records, line);) {
    const json record = json::parse(line);
    by_trial[record["trial"].get<int>()] = resultPart(record);
  }
  ASSERT_EQ(by_trial.size(), static_cast<std::size_t>(kGoldenTrials));
  for (const auto& [trial, part] : by_trial) actual[std::to_string(trial)] = Fnv1a64().add(part.dump()).hex();
  updateIfAsked("trials", actual);

  const json want = committedValues().value("trials", json::object());
  for (const auto& [trial, part] : by_trial) {
    const std::string key = std::to_string(trial);
    EXPECT_EQ(actual[key], want.value(key, json()))
        << "trial " << trial << " of seed " << kGoldenSeed << " changed; its record now reads:\n"
        << part.dump(2);
  }
}

TEST(Golden, NoisyFrameOfAFixedPlacementMatchesTheCommittedHashes) {
  std::string why;
  if (!onReferencePlatform(&why)) GTEST_SKIP() << "golden values are for the reference platform: " << why;
  const sim::Scene& scene = goldenScene();
  ASSERT_TRUE(scene.noise.enabled) << "the golden frame is meant to exercise the sensor model";
  sim::TrialWorld world(scene);
  std::mt19937_64 placement(sim::trialSeed(kGoldenSeed, 0, "placement"));
  world.placeObjects(placement);
  sim::WorldRenderer renderer(scene);
  std::mt19937_64 noise(sim::trialSeed(kGoldenSeed, 0, "noise"));
  const sim::Frame frame = renderer.render(world, noise);
  ASSERT_EQ(frame.depth.type(), CV_32FC1);

  const json actual = {
      {"rgb", hashByteImage(frame.rgb)}, {"depth", hashFloatImage(frame.depth)}, {"mask", hashByteImage(frame.mask)}};
  updateIfAsked("frame", actual);
  const json want = committedValues().value("frame", json::object());
  for (const char* key : {"rgb", "depth", "mask"})
    EXPECT_EQ(actual[key], want.value(key, json())) << "the golden frame's " << key << " changed";
}

}  // namespace
}  // namespace graspbench
