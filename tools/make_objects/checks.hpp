#pragma once
/// \file checks.hpp
/// The checks every written mesh passes, on the file as read back (what the harness will load): closed, outward,
/// finite, normals that agree with the winding; and the measures they report (volume, bounding box, narrowest
/// extent, top-down grasp widths, the six resting poses of `fits_every_pose`). docs/objects.md lists the rules.

#include "make_objects/families.hpp"
#include "make_objects/mesh_primitives.hpp"

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace make_objects {

/// What grasp_widths finds on one top-down silhouette.
struct GraspWidths {
  std::optional<double> fit;    ///< narrowest stable grasp opening in [15, 70] mm, metres
  double narrowest_stable = 0;  ///< narrowest stable opening of any size, metres
};

/// One of the six candidate resting poses of `fits_every_pose`: an axis of the authored frame points down.
struct RestingPose {
  int axis = 2;               ///< the authored axis along the down direction: 0 x, 1 y, 2 z
  int sign = -1;              ///< down = sign * that axis; (z, -1) is the authored, upright pose
  double support_margin = 0;  ///< how far the centre of mass projects inside the support polygon, metres (< 0: outside)
  bool stable = false;        ///< support_margin >= 2 mm; unstable poses are skipped (the object topples out of them)
  /// On the silhouette seen from above in this pose; measured only where it counts: stable poses, or all six
  /// when none is stable.
  std::optional<GraspWidths> grasp;
  std::string axis_name() const { return std::string(sign < 0 ? "-" : "+") + "xyz"[axis]; }  ///< "-z"
  std::string name() const { return axis_name() + " down"; }
};

/// What check_mesh_file measures on a mesh file.
struct Measured {
  std::size_t triangles = 0;
  std::size_t shells = 0;
  Vector3d lo, hi;                         ///< bounding box, metres
  double volume = 0;                       ///< m^3 (overlapping shells counted twice)
  Vector3d centroid = Vector3d::Zero();    ///< volume centroid (uniform density, overlaps counted twice), metres
  double hull_min_width = 0;               ///< narrowest horizontal extent of the whole object, metres
  std::optional<double> grasp_width;       ///< narrowest stable top-down grasp opening in [15, 70] mm, metres
  double narrowest_stable = 0;             ///< narrowest stable top-down opening of any size, metres
  bool has_normals = true;                 ///< every mesh in the file carries vertex normals
  std::vector<RestingPose> resting_poses;  ///< the six candidates, authored pose first

  /// The `fits_every_pose` measure: fits upright, and every stable resting pose has a grasp in [15, 70] mm. An
  /// object with no stable candidate (it rests tilted, like a banana on its curved side) needs a grasp in all
  /// six, rather than passing for want of poses to check.
  bool fits_every_pose() const {
    const bool any_stable =
        std::any_of(resting_poses.begin(), resting_poses.end(), [](const RestingPose& p) { return p.stable; });
    return grasp_width && std::all_of(resting_poses.begin(), resting_poses.end(), [&](const RestingPose& p) {
             return (any_stable && !p.stable) || (p.grasp && p.grasp->fit);
           });
  }
};

/// A violated check; what() names the file and the rule it breaks.
struct CheckError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Throws CheckError with "<file>: <what>".
[[noreturn]] void fail(const std::string& file, const std::string& what);

/// Metres as millimetres with `digits` decimals, as the table, the manifest and `--check` print them.
std::string fmt_mm(double metres, int digits = 1);

/// Reads a collision file back as the harness does (meshes kept apart) and checks it has `expected` parts,
/// each a closed, outward surface: every edge used once in each direction, positive volume.
void check_parts_file(const std::filesystem::path& file, std::size_t expected);

/// Reads a written mesh back with assimp and checks it: triangles only, closed and consistently wound
/// (every edge used once in each direction after welding equal positions), every shell with positive
/// volume (outward winding), finite values, unit vertex normals that agree with their faces. Returns the
/// measures; throws CheckError on the first violation. Without `require_normals`, a mesh without normals passes
/// (Measured::has_normals says so).
Measured check_mesh_file(const std::filesystem::path& file, bool require_normals = true);

/// The object-level rules on a checked mesh of `spec`, built as `b`: at most 3000 triangles, the lowest point at
/// z = 0 and the box centred in x/y (both within 1e-6 m), each size in 5-350 mm, the mass in 0.05-1.0 kg, and the
/// class: `fits` needs a stable top-down grasp in 15-70 mm, `too_wide` a narrowest extent over 90 mm and a
/// narrowest stable grasp over 80 mm. Throws CheckError naming `fname`.
void check_object(const std::string& fname, const Spec& spec, const Built& b, const Measured& m);

}  // namespace make_objects
