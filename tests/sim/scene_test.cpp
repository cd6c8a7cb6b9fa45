// Scene and object files: the shipped scenes are valid, and every kind of bad input is reported with the
// file, the key and what was expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "graspbench/sim/scene.hpp"

#include "support/test_scratch.hpp"

using namespace graspbench::sim;
namespace fs = std::filesystem;

namespace {

const std::string kSource = GRASPBENCH_SOURCE_DIR;

/// A scratch folder with a scene that refers to the shipped robot and to objects written next to it.
class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_.path();
    fs::copy_file(kSource + "/tests/data/objects/cube_50mm.obj", dir_ / "cube.obj");
  }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  std::string sceneWith(const std::string& object_yaml, const std::string& extra = "") {
    write("object.yaml", object_yaml);
    write("scene.yaml",
          "robot:\n  urdf: " + kSource + "/assets/robots/arm7/arm7.urdf\nobjects:\n  pool: [object.yaml]\n" + extra);
    return (dir_ / "scene.yaml").string();
  }
  static std::string all(const std::vector<Diagnostic>& d) {
    std::string out;
    for (const auto& x : d) out += x.str() + "\n";
    return out;
  }
  graspbench_test::ScratchDir scratch_;
  fs::path dir_;
};

const std::string kGoodObject = "mesh: cube.obj\nmass: 0.5\n";

}  // namespace

TEST(Scene, EveryShippedSceneIsValid) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(kSource + "/scenes")) {
    if (e.path().extension() != ".yaml") continue;
    ++count;
    EXPECT_TRUE(Scene::validate(e.path().string()).empty()) << e.path();
  }
  EXPECT_GE(count, 2);
}

/// The generated objects of each split that carry `fits`, from assets/objects/manifest.csv (make_objects writes it).
static std::map<std::string, std::set<std::string>> generatedFitsObjects() {
  std::map<std::string, std::set<std::string>> out;
  std::ifstream csv(kSource + "/assets/objects/manifest.csv");
  std::string line;
  std::getline(csv, line);  // header: name,split,...,class
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() > 2 && cells.back() == "fits") out[cells[1]].insert(cells[0]);
  }
  return out;
}

TEST(Scene, TrainValAndTestScenesDrawFromDisjointObjectSets) {
  // Calibrating on val must not see a training or a test object: the pools share no file and no object name.
  // Each pool holds every generated `fits` object of its split; objects a user adds beside them may join it.
  const auto generated = generatedFitsObjects();
  EXPECT_EQ(generated.at("train").size(), 24u);
  EXPECT_EQ(generated.at("val").size(), 13u);
  EXPECT_EQ(generated.at("test").size(), 14u);
  std::map<std::string, std::set<std::string>> names;
  for (const std::string split : {"train", "val", "default"}) {
    const Scene scene =
        Scene::load(kSource + "/scenes/" + (split == "default" ? "default" : split + "_single") + ".yaml");
    for (const auto& o : scene.objects) names[split].insert(o->spec.name);
    for (const auto& file : scene.object_files)
      EXPECT_NE(file.find(split == "default" ? "/objects/test/" : "/objects/" + split + "/"), std::string::npos)
          << file;
    for (const auto& n : generated.at(split == "default" ? "test" : split))
      EXPECT_EQ(names[split].count(n), 1u) << n << " is missing from the " << split << " scene";
  }
  for (const auto& [a, b] : {std::pair{"train", "val"}, {"train", "default"}, {"val", "default"}})
    for (const auto& n : names[a]) EXPECT_EQ(names[b].count(n), 0u) << n << " is in both " << a << " and " << b;
}

TEST(Scene, DefaultSceneUsesTheHeldOutObjectsAndAKinectCamera) {
  const Scene scene = Scene::load(kSource + "/scenes/default.yaml");
  ASSERT_FALSE(scene.objects.empty());
  for (const auto& file : scene.object_files) EXPECT_NE(file.find("/objects/test/"), std::string::npos) << file;
  EXPECT_EQ(scene.camera.width, 640);
  EXPECT_EQ(scene.camera.height, 480);
  EXPECT_NEAR(scene.camera.fx, 570.3, 1e-9);
  EXPECT_NEAR(scene.table.topZ(), 0.4, 1e-12);
  // The camera looks straight down at the table centre.
  const Eigen::Vector3d optical_axis = scene.camera.world_from_camera.linear().col(2);
  EXPECT_NEAR(optical_axis.z(), -1.0, 1e-9);
}

TEST_F(BadInput, ValidSceneHasNoDiagnostics) { EXPECT_EQ(all(Scene::validate(sceneWith(kGoodObject))), ""); }

TEST_F(BadInput, MissingMeshFileNamesTheFile) {
  const auto d = Scene::validate(sceneWith("mesh: nowhere.obj\nmass: 0.5\n"));
  ASSERT_FALSE(d.empty());
  EXPECT_NE(all(d).find("object.yaml"), std::string::npos) << all(d);
  EXPECT_NE(all(d).find("mesh file not found"), std::string::npos) << all(d);
  EXPECT_NE(all(d).find("nowhere.obj"), std::string::npos) << all(d);
}

