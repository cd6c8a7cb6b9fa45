// A URDF object set used in trials (tests/data/scenes/urdf_objects.yaml): the worked example of
// docs/bring-your-own.md, run as written; the real `graspbench trials` grasps the set, each trial's object rests on
// the table at the height its URDF geometry implies, and the Bullet bodies carry the URDF's mass, inertia and
// pybullet contact coefficients.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "graspbench/sim/rng.hpp"
#include "graspbench/sim/scene.hpp"
#include "graspbench/sim/world.hpp"

#include "support/cli_run.hpp"
#include "support/test_scratch.hpp"

using namespace graspbench::sim;
namespace fs = std::filesystem;

namespace {

const std::string kSource = GRASPBENCH_SOURCE_DIR;
const std::string kScene = kSource + "/tests/data/scenes/urdf_objects.yaml";
const std::string kProgram = std::string(GRASPBENCH_BINARY_DIR) + "/graspbench";
constexpr int kTrials = 9;          // as in the documented command
constexpr std::uint64_t kSeed = 5;  // the scene's seed, which the documented command uses

const Scene& urdfScene() {
  static const Scene scene = Scene::load(kScene);
  return scene;
}

/// Height of each object's centre of mass above the table when it rests in its natural pose, from its geometry:
/// the link origin is on the bottom face (step block, soap bar) or the cylinder's centre (can).
const std::map<std::string, double> kRestingComHeight = {
    {"step_block", 0.02071429}, {"soap_bar", 0.0125}, {"can", 0.05}};

/// Runs a shell command line in the source folder (the documented commands use paths relative to it).
graspbench_test::CliResult runInSource(const std::string& command) {
  return graspbench_test::runCommand("cd '" + kSource + "' && " + command + " 2>&1");
}

std::string fileText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct CodeBlock {
  std::string language, text;
};

/// The fenced code blocks of docs/bring-your-own.md's URDF object section, in order.
std::vector<CodeBlock> documentedBlocks() {
  const std::string doc = fileText(kSource + "/docs/bring-your-own.md");
  const std::string heading = "## Your own objects: URDF object sets\n";
  const size_t start = doc.find(heading);
  if (start == std::string::npos) return {};
  const size_t end = doc.find("\n## ", start + heading.size());
  std::istringstream section(doc.substr(start, end == std::string::npos ? std::string::npos : end - start));
  std::vector<CodeBlock> blocks;
  bool inside = false;
  for (std::string line; std::getline(section, line);) {
    if (line.rfind("```", 0) == 0) {
      if (!inside) blocks.push_back({line.substr(3), ""});
      inside = !inside;
    } else if (inside) {
      blocks.back().text += line + "\n";
    }
  }
  return blocks;
}

/// The documented command that starts with `build/graspbench <verb> `, lines ending in a backslash joined.
std::string documentedCommand(const std::string& sh, const std::string& verb) {
  std::vector<std::string> commands;
  std::string current;
  std::istringstream lines(sh);
  for (std::string line; std::getline(lines, line);) {
    const bool continued = !line.empty() && line.back() == '\\';
    if (continued) line.pop_back();
    if (!current.empty()) line.erase(0, line.find_first_not_of(' '));
    current += line;
    if (!continued) {
      commands.push_back(current);
      current.clear();
    }
  }
  for (const auto& c : commands)
    if (c.rfind("build/graspbench " + verb + " ", 0) == 0) return c;
  return "";
}

}  // namespace

