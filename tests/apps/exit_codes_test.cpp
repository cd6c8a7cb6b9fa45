// The graspbench program's contract for bad input: a message naming the file and problem, exit code 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/test_scratch.hpp"
#include "support/cli_run.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSource = GRASPBENCH_SOURCE_DIR;
using Result = graspbench_test::CliResult;
const auto run = graspbench_test::runGraspbench;

class CliBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_.path();
    fs::copy_file(kSource + "/tests/data/objects/cube_50mm.obj", dir_ / "cube.obj");
  }
  std::string scene(const std::string& object_yaml,
                    const std::string& urdf = kSource + "/assets/robots/arm7/arm7.urdf") {
    std::ofstream(dir_ / "object.yaml") << object_yaml;
    std::ofstream(dir_ / "scene.yaml") << "robot:\n  urdf: " << urdf << "\nobjects:\n  pool: [object.yaml]\n";
    return (dir_ / "scene.yaml").string();
  }
  graspbench_test::ScratchDir scratch_;
  fs::path dir_;
};

}  // namespace

TEST_F(CliBadInput, ValidSceneExitsZero) {
  const Result r = run("scene validate " + scene("mesh: cube.obj\nmass: 0.5\n"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("valid"), std::string::npos);
}

TEST_F(CliBadInput, EachBadInputExitsTwoNamingTheProblem) {
  struct Case {
    std::string object_yaml, mesh, urdf, expect_file, expect_text;
  };
  const std::string urdf = kSource + "/assets/robots/arm7/arm7.urdf";
  const std::vector<Case> cases = {
      {"mesh: missing.obj\nmass: 0.5\n", "", urdf, "object.yaml", "mesh file not found"},
      {"mesh: cube.obj\nmass: [0.5\n", "", urdf, "object.yaml", "malformed YAML"},
      {"mesh: cube.obj\nmass: 0.5\ncolour: [1, 0, 0]\n", "", urdf, "object.yaml", "colour: unknown key"},
      {"mesh: cube.obj\nmass: -1\n", "", urdf, "object.yaml", "mass: expected > 0, got -1"},
      {"mesh: nan.obj\nmass: 0.5\n", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n", urdf,
       "nan.obj", "not finite"},
      {"mesh: flat.obj\nmass: 0.5\n", "v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nf 1 2 3\nf 1 3 4\n", urdf,
       "flat.obj", "encloses no volume"},
      {"mesh: cube.obj\nmass: 0.5\n", "", kSource + "/tests/data/urdf/missing_parent.urdf", "missing_parent.urdf",
       "parent"},
  };
  for (const Case& c : cases) {
    if (!c.mesh.empty())
      std::ofstream(dir_ / (c.object_yaml.find("nan.obj") != std::string::npos ? "nan.obj" : "flat.obj")) << c.mesh;
    const Result r = run("scene validate " + scene(c.object_yaml, c.urdf));
    EXPECT_EQ(r.code, 2) << c.expect_text << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect_file), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.expect_text), std::string::npos) << r.output;
  }
}

TEST(Cli, MissingSceneAndBadArgumentsExitTwo) {
  EXPECT_EQ(run("pick --scene /nonexistent/scene.yaml").code, 2);
  EXPECT_EQ(run("pick --scene " + kSource + "/scenes/default.yaml --count 0").code, 2);
  EXPECT_EQ(run("no-such-command").code, 2);
  EXPECT_EQ(run("--help").code, 0);
}

TEST(Cli, BadShardsAndMergeInputsExitTwoNamingTheProblem) {
  const graspbench_test::ScratchDir scratch("cli_shard");
  const std::string merged = (scratch / "merged").string();
  const std::string scene =
      " --scene " + kSource + "/scenes/default.yaml --trials 4 --out " + (scratch / "shard").string();
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"trials" + scene + " --shard 4/4", "--shard: expected i/n with 0 <= i < n, got 4/4"},
      {"trials" + scene + " --shard 1-4", "--shard: expected i/n (e.g. 0/2), got '1-4'"},
      {"trials" + scene + " --shard 0/5", "more shards than the 4 trials"},
      // The clearance must leave the pads somewhere to go inside arm7's 80 mm stroke.
      {"trials" + scene + " --pad-side-clearance 0.04", "--pad-side-clearance: expected metres in [0, 0.040000)"},
      {"trials" + scene + " --pad-side-clearance -0.001", "got -0.001000"},
      {"merge --out " + merged + " /nonexistent/shard-0-of-2", "/nonexistent/shard-0-of-2: shard folder not found"},
      {"merge --out " + merged, "give the shard folders"},
      {"merge --datagen /nonexistent/data", "/nonexistent/data: --datagen: no such folder"},
      {"merge --datagen " + kSource + "/scenes", "no shard-i-of-n folders"},
      {"datagen --scene " + kSource + "/scenes/default.yaml " + kSource + "/scenes/packed.yaml --images 2 --out " +
           merged,
       "--images: expected one count per --scene (2), got 1"},
      {"datagen --scene " + kSource + "/scenes/default.yaml " + kSource +
           "/tests/data/scenes/cube_scene_camera.yaml --images 1 1 --out " + merged,
       "cube_scene_camera.yaml: camera intrinsics 320x240"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
  }
}

TEST(Cli, BadCompareInputsExitTwoNamingTheProblem) {
  const graspbench_test::ScratchDir scratch("cli_compare");
  const std::string out = " --out " + (scratch / "out").string();
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"compare" + out, "give run folders (DIR or LABEL=DIR) or --detectors with --scenes"},
      {"compare" + out + " /nonexistent/run", "/nonexistent/run/summary.json: no such file"},
      {"compare" + out + " --detectors analytic", "--detectors needs --scenes"},
      {"compare" + out + " --detectors nosuch --scenes " + kSource + "/scenes/default.yaml",
       "unknown detector 'nosuch'"},
      {"compare" + out + " --detectors analytic --scenes " + kSource +
           "/scenes/default.yaml --model dsgd=/nonexistent.dsgd",
       "/nonexistent.dsgd: --model dsgd: no such file"},
      {"compare" + out + " --detectors analytic --scenes " + kSource + "/scenes/default.yaml --trials 0",
       "--trials: expected > 0, got 0"},
      {"compare" + out + " " + kSource + "/scenes --alpha 1.5", "--alpha: expected (0, 1), got 1.5"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
  }
}
