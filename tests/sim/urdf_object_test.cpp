// URDF objects: values read exactly as the file states them (mass, inertia and its frame, scale, origins,
// pybullet's <contact> coefficients), multi-part collision meshes as one hull per OBJ group, primitives, tags from a
// sidecar or the scene, the scene hash over every file, and bad input named by file, element, line and expectation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "graspbench/sim/object_asset.hpp"
#include "graspbench/sim/scene.hpp"

#include "support/test_scratch.hpp"

using namespace graspbench::sim;
namespace fs = std::filesystem;

namespace {

const std::string kSource = GRASPBENCH_SOURCE_DIR;
const fs::path kSet = fs::path(kSource) / "tests/data/objects/urdf_set";
const std::string kArm = kSource + "/assets/robots/arm7/arm7.urdf";

Eigen::AlignedBox3d boundsOf(const ConvexPiece& piece, const Eigen::Vector3d& shift = Eigen::Vector3d::Zero()) {
  Eigen::AlignedBox3d box;
  for (const auto& v : piece) box.extend(Eigen::Vector3d(v + shift));
  return box;
}

void expectBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double tol) {
  EXPECT_LT((box.min() - lo).cwiseAbs().maxCoeff(), tol) << box.min().transpose() << " vs " << lo.transpose();
  EXPECT_LT((box.max() - hi).cwiseAbs().maxCoeff(), tol) << box.max().transpose() << " vs " << hi.transpose();
}

/// Signed volume enclosed by a triangle mesh: positive when every triangle is wound counter-clockwise from outside.
double signedVolume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  return v;
}

std::string all(const InputError& e) { return e.what(); }

/// Writes files into a scratch folder and loads URDF objects from it.
class UrdfFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_.path();
    fs::copy_file(kSource + "/tests/data/objects/cube_50mm.obj", dir_ / "cube.obj");
  }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  /// A single-link URDF: `link_body` goes inside <link name="thing">.
  std::string urdf(const std::string& link_body, const std::string& name = "thing.urdf") {
    return write(name, "<?xml version=\"1.0\"?>\n<robot name=\"thing\">\n  <link name=\"thing\">\n" + link_body +
                           "  </link>\n</robot>\n");
  }
  /// An <inertial> and a cube collision, the minimum a valid object needs.
  static std::string basics(const std::string& extra = "") {
    return "    <inertial>\n      <mass value=\"0.5\"/>\n"
           "      <inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" izz=\"1e-4\"/>\n    </inertial>\n"
           "    <collision><geometry><mesh filename=\"cube.obj\"/></geometry></collision>\n" +
           extra;
  }
  /// The first diagnostic of loading `file`; fails the test when it loads.
  Diagnostic firstProblem(const std::string& file) {
    try {
      loadUrdfObjectAsset(file);
    } catch (const InputError& e) {
      EXPECT_FALSE(e.diagnostics().empty());
      if (!e.diagnostics().empty()) return e.diagnostics().front();
    }
    ADD_FAILURE() << file << " loaded";
    return {};
  }
  graspbench_test::ScratchDir scratch_;
  fs::path dir_;
};

}  // namespace