TEST(UrdfObjectTrials, DocumentedFilesAreTheTestSet) {
  const auto blocks = documentedBlocks();
  ASSERT_GE(blocks.size(), 5u) << "docs/bring-your-own.md has no URDF object section with its five blocks";
  EXPECT_EQ(blocks[0].language, "xml");
  EXPECT_EQ(blocks[0].text, fileText(kSource + "/tests/data/objects/urdf_set/soap_bar.urdf"));
  EXPECT_EQ(blocks[1].language, "yaml");
  EXPECT_EQ(blocks[1].text, fileText(kSource + "/tests/data/objects/urdf_set/soap_bar.tags.yaml"));
  EXPECT_EQ(blocks[2].language, "yaml");
  EXPECT_NE(fileText(kScene).find(blocks[2].text), std::string::npos) << "not in " << kScene << ":\n" << blocks[2].text;
  EXPECT_EQ(blocks[3].language, "sh");
  EXPECT_EQ(urdfScene().seed, kSeed);
  const graspbench_test::CliResult validate =
      runInSource(documentedCommand(blocks[3].text, "scene").replace(0, 16, kProgram));
  EXPECT_EQ(validate.code, 0) << validate.output;
  EXPECT_NE(validate.output.find("tests/data/scenes/urdf_objects.yaml: valid"), std::string::npos) << validate.output;
  // What both commands print: the scene's verdict, then the trials' summary.
  EXPECT_EQ(blocks[4].text.rfind("tests/data/scenes/urdf_objects.yaml: valid\nanalytic on urdf_objects: ", 0), 0u)
      << blocks[4].text;
}

TEST(UrdfObjectTrials, BulletBodiesCarryTheUrdfMassInertiaAndContactCoefficients) {
  const Scene& scene = urdfScene();
  for (int k = 0; k < static_cast<int>(scene.objects.size()); ++k) {
    const ObjectAsset& asset = *scene.objects[k];
    TrialWorld world(scene);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.55, 0.0, 0.6);
    const int i = world.addObject(k, pose);
    const BodyProperties body = world.objectBodyProperties(i);
    const std::string& name = asset.spec.name;
    EXPECT_DOUBLE_EQ(body.mass, *asset.spec.mass) << name;
    EXPECT_EQ(body.friction, asset.spec.friction) << name;
    EXPECT_EQ(body.rolling_friction, asset.spec.rolling_friction) << name;
    EXPECT_EQ(body.spinning_friction, asset.spec.spinning_friction) << name;
    EXPECT_EQ(body.restitution, asset.spec.restitution) << name;
    // Bullet keeps the principal moments: those of the URDF tensor (the step block's has a product ixz).
    Eigen::Vector3d principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(asset.inertia).eigenvalues();
    Eigen::Vector3d bullet = body.principal_inertia;
    std::sort(principal.data(), principal.data() + 3);
    std::sort(bullet.data(), bullet.data() + 3);
    EXPECT_LT((principal - bullet).cwiseAbs().maxCoeff(), 1e-15) << name << ": " << bullet.transpose();
  }
  // The values of the files themselves (tests/data/objects/urdf_set).
  std::map<std::string, const ObjectAsset*> by_name;
  for (const auto& o : scene.objects) by_name[o->spec.name] = o.get();
  ASSERT_EQ(by_name.size(), 3u);
  EXPECT_EQ(*by_name.at("soap_bar")->spec.mass, 0.12);
  EXPECT_EQ(by_name.at("soap_bar")->spec.friction, 0.9);
  EXPECT_EQ(by_name.at("soap_bar")->spec.rolling_friction, 0.001);
  EXPECT_EQ(by_name.at("soap_bar")->spec.spinning_friction, 0.002);
  EXPECT_EQ(by_name.at("soap_bar")->spec.restitution, 0.05);
  EXPECT_EQ(*by_name.at("can")->spec.mass, 0.25);
  EXPECT_EQ(by_name.at("can")->spec.friction, 0.5);  // no <contact>: pybullet's default
  EXPECT_EQ(*by_name.at("step_block")->spec.mass, 0.1);
}