TEST_F(BadInput, MalformedYamlGivesTheLine) {
  write("scene.yaml", "robot:\n  urdf: x.urdf\nobjects: [unclosed\n");
  const auto d = Scene::validate((dir_ / "scene.yaml").string());
  ASSERT_EQ(d.size(), 1u) << all(d);
  EXPECT_NE(d[0].message.find("malformed YAML"), std::string::npos);
  EXPECT_GE(d[0].line, 3);
}

TEST_F(BadInput, UnknownKeyIsAnErrorWithItsPath) {
  const auto d = Scene::validate(sceneWith(kGoodObject, "camera:\n  fxx: 500\n"));
  ASSERT_EQ(d.size(), 1u) << all(d);
  EXPECT_EQ(d[0].key, "camera.fxx");
  EXPECT_EQ(d[0].line, 6);
  EXPECT_NE(d[0].message.find("unknown key"), std::string::npos);
}

// Found by tests/fuzz/scene_fuzz and object_fuzz: yaml-cpp's conversion errors escaped Scene::load() and
// loadObjectSpec() instead of becoming diagnostics.
TEST_F(BadInput, NonScalarKeysAndListItemsAreDiagnosticsNotExceptions) {
  const std::string scene = sceneWith("mesh: cube.obj\nmass: 0.5\ntags: [box, {a: 1}]\n", "table:\n  ? [x]: 1\n");
  const auto d = Scene::validate(scene);
  ASSERT_EQ(d.size(), 2u) << all(d);
  EXPECT_EQ(d[0].key, "table.(key)");
  EXPECT_EQ(d[0].line, 6);
  EXPECT_EQ(d[1].key, "tags[1]");
  EXPECT_EQ(d[1].line, 3);
  EXPECT_THROW(Scene::load(scene), InputError);
  write("scene2.yaml", "robot:\n  urdf: " + kSource +
                           "/assets/robots/arm7/arm7.urdf\n  finger_joints: [{a: 1}, b]\n"
                           "objects:\n  pool: [object.yaml]\n");
  const auto d2 = Scene::validate((dir_ / "scene2.yaml").string());
  ASSERT_FALSE(d2.empty());
  EXPECT_EQ(d2[0].key, "robot.finger_joints") << all(d2);
  EXPECT_THROW(Scene::load((dir_ / "scene2.yaml").string()), InputError);
}

// A name longer than NAME_MAX made std::filesystem::exists throw out of validate(), which promises not to.
TEST_F(BadInput, OverlongFileNamesAreNotFoundNotExceptions) {
  const std::string name(300, 'a');
  write("object.yaml", "mesh: " + name + ".obj\nmass: 0.5\n");
  write("scene.yaml", "robot:\n  urdf: " + name + ".urdf\nobjects:\n  pool: [object.yaml, " + name + ".yaml]\n");
  const auto d = Scene::validate((dir_ / "scene.yaml").string());
  ASSERT_EQ(d.size(), 2u) << all(d);
  EXPECT_EQ(d[0].key, "robot.urdf");
  EXPECT_NE(d[0].message.find("file not found"), std::string::npos) << all(d);
  EXPECT_EQ(d[1].key, "objects.pool[1]");
  EXPECT_THROW(Scene::load((dir_ / "scene.yaml").string()), InputError);
  write("scene.yaml",
        "robot:\n  urdf: " + kSource + "/assets/robots/arm7/arm7.urdf\nobjects:\n  pool: [object.yaml]\n");
  const auto m = Scene::validate((dir_ / "scene.yaml").string());
  ASSERT_EQ(m.size(), 1u) << all(m);
  EXPECT_EQ(m[0].key, "mesh");
  EXPECT_NE(m[0].message.find("mesh file not found"), std::string::npos) << all(m);
}

TEST_F(BadInput, NegativeMassSaysWhatWasExpected) {
  const auto d = Scene::validate(sceneWith("mesh: cube.obj\nmass: -1\n"));
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d[0].key, "mass");
  EXPECT_NE(d[0].str().find("object.yaml:2: mass: expected > 0, got -1"), std::string::npos) << all(d);
}

TEST_F(BadInput, NanVertexIsRejected) {
  write("cube.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n");
  const auto d = Scene::validate(sceneWith(kGoodObject));
  ASSERT_FALSE(d.empty());
  EXPECT_NE(all(d).find("cube.obj"), std::string::npos) << all(d);
  EXPECT_NE(all(d).find("not finite"), std::string::npos) << all(d);
}

TEST_F(BadInput, ZeroVolumeMeshIsRejected) {
  write("cube.obj", "v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nf 1 2 3\nf 1 3 4\n");
  const auto d = Scene::validate(sceneWith(kGoodObject));
  ASSERT_FALSE(d.empty());
  EXPECT_NE(all(d).find("encloses no volume"), std::string::npos) << all(d);
}