TEST(UrdfObject, StepBlockReadsItsInertialExactlyAndItsTwoCollisionGroupsAsTwoHulls) {
  const ObjectAsset a = loadObjectAsset((kSet / "step_block.urdf").string());  // dispatched on the extension
  EXPECT_EQ(a.spec.format, ObjectFormat::Urdf);
  EXPECT_EQ(a.spec.name, "step_block");  // the file's stem; its sidecar gives no name
  EXPECT_EQ(a.spec.urdf_link, "base_link");
  EXPECT_EQ(a.spec.tags, (std::vector<std::string>{"block", "fits"}));
  EXPECT_EQ(a.spec.tags_path, (kSet / "step_block.tags.yaml").string());
  EXPECT_EQ(a.spec.sourcePath(), (kSet / "step_block.urdf").string());
  EXPECT_EQ(a.spec.urdf_mesh_paths, (std::vector<std::string>{(kSet / "step_block.obj").string(),
                                                              (kSet / "step_block_collision.obj").string()}));
  // The numbers of the file, bit for bit.
  EXPECT_EQ(a.mass, 0.1);
  EXPECT_EQ(a.mesh_offset, Eigen::Vector3d(0.008571429, 0, 0.02071429));
  Eigen::Matrix3d inertia;
  inertia << 3.375850e-05, 0, -1.224490e-05, 0, 6.641156e-05, 0, -1.224490e-05, 0, 5.931973e-05;
  EXPECT_EQ(a.inertia, inertia);
  // No <contact>: pybullet's defaults.
  EXPECT_EQ(a.spec.friction, 0.5);
  EXPECT_EQ(a.spec.rolling_friction, 0.0);
  EXPECT_EQ(a.spec.spinning_friction, 0.0);
  EXPECT_EQ(a.spec.restitution, 0.0);
  EXPECT_EQ(a.spec.collision, CollisionModel::ConvexParts);

  // One hull per OBJ group, in file order, where the groups are (link frame = body frame + COM).
  ASSERT_EQ(a.collision_pieces.size(), 2u);
  expectBox(boundsOf(a.collision_pieces[0], a.mesh_offset), {-0.04, -0.02, 0}, {0.04, 0.02, 0.02}, 1e-7);
  expectBox(boundsOf(a.collision_pieces[1], a.mesh_offset), {0, -0.02, 0.02}, {0.04, 0.02, 0.05}, 1e-7);
  EXPECT_EQ(a.collision_pieces[0].size(), 8u);
  // The visual is the L mesh, coloured by its material library.
  expectBox(a.mesh.bounds(), Eigen::Vector3d(-0.04, -0.02, 0) - a.mesh_offset,
            Eigen::Vector3d(0.04, 0.02, 0.05) - a.mesh_offset, 1e-7);
  EXPECT_NEAR((a.extent - Eigen::Vector3d(0.08, 0.04, 0.05)).norm(), 0.0, 1e-7);
  ASSERT_TRUE(a.mesh.material_color);
  EXPECT_LT((*a.mesh.material_color - Eigen::Vector3d(0.72, 0.52, 0.30)).norm(), 1e-6);

  // Cross-check of the data set: the file's mass properties are those of its two boxes at uniform density.
  const Eigen::Vector3d size[2] = {{0.08, 0.04, 0.02}, {0.04, 0.04, 0.03}};
  const Eigen::Vector3d centre[2] = {{0, 0, 0.01}, {0.02, 0, 0.035}};
  const double volume[2] = {size[0].prod(), size[1].prod()};
  const Eigen::Vector3d com = (volume[0] * centre[0] + volume[1] * centre[1]) / (volume[0] + volume[1]);
  EXPECT_LT((com - a.mesh_offset).norm(), 5e-9);  // the file gives 7 significant digits
  Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 2; ++k) {
    const double m = 0.1 * volume[k] / (volume[0] + volume[1]);
    const Eigen::Vector3d s2 = size[k].cwiseAbs2(), d = centre[k] - com;
    expected +=
        m / 12 * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()).asDiagonal().toDenseMatrix();
    expected += m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  EXPECT_LT((expected - a.inertia).cwiseAbs().maxCoeff(), 1e-11);
}

TEST(UrdfObject, SoapBarReadsPybulletContactScaleOriginAndMaterial) {
  const ObjectAsset a = loadUrdfObjectAsset((kSet / "soap_bar.urdf").string());
  EXPECT_EQ(a.spec.friction, 0.9);
  EXPECT_EQ(a.spec.rolling_friction, 0.001);
  EXPECT_EQ(a.spec.spinning_friction, 0.002);
  EXPECT_EQ(a.spec.restitution, 0.05);
  EXPECT_EQ(a.spec.name, "soap_bar");
  EXPECT_EQ(a.spec.tags, (std::vector<std::string>{"soap", "fits"}));
  EXPECT_EQ(a.mass, 0.12);
  EXPECT_EQ(a.mesh_offset, Eigen::Vector3d(0, 0, 0.0125));
  EXPECT_EQ(a.inertia, Eigen::Vector3d(2.65e-05, 5.525e-05, 6.925e-05).asDiagonal().toDenseMatrix());
  // 25 x 45 x 70 mm standing on its end, scaled by 0.001 and turned 90 degrees about y: 70 x 45 x 25 mm lying
  // flat with its bottom face on the link origin.
  ASSERT_EQ(a.collision_pieces.size(), 1u);
  EXPECT_EQ(a.collision_pieces[0].size(), 8u);
  expectBox(boundsOf(a.collision_pieces[0], a.mesh_offset), {-0.035, -0.0225, 0}, {0.035, 0.0225, 0.025}, 1e-9);
  expectBox(a.mesh.bounds(), {-0.035, -0.0225, -0.0125}, {0.035, 0.0225, 0.0125}, 1e-9);
  // The URDF's <material> colours the object.
  ASSERT_TRUE(a.mesh.material_color);
  EXPECT_LT((*a.mesh.material_color - Eigen::Vector3d(0.85, 0.88, 0.95)).norm(), 1e-7);  // urdfdom keeps floats
  EXPECT_EQ(a.spec.color, *a.mesh.material_color);
  EXPECT_GT(signedVolume(a.mesh), 0.0);
  EXPECT_NEAR(signedVolume(a.mesh), 0.07 * 0.045 * 0.025, 1e-12);
}

