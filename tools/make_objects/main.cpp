// make_objects: generates the procedural household object set (meshes + object asset YAML),
// split into train/, test/ and val/, and checks every written mesh by reading it back with assimp.
//
//   build/tools/make_objects --out assets/objects [--seed 7]
//
// Conventions: metres, Z up, the origin at the bottom centre of the object's axis-aligned bounding box
// (x/y centre of the box, z = 0 on the lowest point), so the object rests on z = 0 in its natural pose.
// See docs/objects.md for the families, the split and the YAML keys.

#include "make_objects/checks.hpp"
#include "make_objects/generate.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace make_objects {
namespace {

/// One resting pose in words: whether it is stable and the grasp its silhouette gives.
std::string describe(const RestingPose& pose) {
  std::ostringstream s;
  s << pose.name() << ": " << (pose.stable ? "stable" : "topples") << ", centre of mass "
    << fmt_mm(std::abs(pose.support_margin)) << " mm " << (pose.support_margin >= 0 ? "inside" : "outside")
    << " the support polygon; ";
  if (!pose.grasp)
    s << "silhouette not measured";
  else if (pose.grasp->fit)
    s << "grasp " << fmt_mm(*pose.grasp->fit) << " mm";
  else
    s << "no grasp in 15-70 mm";
  if (pose.grasp) s << " (narrowest stable " << fmt_mm(pose.grasp->narrowest_stable) << " mm)";
  return s.str();
}

/// `--check`: the mesh checks and measurements for files a user wrote. Returns the exit code.
int check_files(const std::vector<std::string>& files) {
  int rc = 0;
  for (const auto& f : files) {
    try {
      const Measured m = check_mesh_file(f, false);
      const Vector3d size = m.hi - m.lo;
      std::cout << f << ": closed, outward, " << (m.has_normals ? "" : "no vertex normals, ") << m.triangles
                << " triangles, " << m.shells << " shell(s), volume " << std::setprecision(4) << m.volume * 1e6
                << " cm^3, size " << fmt_mm(size.x()) << " x " << fmt_mm(size.y()) << " x " << fmt_mm(size.z())
                << " mm, lowest z " << fmt_mm(m.lo.z(), 2) << " mm, box centre ("
                << fmt_mm((m.lo.x() + m.hi.x()) / 2, 2) << ", " << fmt_mm((m.lo.y() + m.hi.y()) / 2, 2)
                << ") mm, narrowest extent " << fmt_mm(m.hull_min_width) << " mm, narrowest stable grasp "
                << fmt_mm(m.narrowest_stable) << " mm, "
                << (m.grasp_width ? "fits" : (m.hull_min_width > 0.09 ? "too_wide" : "neither fits nor too_wide"))
                << (m.fits_every_pose() ? ", fits_every_pose" : "") << "\n";
      for (const RestingPose& pose : m.resting_poses) std::cout << "  " << describe(pose) << "\n";
    } catch (const std::exception& ex) {
      std::cerr << "make_objects: " << ex.what() << "\n";
      rc = 1;
    }
  }
  return rc;
}

}  // namespace
}  // namespace make_objects

int main(int argc, char** argv) {
  CLI::App app{"Generates the procedural household object set (meshes + object YAML, train/test/val split)"};
  std::string out_dir = "assets/objects";
  std::uint64_t seed = 7;
  std::vector<std::string> check;
  app.add_option("--out", out_dir, "output folder; train/ and test/ are created inside")->capture_default_str();
  app.add_option("--seed", seed, "seed of the parameter draws (object i uses mt19937_64(seed_seq{seed, i}))")
      ->capture_default_str();
  app.add_option("--check", check, "only check these mesh files (closed, outward, normals) and print their measures")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  if (!check.empty()) return make_objects::check_files(check);

  const auto t0 = std::chrono::steady_clock::now();
  try {
    make_objects::generate_object_set(out_dir, seed);
  } catch (const std::exception& ex) {
    std::cerr << "make_objects: " << ex.what() << "\n";
    return 1;
  }

  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "wrote and checked the object set in " << std::fixed << std::setprecision(2) << secs << " s\n";
  return 0;
}
