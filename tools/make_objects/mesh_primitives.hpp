#pragma once
/// \file mesh_primitives.hpp
/// The triangle meshes the object families are built from: lathes, prisms, boxes, swept tubes, tori and
/// spheres, and the convex collision parts cut from them. Also the generator's portable random draws.
///
/// Conventions: metres, Z up; faces counter-clockwise seen from outside, so a closed mesh has positive
/// signed volume.

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <functional>
#include <random>
#include <utility>
#include <vector>

namespace make_objects {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kMm = 1e-3;  ///< one millimetre in metres

// ---------------------------------------------------------------------------------------------
// Random draws. std::uniform_real_distribution differs between standard libraries, so uniform
// numbers are made from the raw 64-bit output, which std::mt19937_64 fixes everywhere.
// ---------------------------------------------------------------------------------------------
using Rng = std::mt19937_64;

/// Uniform draw in [a, b) from the top 53 bits of one generator output.
double uniform(Rng& rng, double a, double b);

/// Rounds to a multiple of `step` so the YAML holds short, exact-looking numbers.
double round_to(double v, double step);

// ---------------------------------------------------------------------------------------------
// Triangle mesh under construction (double precision). Vertices are duplicated along creases so
// each copy carries the normal of its own face; closedness is checked on positions.
// ---------------------------------------------------------------------------------------------
struct Mesh {
  std::vector<Vector3d> p;                      ///< positions, metres
  std::vector<Vector3d> n;                      ///< unit vertex normals
  std::vector<std::array<std::uint32_t, 3>> f;  ///< counter-clockwise seen from outside

  std::uint32_t add(const Vector3d& pos, const Vector3d& nrm) {
    p.push_back(pos);
    n.push_back(nrm.normalized());
    return static_cast<std::uint32_t>(p.size() - 1);
  }
  void tri(std::uint32_t a, std::uint32_t b, std::uint32_t c) { f.push_back({a, b, c}); }
  void append(const Mesh& o) {
    const auto base = static_cast<std::uint32_t>(p.size());
    p.insert(p.end(), o.p.begin(), o.p.end());
    n.insert(n.end(), o.n.begin(), o.n.end());
    for (const auto& t : o.f) f.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  /// Applies a rigid motion (rotation must be proper, so winding stays outward).
  Mesh& transform(const Eigen::Isometry3d& T) {
    for (auto& v : p) v = T * v;
    for (auto& v : n) v = T.linear() * v;
    return *this;
  }
  Mesh& translate(const Vector3d& d) {
    for (auto& v : p) v += d;
    return *this;
  }
  /// Shifts the mesh so the bounding box's x/y centre is at the origin and its lowest point at z = 0.
  Mesh& to_bottom_centre() { return translate(bottom_centre_offset()); }
  Vector3d bottom_centre_offset() const {
    Vector3d lo = p.front(), hi = p.front();
    for (const auto& v : p) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    return Vector3d(-(lo.x() + hi.x()) / 2, -(lo.y() + hi.y()) / 2, -lo.z());
  }
};

/// One point of a lathe profile in the (r, z) half plane. `crease` splits the normal there.
struct ProfilePoint {
  double r, z;
  bool crease = true;
};

/// Surface of revolution about +z with `segments` points around. The profile runs from the axis (r = 0)
/// around the solid and back to the axis, with the solid on its left as seen travelling along it (bottom
/// outward, up the outside, and for hollow shapes down the inside), so the normal (dz, -dr) points out of
/// the solid. Throws std::logic_error when the profile does not start and end on the axis or repeats a point.
Mesh lathe(const std::vector<ProfilePoint>& prof, int segments);

/// Prism: a simple counter-clockwise polygon in the x/y plane, triangulated by `tris` (indices into
/// `poly`, counter-clockwise), extruded from z0 to z1 > z0 (metres). Flat normals on every face.
Mesh extrude(const std::vector<Vector2d>& poly, const std::vector<std::array<int, 3>>& tris, double z0, double z1);

/// Axis-aligned box with its lower corner at `lo` and sizes `size` (metres).
Mesh box(const Vector3d& lo, const Vector3d& size);

/// The rings of a tube swept along a centre line, before they are joined into a mesh (see sweep()).
struct SweepRings {
  std::vector<std::vector<Vector3d>> ring, ring_n;  ///< positions and normals, one ring per centre point
  std::vector<Vector3d> t;                          ///< unit tangents
};

/// The rings alone of the tube sweep() builds, so collision parts can be cut from the same tube.
SweepRings sweep_rings(const std::vector<Vector3d>& c, const std::vector<double>& ra, const std::vector<double>& rb,
                       int sides, const std::function<double(double)>& wobble);

/// Tube swept along a centre line (points c, at least 2, metres), with cross-section radii (ra along the
/// frame's normal, rb along its binormal) per centre point, `sides` points around, and flat caps.
/// `wobble(alpha)` scales the radius around the section (1 for a round tube).
Mesh sweep(
    const std::vector<Vector3d>& c, const std::vector<double>& ra, const std::vector<double>& rb, int sides,
    const std::function<double(double)>& wobble = [](double) { return 1.0; });

/// Point j of ring i of a flat torus (major radius R, tube radius r, metres) and its normal.
std::pair<Vector3d, Vector3d> torus_point(double R, double r, int major, int minor, int i, int j);

/// Torus lying flat: major radius R (centre of the tube), tube radius r (metres), centred at the origin.
Mesh torus(double R, double r, int major, int minor);

/// Sphere of radius R (metres) centred at the origin, as a lathe of a half circle.
Mesh sphere(double R, int rings, int segments);

// ---------------------------------------------------------------------------------------------
// Convex collision parts. The harness takes the convex hull of each part, so a part only has to be a
// closed mesh whose hull is the piece of the object it stands for; concave objects list theirs
// explicitly because automatic decomposition fills an L's inner corner and a mug's cavity.
// ---------------------------------------------------------------------------------------------

/// Closed mesh through `rings` (at least 2 loops of equal size), with flat caps fanned from the end
/// rings' centroids, wound outward whichever way the rings run. Normals point away from the centroid
/// (collision parts are never shaded). Throws std::logic_error on fewer than 2 rings of 3 points.
Mesh loft(const std::vector<std::vector<Vector3d>>& rings);

/// A convex (r, z) polygon turned about +z through the lathe angles 2 pi j / segments, j = j0 .. j1.
Mesh revolved_sector(const std::vector<Vector2d>& polygon, int segments, int j0, int j1);

/// Parts of a thick-walled surface of revolution: the wall polygon chain (outer[i], outer[i+span],
/// inner[i+span], inner[i]) cut into sectors of `sector` lathe segments.
std::vector<Mesh> revolved_wall(const std::vector<Vector2d>& outer, const std::vector<Vector2d>& inner, int span,
                                int segments, int sector);

/// Parts of a tube given by its rings: consecutive runs of `span` segments (the last run may be shorter).
/// With `closed`, ring K-1 joins ring 0 (a torus).
std::vector<Mesh> tube_parts(const std::vector<std::vector<Vector3d>>& rings, int span, bool closed);

/// Rotation by `angle` (radians) about `axis` (any length).
Eigen::Isometry3d rotation(const Vector3d& axis, double angle);

/// Signed volume of a closed outward mesh (m^3); used for masses from an effective density.
double volume(const Mesh& m);

}  // namespace make_objects