TEST(UrdfObject, CylinderPrimitiveIsA64GonPrismAndAMaterialByNameColoursIt) {
  const ObjectAsset a = loadUrdfObjectAsset((kSet / "can.urdf").string());
  EXPECT_EQ(a.spec.name, "can");
  EXPECT_TRUE(a.spec.tags.empty());  // no sidecar: the scene gives its tags
  EXPECT_TRUE(a.spec.tags_path.empty());
  EXPECT_TRUE(a.spec.urdf_mesh_paths.empty());
  EXPECT_TRUE(a.spec.mesh_path.empty());
  EXPECT_EQ(a.mass, 0.25);
  EXPECT_EQ(a.mesh_offset, Eigen::Vector3d::Zero());
  EXPECT_EQ(a.inertia, Eigen::Vector3d(2.6458333e-04, 2.6458333e-04, 1.125e-04).asDiagonal().toDenseMatrix());
  ASSERT_EQ(a.collision_pieces.size(), 1u);
  const ConvexPiece& hull = a.collision_pieces[0];
  EXPECT_EQ(hull.size(), 128u);
  for (const auto& v : hull) {
    EXPECT_NEAR(std::abs(v.z()), 0.05, 1e-15);
    EXPECT_NEAR(std::hypot(v.x(), v.y()), 0.03, 1e-15);
  }
  ASSERT_TRUE(a.mesh.material_color);
  EXPECT_LT((*a.mesh.material_color - Eigen::Vector3d(0.8, 0.15, 0.1)).norm(),
            1e-7);  // robot-level <material name="red">
  // A closed prism: its enclosed volume is the 64-gon's area times the length.
  const double polygon_area = 0.5 * 64 * 0.03 * 0.03 * std::sin(2 * M_PI / 64);
  EXPECT_NEAR(signedVolume(a.mesh), polygon_area * 0.1, 1e-12);
}

TEST_F(UrdfFiles, InertialOriginRotatesTheTensorIntoTheLinkFrame) {
  // Principal moments 1, 2, 3 (x 1e-4) in an <inertial> frame turned 90 degrees about z: x and y swap.
  const std::string file = urdf(
      "    <inertial>\n      <origin xyz=\"0.01 -0.02 0.03\" rpy=\"0 0 1.5707963267948966\"/>\n      <mass "
      "value=\"2\"/>\n"
      "      <inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"2e-4\" iyz=\"0\" izz=\"3e-4\"/>\n    </inertial>\n"
      "    <collision><geometry><box size=\"0.04 0.06 0.08\"/></geometry></collision>\n");
  const ObjectAsset a = loadUrdfObjectAsset(file);
  EXPECT_EQ(a.mass, 2.0);
  EXPECT_EQ(a.mesh_offset, Eigen::Vector3d(0.01, -0.02, 0.03));
  EXPECT_LT((a.inertia - Eigen::Vector3d(2e-4, 1e-4, 3e-4).asDiagonal().toDenseMatrix()).cwiseAbs().maxCoeff(), 1e-18);
  // Box primitive: its 8 corners, exactly, about the link origin; without a <visual> it is drawn from it.
  ASSERT_EQ(a.collision_pieces.size(), 1u);
  EXPECT_EQ(a.collision_pieces[0].size(), 8u);
  expectBox(boundsOf(a.collision_pieces[0], a.mesh_offset), {-0.02, -0.03, -0.04}, {0.02, 0.03, 0.04}, 1e-15);
  expectBox(a.mesh.bounds(), Eigen::Vector3d(-0.02, -0.03, -0.04) - a.mesh_offset,
            Eigen::Vector3d(0.02, 0.03, 0.04) - a.mesh_offset, 1e-15);
  EXPECT_NEAR(signedVolume(a.mesh), 0.04 * 0.06 * 0.08, 1e-15);
}