TEST(UrdfObjectTrials, TrialsGraspTheSetAndEachObjectRestsAtItsGeometricHeight) {
  // The documented command, run as written except for the program's path and the output folder.
  const auto blocks = documentedBlocks();
  ASSERT_GE(blocks.size(), 4u);
  std::string command = documentedCommand(blocks[3].text, "trials");
  const std::string documented_out = "--out /tmp/gb-urdf";
  ASSERT_EQ(command.rfind("build/graspbench trials ", 0), 0u) << blocks[3].text;
  ASSERT_NE(command.find(documented_out), std::string::npos) << command;
  ASSERT_NE(command.find("--trials " + std::to_string(kTrials) + " "), std::string::npos) << command;
  const graspbench_test::ScratchDir out("urdf-trials");
  command.replace(command.find(documented_out), documented_out.size(), "--out '" + out.path().string() + "'");
  command.replace(0, 16, kProgram);
  const graspbench_test::CliResult run = runInSource(command);
  ASSERT_EQ(run.code, 0) << command << "\n" << run.output;
  EXPECT_NE(run.output.find("analytic on urdf_objects: "), std::string::npos) << run.output;

  std::map<int, nlohmann::json> records;
  std::ifstream lines(out / "trials.jsonl");
  for (std::string line; std::getline(lines, line);) {
    const auto r = nlohmann::json::parse(line);
    records[r.at("trial").get<int>()] = r;
  }
  ASSERT_EQ(records.size(), static_cast<size_t>(kTrials));
  const std::map<std::string, std::vector<std::string>> expected_tags = {
      {"step_block", {"block", "fits"}}, {"soap_bar", {"soap", "fits"}}, {"can", {"can", "fits"}}};
  std::map<std::string, int> seen, successes;
  for (const auto& [t, r] : records) {
    const std::string object = r.at("object").get<std::string>();
    ++seen[object];
    if (r.at("outcome") == "success") ++successes[object];
    ASSERT_TRUE(expected_tags.count(object)) << object;
    EXPECT_EQ(r.at("object_tags").get<std::vector<std::string>>(), expected_tags.at(object)) << object;
    EXPECT_EQ(r.at("provenance").at("scene_hash").get<std::string>(), urdfScene().contentHash());
  }
  EXPECT_EQ(seen.size(), 3u) << "every object of the set is drawn in " << kTrials << " trials";
  int total = 0;
  for (const auto& [object, n] : successes) total += n;
  // Measured: 9 of 9 (docs/bring-your-own.md). Required: two thirds, and every object grasped at least once.
  EXPECT_GE(total, 6) << run.output;
  for (const auto& [object, n] : seen) EXPECT_GE(successes[object], 1) << object << " was never grasped";

  // Each trial's placement again, from its seed (what runTrial does): the object it placed is the record's, and
  // it rests upright on the table, its COM at the height the geometry implies plus the 1 mm collision margin of
  // the hulls (measured: within 1 um of that, for all three objects).
  const Scene& scene = urdfScene();
  for (const auto& [t, r] : records) {
    TrialWorld world(scene);
    std::mt19937_64 rng = trialRng(kSeed, static_cast<std::uint64_t>(t), "placement");
    world.placeObjects(rng);
    ASSERT_EQ(world.objectCount(), 1);
    const std::string name = world.objectAsset(0).spec.name;
    EXPECT_EQ(r.at("objects_placed").at(0).get<std::string>(), name) << "trial " << t;
    const Eigen::Isometry3d pose = world.objectPose(0);
    const double above_table = pose.translation().z() - scene.table.topZ();
    EXPECT_NEAR(above_table, kRestingComHeight.at(name) + 0.001, 0.1e-3) << "trial " << t << " " << name;
    EXPECT_NEAR(world.objectBottomZ(0), scene.table.topZ() + 0.001, 0.1e-3) << "trial " << t << " " << name;
    EXPECT_GT(pose.linear()(2, 2), 0.9999) << "trial " << t << " " << name << " is not upright";
    EXPECT_TRUE(world.onTable(0)) << "trial " << t;
  }
}
