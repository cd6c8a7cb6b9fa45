// The object generator's checks against shapes with known answers (volumes, widths, grasps, resting poses), the
// YAML check's fits_every_pose rule, and broken meshes the checks must reject with the reason named.
#include "make_objects/checks.hpp"
#include "make_objects/export.hpp"
#include "make_objects/families.hpp"
#include "make_objects/mesh_primitives.hpp"
#include "make_objects/object_yaml.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>

#include "support/test_scratch.hpp"

namespace make_objects {
namespace {
namespace fs = std::filesystem;
using graspbench_test::ScratchDir;

/// Writes `m` to `path` in the format its extension names, as the generator writes a render mesh.
fs::path write(const Mesh& m, const fs::path& path) {
  const auto scene = to_scene(m, "t", Vector3d(0.5, 0.5, 0.5));
  Assimp::Exporter exporter;
  write_scene(exporter, *scene, path.extension().string().substr(1), path);
  return path;
}

/// The 40 x 30 x 20 mm box the checks are measured against.
Mesh box_40x30x20() { return box(Vector3d(-0.02, -0.015, 0), Vector3d(0.04, 0.03, 0.02)); }

/// The axis names of the stable resting poses in candidate order ("-z +z -x ..."), or "none".
std::string stable_poses(const Measured& m) {
  std::string names;
  for (const RestingPose& p : m.resting_poses)
    if (p.stable) {
      if (!names.empty()) names += ' ';
      names += p.axis_name();
    }
  return names.empty() ? std::string("none") : names;
}

/// The resting pose with `axis_name` ("-x") down; throws std::logic_error when there is none.
const RestingPose& pose(const Measured& m, const std::string& axis_name) {
  for (const RestingPose& p : m.resting_poses)
    if (p.axis_name() == axis_name) return p;
  throw std::logic_error("no pose " + axis_name);
}

/// Why check_mesh_file rejects `m` written to `file`, or "" when it accepts it.
std::string rejection(const ScratchDir& dir, const Mesh& m, const std::string& file) {
  try {
    check_mesh_file(write(m, dir / file));
    return "";
  } catch (const CheckError& e) {
    return e.what();
  }
}

// A 40 x 30 x 20 mm box in each format: exact volume and widths.
TEST(MakeObjectsMeasures, BoxInEveryFormatHasItsVolumeAndWidths) {
  const ScratchDir dir;
  for (const std::string ext : {"obj", "stl", "ply"}) {
    SCOPED_TRACE("box." + ext);
    const Measured m = check_mesh_file(write(box_40x30x20(), dir / ("box." + ext)));
    EXPECT_NEAR(m.volume, 24e-6, 1e-10);
    EXPECT_NEAR(m.hull_min_width, 0.03, 1e-6);
    ASSERT_TRUE(m.grasp_width.has_value());
    EXPECT_NEAR(*m.grasp_width, 0.03, 1e-3);
  }
}

// Spheres: the polyhedron's volume is just below 4/3 pi R^3; the stable grasp is the diameter, not a flank.
TEST(MakeObjectsMeasures, SphereVolumeJustBelowTheBallsAndGraspAcrossTheDiameter) {
  const ScratchDir dir;
  for (const double D : {0.06, 0.1}) {
    SCOPED_TRACE("sphere " + fmt_mm(D, 0) + " mm");
    const Mesh s = sphere(D / 2, 24, 40);
    const Measured m = check_mesh_file(write(s, dir / ("sphere" + fmt_mm(D, 0) + ".obj")));
    const double exact = 4.0 / 3.0 * kPi * std::pow(D / 2, 3);
    EXPECT_LT(m.volume, exact);
    EXPECT_GT(m.volume, 0.98 * exact);
    EXPECT_NEAR(m.narrowest_stable, D, 2e-3);
    EXPECT_EQ(m.grasp_width.has_value(), D < 0.07) << "only the 60 mm sphere fits";
  }
}

// A lathe cup: volume of the revolved profile, (pi R^2 H - pi r^2 (H - t)) for a straight-walled cup.
TEST(MakeObjectsMeasures, LatheCupHasTheVolumeOfItsRevolvedPolygon) {
  const ScratchDir dir;
  const double R = 0.03, r = 0.025, H = 0.08, t = 0.005;
  const Mesh cup = lathe({{0, 0}, {R, 0}, {R, H}, {r, H}, {r, t}, {0, t}}, 64);
  const Measured m = check_mesh_file(write(cup, dir / "cup.obj"));
  const double exact = kPi * R * R * H - kPi * r * r * (H - t);
  const double poly = exact * std::sin(2 * kPi / 64) / (2 * kPi / 64);  // inscribed 64-gon area ratio
  EXPECT_NEAR(m.volume, poly, 1e-9);
}

// Torus: Pappus, 2 pi^2 R r^2 (polygonal sections make it slightly smaller).
TEST(MakeObjectsMeasures, TorusVolumeJustBelowPappus) {
  const ScratchDir dir;
  const Measured m = check_mesh_file(write(torus(0.025, 0.008, 48, 20), dir / "torus.obj"));
  const double exact = 2 * kPi * kPi * 0.025 * 0.008 * 0.008;
  EXPECT_LT(m.volume, exact);
  EXPECT_GT(m.volume, 0.97 * exact);
}

// Mugs: two overlapping closed shells; the narrowest stable grasp is across the handle (13.75 mm).
TEST(MakeObjectsMeasures, MugHasTwoShellsAndIsGraspedAcrossItsHandle) {
  const ScratchDir dir;
  Rng rng(1);
  Built mug = make_mug(rng);
  mug.mesh.to_bottom_centre();
  const Measured m = check_mesh_file(write(mug.mesh, dir / "mug.obj"));
  EXPECT_EQ(m.shells, 2u);
  EXPECT_NEAR(m.narrowest_stable, 2 * 1.25 * 5.5e-3, 1.5e-3);
}

// fits_every_pose: the six axis poses, which of them are stable, and each stable pose's silhouette.

// The 40 x 30 x 20 mm block rests on any face, and every view has a side within the stroke.
TEST(MakeObjectsRestingPoses, BoxRestsOnEveryFaceAndFitsEveryPose) {
  const ScratchDir dir;
  const Measured m = check_mesh_file(write(box_40x30x20(), dir / "box.obj"));
  EXPECT_EQ(stable_poses(m), "-z +z -x +x -y +y");
  EXPECT_NEAR(pose(m, "-x").support_margin, 0.01, 1e-6) << "on its 30 x 20 end";
  const RestingPose& end = pose(m, "+x");
  ASSERT_TRUE(end.grasp && end.grasp->fit) << "on its end";
  EXPECT_NEAR(*end.grasp->fit, 0.02, 1e-3) << "on its end";
  EXPECT_TRUE(m.fits_every_pose());
}

// A cereal box 60 x 200 x 250 mm: lying flat (x down) its 200 x 250 face has no grasp, so it lacks the tag.
TEST(MakeObjectsRestingPoses, CerealBoxLyingFlatHasNoGraspSoNotEveryPose) {
  const ScratchDir dir;
  const Measured m =
      check_mesh_file(write(box(Vector3d(-0.03, -0.1, 0), Vector3d(0.06, 0.2, 0.25)), dir / "cereal.obj"));
  EXPECT_EQ(stable_poses(m), "-z +z -x +x -y +y");
  for (const std::string axis : {"-z", "+z", "-y", "+y"}) {
    const RestingPose& p = pose(m, axis);
    ASSERT_TRUE(p.grasp && p.grasp->fit) << p.name();
    EXPECT_NEAR(*p.grasp->fit, 0.06, 1e-3) << p.name();
  }
  for (const std::string axis : {"-x", "+x"}) {
    ASSERT_TRUE(pose(m, axis).grasp) << "lying flat, " << axis << " down";
    EXPECT_FALSE(pose(m, axis).grasp->fit.has_value()) << "lying flat, " << axis << " down";
  }
  EXPECT_TRUE(m.grasp_width.has_value()) << "fits upright";
  EXPECT_FALSE(m.fits_every_pose());
}

// A slab 5 x 100 x 200 mm standing on its 5 x 100 end: its centre of mass is 2.5 mm inside the edge it stands on,
// which the 2 mm margin accepts, so it counts as resting there (and on its 5 x 200 edges). Seen from above
// standing it is 5 mm thin, too thin for a grasp, so it has neither tag.
TEST(MakeObjectsRestingPoses, SlabOnItsEndRestsWithinTheMargin) {
  const ScratchDir dir;
  const Measured m =
      check_mesh_file(write(box(Vector3d(-0.0025, -0.05, 0), Vector3d(0.005, 0.1, 0.2)), dir / "slab.obj"));
  EXPECT_EQ(stable_poses(m), "-z +z -x +x -y +y");
  EXPECT_NEAR(pose(m, "-z").support_margin, 0.0025, 1e-6) << "on its end";
  EXPECT_FALSE(m.grasp_width.has_value());
  EXPECT_FALSE(m.fits_every_pose());
}

// A tile 3 x 40 x 100 mm standing on its 3 x 40 end topples (1.5 mm margin), and so it does from its 3 x 100
// edges; it rests only flat (x down), where it is grasped across 40 mm. It gets the tag although its edge-on
// view, a 100 x 3 mm strip, has no grasp: the 100 x 3 x 40 box below is that view.
TEST(MakeObjectsRestingPoses, TileTopplesFromItsEdgesAndFitsEveryPoseLyingFlat) {
  const ScratchDir dir;
  const Measured m =
      check_mesh_file(write(box(Vector3d(-0.0015, -0.02, 0), Vector3d(0.003, 0.04, 0.1)), dir / "tile.obj"));
  EXPECT_EQ(stable_poses(m), "-x +x");
  EXPECT_NEAR(pose(m, "-z").support_margin, 0.0015, 1e-6) << "on its end";
  EXPECT_FALSE(pose(m, "-y").stable) << "on its edge";
  ASSERT_TRUE(pose(m, "-x").grasp && pose(m, "-x").grasp->fit) << "lying flat";
  EXPECT_NEAR(*pose(m, "-x").grasp->fit, 0.04, 1e-3) << "lying flat";
  EXPECT_TRUE(m.grasp_width.has_value());
  EXPECT_TRUE(m.fits_every_pose());
  const Measured edge_on =
      check_mesh_file(write(box(Vector3d(-0.05, -0.0015, 0), Vector3d(0.1, 0.003, 0.04)), dir / "tile_edge.obj"));
  EXPECT_FALSE(edge_on.grasp_width.has_value()) << "seen edge-on (100 x 3 mm) it has no grasp in 15-70 mm";
}

// A 40 mm cube standing on a corner: no candidate is stable, so all six views must fit (they do).
TEST(MakeObjectsRestingPoses, CubeOnACornerIsMeasuredInAllSixViews) {
  const ScratchDir dir;
  Mesh corner = box(Vector3d(-0.02, -0.02, -0.02), Vector3d(0.04, 0.04, 0.04));
  corner.transform(rotation(Vector3d::UnitX(), kPi / 4))
      .transform(rotation(Vector3d::UnitY(), std::atan(std::sqrt(0.5))));  // body diagonal vertical
  const Measured m = check_mesh_file(write(corner.to_bottom_centre(), dir / "corner.obj"));
  EXPECT_EQ(stable_poses(m), "none");
  EXPECT_TRUE(std::all_of(m.resting_poses.begin(), m.resting_poses.end(),
                          [](const RestingPose& p) { return p.grasp.has_value(); }));
  EXPECT_TRUE(m.fits_every_pose());
}

// The YAML check wants fits_every_pose exactly where measured, right after fits.

/// Writes the block's YAML beside box.obj with its tags replaced by `tags` and checks it as if fits_every_pose
/// were `measured`; returns why check_yaml rejects it, or "" when it accepts it.
std::string yaml_rejection(const std::string& tags, bool measured) {
  const ScratchDir dir;
  write(box_40x30x20(), dir / "box.obj");
  Built block;
  block.mesh = box_40x30x20();
  const Spec spec{"box", "train", "obj", Fit::fits, nullptr};
  const fs::path yaml = dir / "block.yaml";
  write_yaml(yaml, "block", "box.obj", "", spec, block, false, 7);
  std::ifstream in(yaml);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const std::size_t written_tags = text.find("tags: [box, fits]");
  if (written_tags == std::string::npos) throw std::logic_error(yaml.string() + " has no 'tags: [box, fits]'");
  text.replace(written_tags, 17, "tags: " + tags);
  std::ofstream(yaml, std::ios::binary) << text;
  try {
    check_yaml(yaml, "block", block, measured);
    return "";
  } catch (const CheckError& e) {
    return e.what();
  }
}

TEST(MakeObjectsYamlCheck, AcceptsFitsEveryPoseRightAfterFitsWhereMeasured) {
  EXPECT_EQ(yaml_rejection("[box, fits, fits_every_pose]", true), "");
}

TEST(MakeObjectsYamlCheck, WantsFitsEveryPoseWhereMeasured) {
  const std::string why = yaml_rejection("[box, fits]", true);
  EXPECT_NE(why.find("expected fits_every_pose once"), std::string::npos) << why;
}

TEST(MakeObjectsYamlCheck, RejectsFitsEveryPoseWhereNotMeasured) {
  const std::string why = yaml_rejection("[box, fits, fits_every_pose]", false);
  EXPECT_NE(why.find("expected fits_every_pose absent"), std::string::npos) << why;
}

TEST(MakeObjectsYamlCheck, RejectsFitsEveryPoseBeforeFits) {
  const std::string why = yaml_rejection("[box, fits_every_pose, fits]", true);
  EXPECT_NE(why.find("must follow fits"), std::string::npos) << why;
}

// Broken meshes must be rejected with the reason named.

TEST(MakeObjectsRejects, AMissingFace) {
  const ScratchDir dir;
  Mesh open = box_40x30x20();
  open.f.pop_back();
  const std::string why = rejection(dir, open, "open.obj");
  EXPECT_NE(why.find("not closed"), std::string::npos) << why;
}

TEST(MakeObjectsRejects, OneFlippedFace) {
  const ScratchDir dir;
  Mesh flipped = box_40x30x20();
  std::swap(flipped.f[3][1], flipped.f[3][2]);
  const std::string why = rejection(dir, flipped, "flipped.obj");
  EXPECT_NE(why.find("not closed"), std::string::npos) << why;
}

TEST(MakeObjectsRejects, TheWholeMeshInsideOut) {
  const ScratchDir dir;
  Mesh inside_out = box_40x30x20();
  for (auto& t : inside_out.f) std::swap(t[1], t[2]);
  for (auto& v : inside_out.n) v = -v;
  const std::string why = rejection(dir, inside_out, "inside_out.obj");
  EXPECT_NE(why.find("inward winding"), std::string::npos) << why;
}

TEST(MakeObjectsRejects, NormalsPointingInwards) {
  const ScratchDir dir;
  Mesh bad_normals = box_40x30x20();
  for (auto& v : bad_normals.n) v = -v;
  const std::string why = rejection(dir, bad_normals, "bad_normals.obj");
  EXPECT_NE(why.find("disagree with the winding"), std::string::npos) << why;
}

}  // namespace
}  // namespace make_objects