TEST_F(UrdfFiles, MeshScaleIsPerAxisAndAMirroringScaleKeepsTheMeshOutward) {
  // The 50 mm cube (origin at its bottom centre) stretched to 100 x 50 x 25 mm and mirrored in z.
  const std::string file = urdf(
      "    <inertial><mass value=\"0.3\"/><inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" "
      "izz=\"1e-4\"/></inertial>\n"
      "    <visual><origin xyz=\"0 0 0.1\"/><geometry><mesh filename=\"cube.obj\" scale=\"2 1 "
      "-0.5\"/></geometry></visual>\n"
      "    <collision><origin xyz=\"0 0 0.1\"/><geometry><mesh filename=\"cube.obj\" scale=\"2 1 "
      "-0.5\"/></geometry></collision>\n");
  const ObjectAsset a = loadUrdfObjectAsset(file);
  expectBox(a.mesh.bounds(), {-0.05, -0.025, 0.075}, {0.05, 0.025, 0.1}, 1e-7);
  expectBox(boundsOf(a.collision_pieces.at(0)), {-0.05, -0.025, 0.075}, {0.05, 0.025, 0.1}, 1e-7);
  EXPECT_NEAR(signedVolume(a.mesh), 0.1 * 0.05 * 0.025, 1e-9);  // positive: still wound outward
  for (size_t i = 0; i < a.mesh.vertices.size(); ++i) {         // normals follow the mirror: the bottom face looks down
    const Eigen::Vector3d& n = a.mesh.normals[i];
    EXPECT_NEAR(n.norm(), 1.0, 1e-9);
    if (std::abs(a.mesh.vertices[i].z() - 0.075) < 1e-7 && std::abs(n.z()) > 0.5) {
      EXPECT_LT(n.z(), 0);
    }
  }
}

TEST_F(UrdfFiles, ObjGroupsWrittenWithGAreConvexPartsToo) {
  // The step block's collision mesh with `g` instead of `o` groups (both forms occur in decomposition outputs).
  std::ifstream in(kSet / "step_block_collision.obj");
  std::string obj, line;
  while (std::getline(in, line)) obj += (line.rfind("o ", 0) == 0 ? "g " + line.substr(2) : line) + "\n";
  write("parts.obj", obj);
  const ObjectAsset a =
      loadUrdfObjectAsset(urdf("    <inertial><mass value=\"0.1\"/><inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" "
                               "iyy=\"1e-4\" iyz=\"0\" izz=\"1e-4\"/></inertial>\n"
                               "    <collision><geometry><mesh filename=\"parts.obj\"/></geometry></collision>\n"));
  ASSERT_EQ(a.collision_pieces.size(), 2u);
  expectBox(boundsOf(a.collision_pieces[0]), {-0.04, -0.02, 0}, {0.04, 0.02, 0.02}, 1e-7);
  expectBox(boundsOf(a.collision_pieces[1]), {0, -0.02, 0.02}, {0.04, 0.02, 0.05}, 1e-7);
}

TEST_F(UrdfFiles, SpherePrimitiveLiesOnItsRadius) {
  const ObjectAsset a =
      loadUrdfObjectAsset(urdf("    <inertial><mass value=\"0.1\"/><inertia ixx=\"1e-5\" ixy=\"0\" ixz=\"0\" "
                               "iyy=\"1e-5\" iyz=\"0\" izz=\"1e-5\"/></inertial>\n"
                               "    <collision><geometry><sphere radius=\"0.025\"/></geometry></collision>\n"));
  ASSERT_EQ(a.collision_pieces.size(), 1u);
  for (const auto& v : a.collision_pieces[0]) EXPECT_NEAR(v.norm(), 0.025, 1e-15);
  EXPECT_NEAR(boundsOf(a.collision_pieces[0]).min().z(), -0.025, 1e-15);  // poles included: it rests at its radius
  EXPECT_GT(signedVolume(a.mesh), 0.99 * 4.0 / 3.0 * M_PI * std::pow(0.025, 3));
}

TEST_F(UrdfFiles, UnmodelledContactElementsAreIgnoredAndTheFirstValueWins) {
  const ObjectAsset a = loadUrdfObjectAsset(
      urdf("    <contact>\n      <lateral_friction value=\"1.2\"/>\n      <lateral_friction value=\"0.1\"/>\n"
           "      <contact_erp value=\"0.2\"/>\n      <stiffness value=\"3000\"/>\n    </contact>\n" +
           basics()));
  EXPECT_EQ(a.spec.friction, 1.2);
  EXPECT_EQ(a.spec.rolling_friction, 0.0);
}