TEST_F(BadInput, UrdfJointWithMissingParentIsReported) {
  sceneWith(kGoodObject);
  write("scene.yaml",
        "robot:\n  urdf: " + kSource + "/tests/data/urdf/missing_parent.urdf\nobjects:\n  pool: [object.yaml]\n");
  const auto d = Scene::validate((dir_ / "scene.yaml").string());
  ASSERT_FALSE(d.empty());
  EXPECT_NE(all(d).find("missing_parent.urdf"), std::string::npos) << all(d);
}

TEST_F(BadInput, BadCameraIsRejectedAtLoad) {
  const auto d = Scene::validate(sceneWith(kGoodObject, "camera:\n  fx: -5\n  cx: 900\n"));
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d[0].key, "camera");
  EXPECT_NE(d[0].message.find("fx"), std::string::npos) << all(d);
  EXPECT_THROW(Scene::load((dir_ / "scene.yaml").string()), InputError);
}

TEST_F(BadInput, EveryProblemIsReportedNotOnlyTheFirst) {
  const auto d = Scene::validate(
      sceneWith(kGoodObject, "physics:\n  timestep: 0\n  solver_iterations: -3\nplacement:\n  settle: 1\n"));
  EXPECT_EQ(d.size(), 3u) << all(d);
}

TEST_F(BadInput, ContentHashCoversEveryFileTheSceneLoads) {
  // A robot with a mesh visual, and an object whose OBJ names a material library: every file the scene pulls
  // in must move the hash that `trials --resume` compares, not only the scene file.
  std::ifstream arm(kSource + "/assets/robots/arm7/arm7.urdf");
  std::string urdf((std::istreambuf_iterator<char>(arm)), std::istreambuf_iterator<char>());
  const std::string base = "<link name=\"base\">";
  ASSERT_NE(urdf.find(base), std::string::npos);
  urdf.insert(urdf.find(base) + base.size(), "<visual><geometry><mesh filename=\"part.obj\"/></geometry></visual>");
  write("arm.urdf", urdf);
  fs::copy_file(dir_ / "cube.obj", dir_ / "part.obj");
  std::ifstream cube(dir_ / "cube.obj");
  write("cube.obj",
        "mtllib cube.mtl\n" + std::string((std::istreambuf_iterator<char>(cube)), std::istreambuf_iterator<char>()));
  write("cube.mtl", "newmtl blue\nKd 0.1 0.2 0.9\n");
  write("object.yaml", kGoodObject);
  write("scene.yaml", "robot:\n  urdf: arm.urdf\nobjects:\n  pool: [object.yaml]\n");
  const std::string scene_file = (dir_ / "scene.yaml").string();

  const Scene scene = Scene::load(scene_file);
  std::set<std::string> names;
  for (const auto& f : scene.loadedFiles()) names.insert(f.filename().string());
  EXPECT_EQ(names,
            (std::set<std::string>{"scene.yaml", "arm.urdf", "part.obj", "object.yaml", "cube.obj", "cube.mtl"}));

  std::set<std::string> hashes{scene.contentHash()};
  EXPECT_EQ(Scene::load(scene_file).contentHash(), scene.contentHash());  // unchanged files, same hash
  for (const char* file : {"scene.yaml", "arm.urdf", "part.obj", "object.yaml", "cube.obj", "cube.mtl"}) {
    // A comment: the file still loads the same way, only its bytes differ.
    std::ofstream(dir_ / file, std::ios::app)
        << (fs::path(file).extension() == ".urdf" ? "\n<!-- changed -->\n" : "\n# changed\n");
    EXPECT_TRUE(hashes.insert(Scene::load(scene_file).contentHash()).second) << file << " did not change the hash";
  }
}

TEST_F(BadInput, PackagePathsMustBeAListOfExistingFolders) {
  write("object.yaml", kGoodObject);
  fs::create_directories(dir_ / "ws");
  auto scene = [&](const std::string& paths) {
    write("scene.yaml", "robot:\n  urdf: " + kSource + "/assets/robots/arm7/arm7.urdf\n  package_paths: " + paths +
                            "\nobjects:\n  pool: [object.yaml]\n");
    return (dir_ / "scene.yaml").string();
  };
  EXPECT_EQ(all(Scene::validate(scene("[ws]"))), "");
  EXPECT_EQ(Scene::load(scene("[ws]")).robot.package_paths,
            std::vector<std::string>{(dir_ / "ws").lexically_normal().string()});
  const auto missing = Scene::validate(scene("[ws, no_such_folder]"));
  ASSERT_EQ(missing.size(), 1u) << all(missing);
  EXPECT_EQ(missing[0].key, "robot.package_paths[1]");
  EXPECT_EQ(missing[0].line, 3);
  EXPECT_NE(missing[0].message.find("folder not found: " + (dir_ / "no_such_folder").string()), std::string::npos)
      << all(missing);
  const auto not_a_list = Scene::validate(scene("ws"));
  ASSERT_EQ(not_a_list.size(), 1u) << all(not_a_list);
  EXPECT_EQ(not_a_list[0].key, "robot.package_paths");
  EXPECT_NE(not_a_list[0].message.find("expected a list of folders"), std::string::npos);
}