TEST_F(UrdfFiles, MultiLinkUrdfIsRefusedWithTheFileAndTheLinkCount) {
  const std::string file =
      write("two.urdf",
            "<robot name=\"pair\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n"
            "  <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n</robot>\n");
  const Diagnostic d = firstProblem(file);
  EXPECT_EQ(d.file, file);
  EXPECT_EQ(d.line, 1);
  EXPECT_NE(d.message.find("2 links (a, b), expected exactly one"), std::string::npos) << d.str();
}

TEST_F(UrdfFiles, ErrorsNameTheElementItsLineAndWhatWasExpected) {
  struct Case {
    std::string body, key, message;
    int line;
  };
  const std::vector<Case> cases = {
      {"    <contact><lateral_friction value=\"-0.2\"/></contact>\n" + basics(),
       "link 'thing' <contact><lateral_friction>", "value: expected a number >= 0, got '-0.2'", 4},
      {"    <contact>\n      <rolling_friction value=\"0.1x\"/>\n    </contact>\n" + basics(),
       "link 'thing' <contact><rolling_friction>", "value: expected a number >= 0, got '0.1x'", 5},
      {"    <contact><spinning_friction/></contact>\n" + basics(), "link 'thing' <contact><spinning_friction>",
       "missing attribute value (expected a number >= 0)", 4},
      {"    <contact><restitution value=\"1.5\"/></contact>\n" + basics(), "link 'thing' <contact><restitution>",
       "value: expected a number in [0, 1], got '1.5'", 4},
      {"    <collision><geometry><mesh filename=\"cube.obj\"/></geometry></collision>\n", "link 'thing'",
       "missing <inertial>", 3},
      {"    <inertial><mass value=\"0.5\"/><inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" "
       "izz=\"1e-4\"/></inertial>\n",
       "link 'thing'", "missing <collision>", 3},
      {"    <inertial>\n      <mass value=\"0\"/>\n      <inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" "
       "iyz=\"0\" izz=\"1e-4\"/>\n"
       "    </inertial>\n    <collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision>\n",
       "link 'thing' <inertial><mass>", "value: expected a mass > 0 kg, got 0", 5},
      {"    <inertial>\n      <mass value=\"1\"/>\n      <inertia ixx=\"1e-4\" ixy=\"2e-4\" ixz=\"0\" iyy=\"1e-4\" "
       "iyz=\"0\" izz=\"1e-4\"/>\n"
       "    </inertial>\n    <collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision>\n",
       "link 'thing' <inertial><inertia>", "expected a positive definite tensor, got principal moments -0.0001", 6},
      {"    <inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" "
       "izz=\"1\"/></inertial>\n"
       "    <collision><geometry><box size=\"1e300 0.1 0.1\"/></geometry></collision>\n",
       "link 'thing' <collision>", "size: expected finite lengths within 100 m", 5},
  };
  for (const Case& c : cases) {
    const Diagnostic d = firstProblem(urdf(c.body));
    EXPECT_EQ(d.file, (dir_ / "thing.urdf").string());
    EXPECT_EQ(d.key, c.key) << d.str();
    EXPECT_EQ(d.line, c.line) << d.str();
    EXPECT_NE(d.message.find(c.message), std::string::npos) << d.str() << "\nexpected: " << c.message;
  }
}

TEST_F(UrdfFiles, EveryProblemIsReportedAndUrdfdomsOwnErrorsKeepTheFile) {
  try {
    loadUrdfObjectAsset(urdf("    <contact><lateral_friction value=\"x\"/><restitution value=\"-1\"/></contact>\n"));
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.diagnostics().size(), 4u) << all(e);  // no inertial, no collision, two contact values
  }
  try {
    loadUrdfObjectAsset(
        urdf("    <inertial><mass value=\"0\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" "
             "izz=\"1\"/></inertial>\n"));
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.diagnostics().size(), 2u) << all(e);  // no collision, and mass 0
  }
  const Diagnostic missing_mesh =
      firstProblem(urdf(basics("    <visual><geometry><mesh filename=\"nowhere.obj\"/></geometry></visual>\n")));
  EXPECT_EQ(missing_mesh.file, (dir_ / "thing.urdf").string());
  EXPECT_NE(missing_mesh.message.find("nowhere.obj"), std::string::npos) << missing_mesh.str();
  EXPECT_NE(missing_mesh.message.find("not found"), std::string::npos) << missing_mesh.str();
  const Diagnostic malformed = firstProblem(write("bad.urdf", "<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n"));
  EXPECT_NE(malformed.message.find("malformed XML"), std::string::npos) << malformed.str();
  EXPECT_GE(malformed.line, 1);
  // TinyXML would read past the end of text that is not UTF-8 (a fuzz finding): refused with its line first.
  const Diagnostic not_utf8 =
      firstProblem(write("latin1.urdf", "<robot name=\"x\">\n  <link name=\"caf\xe9\"/>\n</robot>\n"));
  EXPECT_EQ(not_utf8.line, 2) << not_utf8.str();
  EXPECT_NE(not_utf8.message.find("malformed XML: column 18: byte 0xE9 is not well-formed UTF-8"), std::string::npos)
      << not_utf8.str();
  const Diagnostic not_urdf = firstProblem(write("plain.urdf", "<object/>\n"));
  EXPECT_NE(not_urdf.message.find("<robot>"), std::string::npos) << not_urdf.str();
}

TEST_F(UrdfFiles, SidecarGivesNameAndTagsAndRefusesUnknownKeys) {
  const std::string file = urdf(basics());
  write("thing.tags.yaml", "name: my_thing\ntags: [toy, fits]\n");
  const ObjectAsset a = loadUrdfObjectAsset(file);
  EXPECT_EQ(a.spec.name, "my_thing");
  EXPECT_EQ(a.spec.tags, (std::vector<std::string>{"toy", "fits"}));
  EXPECT_TRUE(a.hasTag("fits"));
  write("thing.tags.yaml", "name: my_thing\ntag: [toy]\n");
  const Diagnostic d = firstProblem(file);
  EXPECT_EQ(d.file, (dir_ / "thing.tags.yaml").string());
  EXPECT_EQ(d.key, "tag");
  EXPECT_EQ(d.line, 2);
  EXPECT_NE(d.message.find("unknown key (expected one of: name, tags)"), std::string::npos) << d.str();
}

TEST(UrdfObjectFiles, SidecarAndUrdfNamesAreRecognised) {
  EXPECT_TRUE(isUrdfFile("/a/b/mug.URDF"));
  EXPECT_FALSE(isUrdfFile("/a/b/mug.urdf.yaml"));
  EXPECT_TRUE(isTagsSidecar("/a/b/mug.tags.yaml"));
  EXPECT_FALSE(isTagsSidecar("/a/b/mug.yaml"));
  EXPECT_FALSE(isTagsSidecar("/a/b/.tags.yaml"));
  EXPECT_EQ(urdfTagsSidecarPath("/a/b/mug.urdf"), "/a/b/mug.tags.yaml");
}

// The scene's pool: URDF files by path, folder or {urdf, tags}; tags join the sidecar's; require_tags sees both.
TEST(UrdfObjectScene, PoolEntriesAddTagsAndRequireTagsSeesThem) {
  const Scene scene = Scene::load(kSource + "/tests/data/scenes/urdf_objects.yaml");
  ASSERT_EQ(scene.objects.size(), 3u);
  std::map<std::string, std::vector<std::string>> tags;
  for (const auto& o : scene.objects) tags[o->spec.name] = o->spec.tags;
  EXPECT_EQ(tags["can"], (std::vector<std::string>{"can", "fits"}));        // from the pool entry
  EXPECT_EQ(tags["soap_bar"], (std::vector<std::string>{"soap", "fits"}));  // from its sidecar
  EXPECT_EQ(tags["step_block"], (std::vector<std::string>{"block", "fits"}));
}

class UrdfScene : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_.path();
    fs::create_directories(dir_ / "set");
    for (const auto& e : fs::directory_iterator(kSet)) fs::copy_file(e.path(), dir_ / "set" / e.path().filename());
  }
  std::string scene(const std::string& objects) {
    std::ofstream(dir_ / "scene.yaml") << "robot:\n  urdf: " << kArm << "\nobjects:\n" << objects;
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

TEST_F(UrdfScene, FolderEntryTakesTheUrdfsNotTheirSidecarsAndRequireTagsFilters) {
  // The folder holds 3 URDFs, 2 sidecars and meshes: 3 objects; the can has no tags here, so [fits] keeps 2.
  const Scene all_three = Scene::load(scene("  pool: [set]\n"));
  EXPECT_EQ(all_three.objects.size(), 3u);
  const Scene fits = Scene::load(scene("  pool: [set]\n  require_tags: [fits]\n"));
  ASSERT_EQ(fits.objects.size(), 2u);
  for (const auto& o : fits.objects) EXPECT_NE(o->spec.name, "can");
  // Tags from the scene and from the sidecar together.
  const Scene both = Scene::load(
      scene("  pool:\n    - {urdf: set/step_block.urdf, tags: [wooden, fits]}\n  require_tags: [block, wooden]\n"));
  ASSERT_EQ(both.objects.size(), 1u);
  EXPECT_EQ(both.objects[0]->spec.tags, (std::vector<std::string>{"block", "fits", "wooden"}));
  // A glob over the folder's *.yaml matches only sidecars, which are never objects.
  const auto d = Scene::validate(scene("  pool: [set/*.yaml]\n"));
  ASSERT_EQ(d.size(), 1u) << all(d);
  EXPECT_EQ(d[0].key, "objects.pool[0]");
  EXPECT_NE(d[0].message.find("matches no object file"), std::string::npos) << all(d);
}

TEST_F(UrdfScene, BadPoolEntriesAreNamed) {
  const auto d =
      Scene::validate(scene("  pool:\n    - set/soap_bar.tags.yaml\n    - {urdf: set/can.urdf, tgs: [x]}\n"
                            "    - {urdf: set/step_block.obj}\n    - {urdf: set/none.urdf}\n    - {tags: [a]}\n"
                            "    - {urdf: set/can.urdf, tags: [[a]]}\n"));
  ASSERT_EQ(d.size(), 6u) << all(d);
  EXPECT_EQ(d[0].key, "objects.pool[0]");
  EXPECT_NE(d[0].message.find("tags sidecar, not an object"), std::string::npos) << all(d);
  EXPECT_EQ(d[1].key, "objects.pool[1].tgs");
  EXPECT_EQ(d[1].line, 6);
  EXPECT_EQ(d[2].key, "objects.pool[2].urdf");
  EXPECT_NE(d[2].message.find("expected a URDF file (.urdf)"), std::string::npos) << all(d);
  EXPECT_EQ(d[3].key, "objects.pool[3].urdf");
  EXPECT_NE(d[3].message.find("matches no URDF file"), std::string::npos) << all(d);
  EXPECT_EQ(d[4].key, "objects.pool[4].urdf");
  EXPECT_NE(d[4].message.find("missing required key"), std::string::npos) << all(d);
  EXPECT_EQ(d[5].key, "objects.pool[5].tags[0]");
}

TEST_F(UrdfScene, ContentHashCoversTheUrdfItsSidecarAndEveryMesh) {
  const std::string file = scene("  pool: [set]\n");
  const Scene loaded = Scene::load(file);
  std::set<std::string> names;
  for (const auto& f : loaded.loadedFiles()) names.insert(f.filename().string());
  const std::set<std::string> expected = {"scene.yaml",
                                          "arm7.urdf",
                                          "step_block.urdf",
                                          "step_block.tags.yaml",
                                          "step_block.obj",
                                          "step_block.mtl",
                                          "step_block_collision.obj",
                                          "soap_bar.urdf",
                                          "soap_bar.tags.yaml",
                                          "soap_bar.obj",
                                          "can.urdf"};
  for (const auto& n : expected) EXPECT_EQ(names.count(n), 1u) << n << " is not hashed";
  std::set<std::string> hashes{loaded.contentHash()};
  for (const char* f : {"step_block.urdf", "step_block.tags.yaml", "step_block.obj", "step_block.mtl",
                        "step_block_collision.obj", "soap_bar.obj", "can.urdf"}) {
    std::ofstream(dir_ / "set" / f, std::ios::app) << (isUrdfFile(f) ? "\n<!-- changed -->\n" : "\n# changed\n");
    EXPECT_TRUE(hashes.insert(Scene::load(file).contentHash()).second) << f << " did not change the hash";
  }
  // A sidecar that appears later changes what the object is, so it changes the hash too.
  std::ofstream(dir_ / "set" / "can.tags.yaml") << "tags: [can]\n";
  EXPECT_TRUE(hashes.insert(Scene::load(file).contentHash()).second);
}
