// make_objects: generates the procedural household object set (meshes + object asset YAML),
// split into train/, test/ and val/, and checks every written mesh by reading it back with assimp.
//
//   build/tools/make_objects --out assets/objects [--seed 7]
//
// Conventions: metres, Z up, the origin at the bottom centre of the object's axis-aligned bounding box
// (x/y centre of the box, z = 0 on the lowest point), so the object rests on z = 0 in its natural pose.
// See docs/objects.md for the families, the split and the YAML keys.

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace fs = std::filesystem;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMm = 1e-3;

// ---------------------------------------------------------------------------------------------
// Random draws. std::uniform_real_distribution differs between standard libraries, so uniform
// numbers are made from the raw 64-bit output, which std::mt19937_64 fixes everywhere.
// ---------------------------------------------------------------------------------------------
using Rng = std::mt19937_64;

/// Uniform draw in [a, b) from the top 53 bits of one generator output.
double uniform(Rng& rng, double a, double b) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return a + (b - a) * u;
}

/// Rounds to a multiple of `step` so the YAML holds short, exact-looking numbers.
double round_to(double v, double step) { return std::round(v / step) * step; }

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

/// Surface of revolution about +z. The profile runs from the axis (r = 0) around the solid and back to
/// the axis, with the solid on its left as seen travelling along it (bottom outward, up the outside,
/// and for hollow shapes down the inside), so the normal (dz, -dr) points out of the solid.
Mesh lathe(const std::vector<ProfilePoint>& prof, int segments) {
  if (prof.size() < 3 || prof.front().r != 0.0 || prof.back().r != 0.0)
    throw std::logic_error("lathe: profile must start and end on the axis");
  const std::size_t m = prof.size();
  std::vector<Vector2d> seg_n(m - 1);
  for (std::size_t i = 0; i + 1 < m; ++i) {
    const Vector2d d(prof[i + 1].r - prof[i].r, prof[i + 1].z - prof[i].z);
    if (d.norm() < 1e-9) throw std::logic_error("lathe: repeated profile point");
    seg_n[i] = Vector2d(d.y(), -d.x()).normalized();
  }
  auto ring_normal = [&](std::size_t i, bool start_of_band) -> Vector2d {
    // Normal of profile point i as seen by the band that starts (or ends) there.
    if (i == 0) return seg_n[0];
    if (i == m - 1) return seg_n[m - 2];
    if (prof[i].crease) return start_of_band ? seg_n[i] : seg_n[i - 1];
    return (seg_n[i - 1] + seg_n[i]).normalized();
  };
  Mesh mesh;
  auto at = [&](const ProfilePoint& q, double phi) { return Vector3d(q.r * std::cos(phi), q.r * std::sin(phi), q.z); };
  auto nrm = [&](const Vector2d& n2, double phi) {
    return Vector3d(n2.x() * std::cos(phi), n2.x() * std::sin(phi), n2.y());
  };
  for (std::size_t i = 0; i + 1 < m; ++i) {
    const auto& a = prof[i];
    const auto& b = prof[i + 1];
    const Vector2d na = ring_normal(i, true), nb = ring_normal(i + 1, false);
    std::vector<std::uint32_t> ra, rb;
    if (a.r == 0.0)
      ra.push_back(mesh.add(Vector3d(0, 0, a.z), Vector3d(0, 0, na.y() > 0 ? 1 : -1)));
    else
      for (int j = 0; j < segments; ++j) {
        const double phi = 2 * kPi * j / segments;
        ra.push_back(mesh.add(at(a, phi), nrm(na, phi)));
      }
    if (b.r == 0.0)
      rb.push_back(mesh.add(Vector3d(0, 0, b.z), Vector3d(0, 0, nb.y() > 0 ? 1 : -1)));
    else
      for (int j = 0; j < segments; ++j) {
        const double phi = 2 * kPi * j / segments;
        rb.push_back(mesh.add(at(b, phi), nrm(nb, phi)));
      }
    for (int j = 0; j < segments; ++j) {
      const int k = (j + 1) % segments;
      if (a.r == 0.0) {
        mesh.tri(ra[0], rb[k], rb[j]);
      } else if (b.r == 0.0) {
        mesh.tri(ra[j], ra[k], rb[0]);
      } else {
        mesh.tri(ra[j], ra[k], rb[k]);
        mesh.tri(ra[j], rb[k], rb[j]);
      }
    }
  }
  return mesh;
}

/// Prism: a simple counter-clockwise polygon in the x/y plane, triangulated by `tris` (indices into
/// `poly`, counter-clockwise), extruded from z0 to z1 > z0. Flat normals on every face.
Mesh extrude(const std::vector<Vector2d>& poly, const std::vector<std::array<int, 3>>& tris, double z0, double z1) {
  Mesh mesh;
  const std::size_t m = poly.size();
  std::vector<std::uint32_t> bot(m), top(m);
  for (std::size_t i = 0; i < m; ++i) {
    bot[i] = mesh.add(Vector3d(poly[i].x(), poly[i].y(), z0), Vector3d(0, 0, -1));
    top[i] = mesh.add(Vector3d(poly[i].x(), poly[i].y(), z1), Vector3d(0, 0, 1));
  }
  for (const auto& t : tris) {
    mesh.tri(top[t[0]], top[t[1]], top[t[2]]);
    mesh.tri(bot[t[0]], bot[t[2]], bot[t[1]]);
  }
  for (std::size_t i = 0; i < m; ++i) {
    const Vector2d& u = poly[i];
    const Vector2d& v = poly[(i + 1) % m];
    const Vector3d nr(v.y() - u.y(), -(v.x() - u.x()), 0);
    const auto a = mesh.add(Vector3d(u.x(), u.y(), z0), nr), b = mesh.add(Vector3d(v.x(), v.y(), z0), nr);
    const auto c = mesh.add(Vector3d(v.x(), v.y(), z1), nr), d = mesh.add(Vector3d(u.x(), u.y(), z1), nr);
    mesh.tri(a, b, c);
    mesh.tri(a, c, d);
  }
  return mesh;
}

/// Axis-aligned box with its lower corner at `lo` and sizes `size` (metres).
Mesh box(const Vector3d& lo, const Vector3d& size) {
  const std::vector<Vector2d> rect{{lo.x(), lo.y()},
                                   {lo.x() + size.x(), lo.y()},
                                   {lo.x() + size.x(), lo.y() + size.y()},
                                   {lo.x(), lo.y() + size.y()}};
  return extrude(rect, {{0, 1, 2}, {0, 2, 3}}, lo.z(), lo.z() + size.z());
}

/// Tube swept along a centre line (points c, at least 2), with cross-section radii (ra along the
/// frame's normal, rb along its binormal) per centre point, `sides` points around, and flat caps.
/// `wobble(alpha)` scales the radius around the section (1 for a round tube). sweep_rings gives the rings
/// alone, so collision parts can be cut from the same tube.
struct SweepRings {
  std::vector<std::vector<Vector3d>> ring, ring_n;  ///< positions and normals, one ring per centre point
  std::vector<Vector3d> t;                          ///< unit tangents
};

SweepRings sweep_rings(const std::vector<Vector3d>& c, const std::vector<double>& ra, const std::vector<double>& rb,
                       int sides, const std::function<double(double)>& wobble) {
  const std::size_t K = c.size();
  std::vector<Vector3d> t(K);
  for (std::size_t k = 0; k < K; ++k) {
    const Vector3d d = (k + 1 < K ? c[k + 1] : c[k]) - (k > 0 ? c[k - 1] : c[k]);
    t[k] = d.normalized();
  }
  // Parallel-transported frame: no twist along the tube.
  Vector3d nk = std::abs(t[0].z()) < 0.9 ? t[0].cross(Vector3d::UnitZ()).cross(t[0]).normalized()
                                         : t[0].cross(Vector3d::UnitX()).cross(t[0]).normalized();
  std::vector<std::vector<Vector3d>> ring(K, std::vector<Vector3d>(sides));
  std::vector<std::vector<Vector3d>> ring_n(K, std::vector<Vector3d>(sides));
  for (std::size_t k = 0; k < K; ++k) {
    if (k > 0) nk = (nk - nk.dot(t[k]) * t[k]).normalized();
    const Vector3d bk = t[k].cross(nk);
    for (int j = 0; j < sides; ++j) {
      const double al = 2 * kPi * j / sides;
      const double w = wobble(al);
      ring[k][j] = c[k] + w * (ra[k] * std::cos(al) * nk + rb[k] * std::sin(al) * bk);
      // Normal of an ellipse (ra cos, rb sin): (rb cos, ra sin) in the (n, b) plane.
      ring_n[k][j] = (rb[k] * std::cos(al) * nk + ra[k] * std::sin(al) * bk).normalized();
    }
  }
  return {ring, ring_n, t};
}

Mesh sweep(
    const std::vector<Vector3d>& c, const std::vector<double>& ra, const std::vector<double>& rb, int sides,
    const std::function<double(double)>& wobble = [](double) { return 1.0; }) {
  const std::size_t K = c.size();
  const auto [ring, ring_n, t] = sweep_rings(c, ra, rb, sides, wobble);
  Mesh mesh;
  std::vector<std::vector<std::uint32_t>> id(K, std::vector<std::uint32_t>(sides));
  for (std::size_t k = 0; k < K; ++k)
    for (int j = 0; j < sides; ++j) id[k][j] = mesh.add(ring[k][j], ring_n[k][j]);
  for (std::size_t k = 0; k + 1 < K; ++k)
    for (int j = 0; j < sides; ++j) {
      const int q = (j + 1) % sides;
      mesh.tri(id[k][j], id[k][q], id[k + 1][q]);
      mesh.tri(id[k][j], id[k + 1][q], id[k + 1][j]);
    }
  // Caps: separate vertices so they get the flat cap normal.
  for (int end = 0; end < 2; ++end) {
    const std::size_t k = end == 0 ? 0 : K - 1;
    const Vector3d cn = end == 0 ? Vector3d(-t[k]) : Vector3d(t[k]);
    const auto centre = mesh.add(c[k], cn);
    std::vector<std::uint32_t> r(sides);
    for (int j = 0; j < sides; ++j) r[j] = mesh.add(ring[k][j], cn);
    for (int j = 0; j < sides; ++j) {
      const int q = (j + 1) % sides;
      if (end == 0)
        mesh.tri(centre, r[q], r[j]);
      else
        mesh.tri(centre, r[j], r[q]);
    }
  }
  return mesh;
}

/// Point j of ring i of a flat torus (major radius R, tube radius r) and its normal.
std::pair<Vector3d, Vector3d> torus_point(double R, double r, int major, int minor, int i, int j) {
  const double u = 2 * kPi * i / major;
  const double v = 2 * kPi * j / minor;
  const Vector3d nr(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
  const Vector3d pos(R * std::cos(u), R * std::sin(u), 0);
  return {pos + r * nr, nr};
}

/// Torus lying flat: major radius R (centre of the tube), tube radius r, centred at the origin.
Mesh torus(double R, double r, int major, int minor) {
  Mesh mesh;
  std::vector<std::uint32_t> id(major * minor);
  for (int i = 0; i < major; ++i)
    for (int j = 0; j < minor; ++j) {
      const auto [pos, nr] = torus_point(R, r, major, minor, i, j);
      id[i * minor + j] = mesh.add(pos, nr);
    }
  for (int i = 0; i < major; ++i)
    for (int j = 0; j < minor; ++j) {
      const int i1 = (i + 1) % major, j1 = (j + 1) % minor;
      const auto a = id[i * minor + j], b = id[i1 * minor + j], c = id[i1 * minor + j1], d = id[i * minor + j1];
      mesh.tri(a, b, c);
      mesh.tri(a, c, d);
    }
  return mesh;
}

/// Sphere of radius R centred at the origin, as a lathe of a half circle.
Mesh sphere(double R, int rings, int segments) {
  std::vector<ProfilePoint> prof;
  for (int i = 0; i <= rings; ++i) {
    const double th = -kPi / 2 + kPi * i / rings;
    prof.push_back({i == 0 || i == rings ? 0.0 : R * std::cos(th), R * std::sin(th), false});
  }
  return lathe(prof, segments);
}

// ---------------------------------------------------------------------------------------------
// Convex collision parts. The harness takes the convex hull of each part, so a part only has to be a
// closed mesh whose hull is the piece of the object it stands for; concave objects list theirs
// explicitly because automatic decomposition fills an L's inner corner and a mug's cavity.
// ---------------------------------------------------------------------------------------------

/// Closed mesh through `rings` (at least 2 loops of equal size), with flat caps fanned from the end
/// rings' centroids, wound outward whichever way the rings run. Normals point away from the centroid
/// (collision parts are never shaded).
Mesh loft(const std::vector<std::vector<Vector3d>>& rings) {
  if (rings.size() < 2 || rings.front().size() < 3) throw std::logic_error("loft: needs 2 rings of 3 points");
  Vector3d centroid = Vector3d::Zero();
  for (const auto& r : rings)
    for (const auto& v : r) centroid += v;
  centroid /= static_cast<double>(rings.size() * rings.front().size());
  Mesh mesh;
  const std::size_t K = rings.size(), S = rings.front().size();
  std::vector<std::vector<std::uint32_t>> id(K, std::vector<std::uint32_t>(S));
  for (std::size_t k = 0; k < K; ++k)
    for (std::size_t j = 0; j < S; ++j) id[k][j] = mesh.add(rings[k][j], rings[k][j] - centroid);
  for (std::size_t k = 0; k + 1 < K; ++k)
    for (std::size_t j = 0; j < S; ++j) {
      const std::size_t q = (j + 1) % S;
      mesh.tri(id[k][j], id[k][q], id[k + 1][q]);
      mesh.tri(id[k][j], id[k + 1][q], id[k + 1][j]);
    }
  for (int end = 0; end < 2; ++end) {
    const std::size_t k = end == 0 ? 0 : K - 1;
    Vector3d c = Vector3d::Zero();
    for (const auto& v : rings[k]) c += v;
    c /= static_cast<double>(S);
    const auto centre = mesh.add(c, c - centroid);
    for (std::size_t j = 0; j < S; ++j) {
      const std::size_t q = (j + 1) % S;
      if (end == 0)
        mesh.tri(centre, id[k][q], id[k][j]);
      else
        mesh.tri(centre, id[k][j], id[k][q]);
    }
  }
  double v = 0;
  for (const auto& t : mesh.f) v += mesh.p[t[0]].dot(mesh.p[t[1]].cross(mesh.p[t[2]]));
  if (v < 0)
    for (auto& t : mesh.f) std::swap(t[1], t[2]);
  return mesh;
}

/// A convex (r, z) polygon turned about +z through the lathe angles 2 pi j / segments, j = j0 .. j1.
Mesh revolved_sector(const std::vector<Vector2d>& polygon, int segments, int j0, int j1) {
  std::vector<std::vector<Vector3d>> rings;
  for (int j = j0; j <= j1; ++j) {
    const double phi = 2 * kPi * j / segments;
    std::vector<Vector3d> ring;
    for (const auto& q : polygon) ring.emplace_back(q.x() * std::cos(phi), q.x() * std::sin(phi), q.y());
    rings.push_back(std::move(ring));
  }
  return loft(rings);
}

/// Parts of a thick-walled surface of revolution: the wall polygon chain (outer[i], outer[i+span],
/// inner[i+span], inner[i]) cut into sectors of `sector` lathe segments.
std::vector<Mesh> revolved_wall(const std::vector<Vector2d>& outer, const std::vector<Vector2d>& inner, int span,
                                int segments, int sector) {
  std::vector<Mesh> parts;
  for (std::size_t i = 0; i + 1 < outer.size(); i += span) {
    const std::size_t e = std::min(outer.size() - 1, i + span);
    std::vector<Vector2d> poly(outer.begin() + i, outer.begin() + e + 1);
    poly.push_back(inner[e]);
    poly.push_back(inner[i]);
    for (int j = 0; j < segments; j += sector) parts.push_back(revolved_sector(poly, segments, j, j + sector));
  }
  return parts;
}

/// Parts of a tube given by its rings: consecutive runs of `span` segments (the last run may be shorter).
/// With `closed`, ring K-1 joins ring 0 (a torus).
std::vector<Mesh> tube_parts(const std::vector<std::vector<Vector3d>>& rings, int span, bool closed) {
  std::vector<Mesh> parts;
  const std::size_t K = rings.size(), segments = closed ? K : K - 1;
  for (std::size_t k = 0; k < segments; k += span) {
    std::vector<std::vector<Vector3d>> run;
    for (std::size_t i = k; i <= std::min(segments, k + span); ++i) run.push_back(rings[i % K]);
    parts.push_back(loft(run));
  }
  return parts;
}

Eigen::Isometry3d rotation(const Vector3d& axis, double angle) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return T;
}

// ---------------------------------------------------------------------------------------------
// The object set.
// ---------------------------------------------------------------------------------------------
enum class Fit { fits, too_wide };

/// Everything an object's YAML needs besides its name, plus the mesh itself.
struct Built {
  Mesh mesh;
  double mass = 0.1;            ///< kg
  double friction = 0.6;        ///< Coulomb coefficient
  double rolling_friction = 0;  ///< Bullet rolling friction
  double spinning_friction = 0;
  double restitution = 0.05;
  Vector3d color{0.5, 0.5, 0.5};
  bool concave = false;     ///< convex_decomposition if true (and no parts), convex_hull otherwise
  std::vector<Mesh> parts;  ///< convex collision parts (collision: convex_parts) when not empty
};

struct Spec {
  std::string family;
  std::string split;   ///< "train", "test" or "val"
  std::string format;  ///< assimp export id: obj, stl, ply
  Fit fit;
  std::function<Built(Rng&)> build;
};

Vector3d jitter_color(Rng& rng, const Vector3d& base, double amount) {
  Vector3d c;
  for (int i = 0; i < 3; ++i) c[i] = std::clamp(base[i] + uniform(rng, -amount, amount), 0.02, 0.98);
  return c;
}

/// Signed volume of a closed outward mesh (m^3); used for masses from an effective density.
double volume(const Mesh& m) {
  double v = 0;
  for (const auto& t : m.f) v += m.p[t[0]].dot(m.p[t[1]].cross(m.p[t[2]])) / 6.0;
  return v;
}

double mass_from(const Mesh& m, double density) { return std::clamp(round_to(volume(m) * density, 0.005), 0.05, 1.0); }

// Families. Sizes are drawn in millimetres and converted; ranges per variant are chosen so the
// "fits" objects have a top-down grasp width of 15-70 mm and the "too wide" ones exceed 90 mm everywhere.

Built make_box(Rng& rng, double lx0, double lx1, double ly0, double ly1, double lz0, double lz1, double density,
               const Vector3d& base_color) {
  Built b;
  const Vector3d size(uniform(rng, lx0, lx1) * kMm, uniform(rng, ly0, ly1) * kMm, uniform(rng, lz0, lz1) * kMm);
  b.mesh = box(Vector3d(-size.x() / 2, -size.y() / 2, 0), size);
  b.mass = mass_from(b.mesh, density);
  b.friction = 0.6;
  b.color = jitter_color(rng, base_color, 0.12);
  return b;
}

Built make_can(Rng& rng, double d0, double d1, double h0, double h1, double density) {
  Built b;
  const double R = uniform(rng, d0, d1) / 2 * kMm, H = uniform(rng, h0, h1) * kMm, c = 2.5 * kMm;
  b.mesh = lathe({{0, 0}, {R - c, 0}, {R, c}, {R, H - c}, {R - c, H}, {0, H}}, 48);
  b.mass = mass_from(b.mesh, density);
  b.friction = 0.45;
  b.rolling_friction = 0.002;
  b.color = jitter_color(rng, Vector3d(0.75, 0.75, 0.78), 0.2);
  return b;
}

Built make_bottle(Rng& rng) {
  Built b;
  const double R = uniform(rng, 27, 33) * kMm, H = uniform(rng, 180, 240) * kMm;
  const double rn = uniform(rng, 11, 14) * kMm, rc = rn + 1.5 * kMm, hcap = 18 * kMm;
  const double hbody = H * uniform(rng, 0.55, 0.65), hsh = H - hcap - hbody - 25 * kMm;
  std::vector<ProfilePoint> prof{{0, 0}, {R - 3 * kMm, 0}, {R, 3 * kMm}, {R, hbody}};
  prof.back().crease = false;
  for (int i = 1; i <= 8; ++i) {  // shoulder: cosine blend from body radius to neck radius
    const double s = i / 8.0;
    prof.push_back({rn + (R - rn) * 0.5 * (1 + std::cos(kPi * s)), hbody + hsh * s, i == 8});
  }
  prof.push_back({rn, H - hcap});
  prof.push_back({rc, H - hcap});
  prof.push_back({rc, H});
  prof.push_back({0, H});
  b.mesh = lathe(prof, 40);
  b.mass = mass_from(b.mesh, 900);  // a filled plastic bottle
  b.friction = 0.5;
  b.color = jitter_color(rng, Vector3d(0.25, 0.55, 0.75), 0.2);
  return b;
}

Built make_bowl(Rng& rng, double d0, double d1) {
  Built b;
  const double R = uniform(rng, d0, d1) / 2 * kMm;
  // Small bowls are deep (dessert bowls, ramekins); wide ones are shallower.
  const double H = R * (R < 0.05 ? uniform(rng, 0.75, 0.9) : uniform(rng, 0.45, 0.6)), rf = R * uniform(rng, 0.5, 0.6);
  const double w = std::max(3.0 * kMm, 0.06 * R), tb = std::max(4.0 * kMm, 0.08 * R);
  std::vector<ProfilePoint> prof{{0, 0}, {rf, 0}};
  const int n = 8;
  for (int i = 1; i <= n; ++i) {  // outer wall: quarter ellipse from the foot to the rim
    const double th = kPi / 2 * i / n;
    prof.push_back({rf + (R - rf) * std::sin(th), H * (1 - std::cos(th)), i == n});
  }
  prof.push_back({R - w, H});
  for (int i = n - 1; i >= 0; --i) {  // inner wall: quarter ellipse from the rim down to the axis
    const double th = kPi / 2 * i / n;
    prof.push_back({(R - w) * std::sin(th), tb + (H - tb) * (1 - std::cos(th)), false});
  }
  prof.back().r = 0.0;
  b.mesh = lathe(prof, 36);
  // Parts: a cone under the inner bottom, then the wall (profile points 1..9 outside, 10..18 inside) in
  // bands of two profile steps and sectors of 20 degrees.
  std::vector<Vector2d> outer, inner;
  for (int i = 1; i <= n + 1; ++i) outer.emplace_back(prof[i].r, prof[i].z);
  for (int i = 2 * n + 2; i >= n + 2; --i) inner.emplace_back(prof[i].r, prof[i].z);
  b.parts.push_back(lathe({{0, 0}, {rf, 0}, {inner[1].x(), inner[1].y()}, {0, tb}}, 36));
  inner[0] = inner[1];  // the first band ends at the cone's top edge, off the axis
  auto wall = revolved_wall(outer, inner, 2, 36, 2);
  b.parts.insert(b.parts.end(), wall.begin(), wall.end());
  b.mass = mass_from(b.mesh, 2300);  // stoneware
  b.friction = 0.5;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.85, 0.82, 0.70), 0.15);
  return b;
}

Built make_mug(Rng& rng) {
  Built b;
  const double R = uniform(rng, 30, 33) * kMm, H = uniform(rng, 80, 100) * kMm;
  const double w = 4.5 * kMm, tb = 6 * kMm, c = 2 * kMm;
  Mesh body = lathe({{0, 0}, {R - c, 0}, {R, c}, {R, H}, {R - w, H}, {R - w, tb}, {0, tb}}, 40);
  // Handle: a half torus in the x/z plane whose ends sit inside the wall, entering it radially.
  const double xc = R - w / 2, a = H * uniform(rng, 0.28, 0.33), zc = H * 0.52, tr = 5.5 * kMm;
  std::vector<Vector3d> cl;
  std::vector<double> rr;
  for (int i = 0; i <= 16; ++i) {
    const double phi = -kPi / 2 + kPi * i / 16;
    cl.emplace_back(xc + a * std::cos(phi), 0, zc + a * std::sin(phi));
    rr.push_back(tr);
  }
  std::vector<double> rt(rr.size(), tr * 1.25);  // a little wider across than along the loop
  body.append(sweep(cl, rr, rt, 12));
  b.mesh = body;
  // Parts: the base, the wall in sectors of 18 degrees, the handle in runs of two segments.
  b.parts.push_back(lathe({{0, 0}, {R - c, 0}, {R, c}, {R, tb}, {0, tb}}, 40));
  for (auto& p : revolved_wall({{R, tb}, {R, H}}, {{R - w, tb}, {R - w, H}}, 1, 40, 2)) b.parts.push_back(p);
  for (auto& p : tube_parts(sweep_rings(cl, rr, rt, 12, [](double) { return 1.0; }).ring, 2, false))
    b.parts.push_back(p);
  b.mass = std::clamp(round_to(volume(b.mesh) * 2300, 0.005), 0.05, 1.0);
  b.friction = 0.5;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.8, 0.3, 0.25), 0.2);
  return b;
}

Built make_banana(Rng& rng) {
  Built b;
  const double L = uniform(rng, 160, 200) * kMm, rmax = uniform(rng, 15, 18) * kMm;
  const double span = uniform(rng, 0.9, 1.2);  // radians of arc
  const double Rc = L / span;
  const int K = 28;
  std::vector<Vector3d> cl;
  std::vector<double> ra, rb;
  for (int k = 0; k <= K; ++k) {
    const double s = static_cast<double>(k) / K, phi = -span / 2 + span * s;
    cl.emplace_back(Rc * std::sin(phi), Rc * std::cos(phi), 0);
    // Tapered body, with a thin stem over the last tenth.
    const double body = 0.25 + 0.75 * std::pow(std::sin(kPi * std::min(s / 0.9, 1.0)), 0.6);
    const double r = s > 0.9 ? 0.3 * rmax : std::max(0.3, body) * rmax;
    ra.push_back(r);
    rb.push_back(r * 0.92);
  }
  b.mesh = sweep(cl, ra, rb, 15, [](double al) { return 1.0 + 0.05 * std::cos(5 * al); });
  b.mass = mass_from(b.mesh, 950);
  b.friction = 0.6;
  b.rolling_friction = 0.003;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.92, 0.80, 0.22), 0.06);
  return b;
}

Built make_hammer(Rng& rng) {
  Built b;
  const double L = uniform(rng, 230, 300) * kMm, hw = uniform(rng, 11, 14) * kMm, hh = uniform(rng, 9, 12) * kMm;
  const double head_len = uniform(rng, 90, 120) * kMm, head_w = uniform(rng, 22, 28) * kMm;
  const double head_h = 2 * hh + uniform(rng, 6, 10) * kMm;
  // Handle along +x, lying on the ground, ending in the middle of the head.
  std::vector<Vector3d> cl;
  std::vector<double> ra, rb;
  for (int k = 0; k <= 6; ++k) {
    const double s = k / 6.0;
    cl.emplace_back(L * s, 0, hh);
    ra.push_back(hh);                     // vertical half-size
    rb.push_back(hw * (1.0 - 0.15 * s));  // slightly thinner towards the head
  }
  Mesh m = sweep(cl, ra, rb, 16);
  const Mesh head = box(Vector3d(L - head_w / 2, -head_len / 2, 0), Vector3d(head_w, head_len, head_h));
  // Wooden handle, steel head (the part of the handle inside the head is counted as wood too).
  b.mass = std::clamp(round_to(volume(m) * 650 + volume(head) * 7850, 0.005), 0.05, 1.0);
  m.append(head);
  b.mesh = m;
  b.friction = 0.6;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.55, 0.38, 0.22), 0.1);
  return b;
}

Built make_lshape(Rng& rng) {
  Built b;
  const double a = uniform(rng, 90, 130) * kMm, c = uniform(rng, 70, 100) * kMm;
  const double w = uniform(rng, 25, 40) * kMm, h = uniform(rng, 20, 35) * kMm;
  // Counter-clockwise outline starting at the reflex corner, fanned from it.
  const std::vector<Vector2d> poly{{w, w}, {w, c}, {0, c}, {0, 0}, {a, 0}, {a, w}};
  b.mesh = extrude(poly, {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}}, 0, h);
  b.parts = {box(Vector3d(0, 0, 0), Vector3d(a, w, h)), box(Vector3d(0, w, 0), Vector3d(w, c - w, h))};
  b.mass = mass_from(b.mesh, 650);  // wood
  b.friction = 0.6;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.3, 0.6, 0.3), 0.2);
  return b;
}

Built make_torus(Rng& rng) {
  Built b;
  const double D = uniform(rng, 55, 67) * kMm, r = uniform(rng, 7, 11) * kMm;
  b.mesh = torus(D / 2 - r, r, 36, 16);
  std::vector<std::vector<Vector3d>> rings(36, std::vector<Vector3d>(16));
  for (int i = 0; i < 36; ++i)
    for (int j = 0; j < 16; ++j) rings[i][j] = torus_point(D / 2 - r, r, 36, 16, i, j).first;
  b.parts = tube_parts(rings, 2, true);  // 18 pieces of 20 degrees
  b.mass = mass_from(b.mesh, 1100);      // rubber ring
  b.friction = 0.8;
  b.rolling_friction = 0.002;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.2, 0.3, 0.8), 0.2);
  return b;
}

Built make_wedge(Rng& rng) {
  Built b;
  const double len = uniform(rng, 60, 110) * kMm, h = uniform(rng, 30, 55) * kMm, depth = uniform(rng, 30, 60) * kMm;
  const double apex = uniform(rng, 0.0, 0.5) * len;  // 0: right-angled door wedge, 0.5: symmetric prism
  // Triangle in the x/z plane, extruded along y: built in x/y and rotated about x by +90 degrees.
  const std::vector<Vector2d> tri{{0, 0}, {len, 0}, {apex, h}};
  Mesh m = extrude(tri, {{0, 1, 2}}, -depth / 2, depth / 2);
  m.transform(rotation(Vector3d::UnitX(), kPi / 2));
  b.mesh = m;
  b.mass = mass_from(b.mesh, 700);
  b.friction = 0.65;
  b.color = jitter_color(rng, Vector3d(0.8, 0.6, 0.2), 0.2);
  return b;
}

Built make_ball(Rng& rng, double d0, double d1, double density) {
  Built b;
  const double R = uniform(rng, d0, d1) / 2 * kMm;
  b.mesh = sphere(R, 24, 40);
  b.mass = mass_from(b.mesh, density);
  b.friction = 0.8;
  b.rolling_friction = 0.005;
  b.spinning_friction = 0.002;
  b.restitution = 0.3;
  b.color = jitter_color(rng, Vector3d(0.9, 0.4, 0.1), 0.3);
  return b;
}

Built make_spray(Rng& rng) {
  Built b;
  const double R = uniform(rng, 28, 32) * kMm, H = uniform(rng, 150, 190) * kMm, rn = 12 * kMm;
  std::vector<ProfilePoint> prof{{0, 0}, {R - 3 * kMm, 0}, {R, 3 * kMm}, {R, H * 0.72}};
  prof.back().crease = false;
  for (int i = 1; i <= 6; ++i) {
    const double s = i / 6.0;
    prof.push_back({rn + (R - rn) * 0.5 * (1 + std::cos(kPi * s)), H * 0.72 + H * 0.12 * s, i == 6});
  }
  prof.push_back({rn, H});
  prof.push_back({0, H});
  Mesh m = lathe(prof, 36);
  // Trigger head: a block on the neck, a nozzle pointing +x and a trigger below it.
  const double hw = 2 * rn + 2 * kMm, hh = 30 * kMm;
  m.append(box(Vector3d(-rn - 6 * kMm, -hw / 2, H - 6 * kMm), Vector3d(2 * rn + 12 * kMm, hw, hh)));
  const double nl = uniform(rng, 30, 40) * kMm;
  m.append(box(Vector3d(rn, -7 * kMm, H + hh - 20 * kMm), Vector3d(nl, 14 * kMm, 12 * kMm)));
  m.append(box(Vector3d(rn + 2 * kMm, -6 * kMm, H - 22 * kMm), Vector3d(10 * kMm, 12 * kMm, 26 * kMm)));
  b.mesh = m;
  b.mass = std::clamp(round_to(volume(lathe(prof, 36)) * 950, 0.005), 0.05, 1.0);
  b.friction = 0.5;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.9, 0.9, 0.9), 0.08);
  return b;
}

Built make_screwdriver(Rng& rng) {
  Built b;
  const double Rh = uniform(rng, 12, 16) * kMm, Lh = uniform(rng, 90, 110) * kMm;
  const double rs = uniform(rng, 2.5, 3.5) * kMm, Ls = uniform(rng, 80, 130) * kMm;
  // Lathe along z (handle end at z = 0), laid along +x afterwards.
  std::vector<ProfilePoint> prof{{0, 0}, {Rh * 0.8, 0}};
  for (int i = 1; i <= 10; ++i) {  // handle: swells to Rh, slight grip ridges, tapers to the ferrule
    const double s = i / 10.0;
    const double r = Rh * (0.85 + 0.15 * std::sin(kPi * s)) * (1 + 0.04 * std::cos(6 * kPi * s));
    prof.push_back({r, Lh * s, false});
  }
  prof.back().crease = true;
  prof.push_back({rs * 2.2, Lh + 8 * kMm});
  prof.push_back({rs, Lh + 12 * kMm});
  prof.push_back({rs, Lh + 12 * kMm + Ls});
  prof.push_back({rs * 0.45, Lh + 18 * kMm + Ls});
  prof.push_back({0, Lh + 18 * kMm + Ls});
  b.mesh = lathe(prof, 24);
  b.mesh.transform(rotation(Vector3d::UnitY(), kPi / 2));
  b.mass = std::clamp(round_to(volume(b.mesh) * 1300 + 0.02, 0.005), 0.05, 1.0);
  b.friction = 0.6;
  b.rolling_friction = 0.003;
  b.concave = true;
  b.color = jitter_color(rng, Vector3d(0.85, 0.15, 0.15), 0.12);
  return b;
}

std::vector<Spec> object_set() {
  using F = Fit;
  auto cereal = [](Rng& r) { return make_box(r, 170, 200, 50, 66, 250, 300, 160, {0.85, 0.7, 0.2}); };
  auto block = [](Rng& r) { return make_box(r, 30, 60, 25, 55, 25, 60, 700, {0.6, 0.35, 0.2}); };
  auto big_box = [](Rng& r) { return make_box(r, 150, 200, 110, 140, 80, 120, 120, {0.7, 0.55, 0.35}); };
  auto can = [](Rng& r) { return make_can(r, 52, 66, 90, 130, 1000); };
  auto tin = [](Rng& r) { return make_can(r, 105, 125, 100, 140, 500); };
  auto small_bowl = [](Rng& r) { return make_bowl(r, 58, 66); };
  auto wide_bowl = [](Rng& r) { return make_bowl(r, 140, 170); };
  auto ball = [](Rng& r) { return make_ball(r, 40, 66, 450); };
  auto big_ball = [](Rng& r) { return make_ball(r, 180, 220, 80); };
  return {
      // train
      {"box", "train", "obj", F::fits, cereal},
      {"box", "train", "stl", F::fits, block},
      {"box", "train", "obj", F::too_wide, big_box},
      {"can", "train", "obj", F::fits, can},
      {"can", "train", "obj", F::fits, can},
      {"bottle", "train", "obj", F::fits, make_bottle},
      {"bottle", "train", "ply", F::fits, make_bottle},
      {"bowl", "train", "obj", F::fits, small_bowl},
      {"bowl", "train", "obj", F::fits, small_bowl},
      {"bowl", "train", "obj", F::too_wide, wide_bowl},
      {"mug", "train", "obj", F::fits, make_mug},
      {"mug", "train", "obj", F::fits, make_mug},
      {"banana", "train", "obj", F::fits, make_banana},
      {"banana", "train", "obj", F::fits, make_banana},
      {"hammer", "train", "obj", F::fits, make_hammer},
      {"hammer", "train", "obj", F::fits, make_hammer},
      {"lshape", "train", "obj", F::fits, make_lshape},
      {"lshape", "train", "stl", F::fits, make_lshape},
      {"torus", "train", "obj", F::fits, make_torus},
      {"torus", "train", "ply", F::fits, make_torus},
      {"wedge", "train", "obj", F::fits, make_wedge},
      {"wedge", "train", "stl", F::fits, make_wedge},
      {"ball", "train", "obj", F::fits, ball},
      {"ball", "train", "ply", F::fits, ball},
      {"spray", "train", "obj", F::fits, make_spray},
      {"screwdriver", "train", "obj", F::fits, make_screwdriver},
      // test: unseen parameters of every family
      {"box", "test", "obj", F::fits, cereal},
      {"box", "test", "stl", F::fits, block},
      {"can", "test", "obj", F::fits, can},
      {"can", "test", "obj", F::too_wide, tin},
      {"bottle", "test", "obj", F::fits, make_bottle},
      {"bowl", "test", "ply", F::fits, small_bowl},
      {"mug", "test", "obj", F::fits, make_mug},
      {"banana", "test", "obj", F::fits, make_banana},
      {"hammer", "test", "obj", F::fits, make_hammer},
      {"lshape", "test", "obj", F::fits, make_lshape},
      {"torus", "test", "obj", F::fits, make_torus},
      {"wedge", "test", "obj", F::fits, make_wedge},
      {"ball", "test", "obj", F::fits, ball},
      {"ball", "test", "ply", F::too_wide, big_ball},
      {"spray", "test", "obj", F::fits, make_spray},
      {"screwdriver", "test", "ply", F::fits, make_screwdriver},
      // val: one more object of every family for calibrating a detector on objects it did not train on, so
      // test stays untouched. Appended last because object i is drawn from seed_seq{seed, i}: the objects
      // above keep their shapes.
      {"box", "val", "obj", F::fits, block},
      {"can", "val", "obj", F::fits, can},
      {"bottle", "val", "obj", F::fits, make_bottle},
      {"bowl", "val", "obj", F::fits, small_bowl},
      {"mug", "val", "obj", F::fits, make_mug},
      {"banana", "val", "obj", F::fits, make_banana},
      {"hammer", "val", "obj", F::fits, make_hammer},
      {"lshape", "val", "obj", F::fits, make_lshape},
      {"torus", "val", "obj", F::fits, make_torus},
      {"wedge", "val", "obj", F::fits, make_wedge},
      {"ball", "val", "obj", F::fits, ball},
      {"spray", "val", "obj", F::fits, make_spray},
      {"screwdriver", "val", "obj", F::fits, make_screwdriver},
  };
}

// ---------------------------------------------------------------------------------------------
// Export through assimp.
// ---------------------------------------------------------------------------------------------

/// One mesh with material 0, its arrays allocated with new[] as ~aiMesh expects; normals only when asked.
aiMesh* to_ai_mesh(const Mesh& m, const std::string& name, bool with_normals) {
  auto* mesh = new aiMesh();
  mesh->mName = aiString(name);
  mesh->mMaterialIndex = 0;
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh->mNumVertices = static_cast<unsigned int>(m.p.size());
  mesh->mVertices = new aiVector3D[m.p.size()];
  if (with_normals) mesh->mNormals = new aiVector3D[m.p.size()];
  for (std::size_t i = 0; i < m.p.size(); ++i) {
    mesh->mVertices[i] =
        aiVector3D(static_cast<float>(m.p[i].x()), static_cast<float>(m.p[i].y()), static_cast<float>(m.p[i].z()));
    if (with_normals)
      mesh->mNormals[i] =
          aiVector3D(static_cast<float>(m.n[i].x()), static_cast<float>(m.n[i].y()), static_cast<float>(m.n[i].z()));
  }
  mesh->mNumFaces = static_cast<unsigned int>(m.f.size());
  mesh->mFaces = new aiFace[m.f.size()];
  for (std::size_t i = 0; i < m.f.size(); ++i) {
    mesh->mFaces[i].mNumIndices = 3;
    mesh->mFaces[i].mIndices = new unsigned int[3]{m.f[i][0], m.f[i][1], m.f[i][2]};
  }
  return mesh;
}

/// Builds a one-mesh aiScene. Arrays are allocated with new[] because ~aiScene/~aiMesh/~aiNode
/// release them with delete[].
std::unique_ptr<aiScene> to_scene(const Mesh& m, const std::string& name, const Vector3d& color) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode(name);
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned int[1]{0};

  auto* mat = new aiMaterial();
  const aiString mat_name(name + "_material");
  mat->AddProperty(&mat_name, AI_MATKEY_NAME);
  const aiColor3D diffuse(static_cast<float>(color.x()), static_cast<float>(color.y()), static_cast<float>(color.z()));
  mat->AddProperty(&diffuse, 1, AI_MATKEY_COLOR_DIFFUSE);
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial* [1] { mat };

  aiMesh* mesh = to_ai_mesh(m, name, true);
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh* [1] { mesh };
  return scene;
}

/// A scene with one node and one mesh per collision part (named part_0, part_1, ...), so a reader that keeps
/// meshes apart sees each part on its own. Normals are left out: collision parts are never shaded.
std::unique_ptr<aiScene> parts_scene(const std::vector<Mesh>& parts, const std::string& name) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode(name + "_collision");
  auto* mat = new aiMaterial();
  const aiString mat_name(name + "_collision_material");
  mat->AddProperty(&mat_name, AI_MATKEY_NAME);
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial* [1] { mat };
  const auto n = static_cast<unsigned int>(parts.size());
  scene->mNumMeshes = n;
  scene->mMeshes = new aiMesh*[n];
  scene->mRootNode->mNumChildren = n;
  scene->mRootNode->mChildren = new aiNode*[n];
  for (unsigned int k = 0; k < n; ++k) {
    const Mesh& m = parts[k];
    aiMesh* mesh = to_ai_mesh(m, "part_" + std::to_string(k), false);
    scene->mMeshes[k] = mesh;
    auto* node = new aiNode("part_" + std::to_string(k));
    node->mParent = scene->mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned int[1]{k};
    scene->mRootNode->mChildren[k] = node;
  }
  return scene;
}

// ---------------------------------------------------------------------------------------------
// Self-check on the file as read back (what the harness will load).
// ---------------------------------------------------------------------------------------------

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

struct CheckError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& file, const std::string& what) { throw CheckError(file + ": " + what); }

/// Reads a collision file back as the harness does (meshes kept apart) and checks it has `expected` parts,
/// each a closed, outward surface: every edge used once in each direction, positive volume.
void check_parts_file(const fs::path& file, std::size_t expected) {
  const std::string fname = file.string();
  Assimp::Importer importer;
  const aiScene* sc = importer.ReadFile(fname, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!sc || !sc->mRootNode) fail(fname, std::string("assimp cannot read it back: ") + importer.GetErrorString());
  if (sc->mNumMeshes != expected)
    fail(fname, "has " + std::to_string(sc->mNumMeshes) + " meshes, expected " + std::to_string(expected) + " parts");
  for (unsigned mi = 0; mi < sc->mNumMeshes; ++mi) {
    const aiMesh* m = sc->mMeshes[mi];
    std::map<std::array<float, 3>, std::uint32_t> weld;
    std::vector<std::uint32_t> id(m->mNumVertices);
    for (unsigned i = 0; i < m->mNumVertices; ++i)
      id[i] = weld.emplace(std::array<float, 3>{m->mVertices[i].x, m->mVertices[i].y, m->mVertices[i].z},
                           static_cast<std::uint32_t>(weld.size()))
                  .first->second;
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    double v = 0;
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) fail(fname, "part " + std::to_string(mi) + " has a non-triangle face");
      for (int e = 0; e < 3; ++e) ++edges[{id[face.mIndices[e]], id[face.mIndices[(e + 1) % 3]]}];
      const aiVector3D &a = m->mVertices[face.mIndices[0]], &b = m->mVertices[face.mIndices[1]],
                       &c = m->mVertices[face.mIndices[2]];
      v += (a ^ b) * c;  // ^ is the cross product, * the dot product
    }
    for (const auto& [e, count] : edges)
      if (count != 1 || edges.count({e.second, e.first}) != 1 || edges.at({e.second, e.first}) != 1)
        fail(fname, "part " + std::to_string(mi) + " is not a closed, consistently wound surface");
    if (!(v > 0)) fail(fname, "part " + std::to_string(mi) + " is wound inward or encloses no volume");
  }
}

/// Narrowest horizontal width of a point set: rotating-calipers minimum over the convex hull's edges.
double min_caliper_width(const std::vector<cv::Point2f>& pts) {
  std::vector<cv::Point2f> hull;
  cv::convexHull(pts, hull);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const cv::Point2f a = hull[i], b = hull[(i + 1) % hull.size()];
    const cv::Point2f d = b - a;
    const double len = std::hypot(d.x, d.y);
    if (len < 1e-9) continue;
    double far = 0;
    for (const auto& q : hull) far = std::max(far, std::abs(d.x * (q.y - a.y) - d.y * (q.x - a.x)) / len);
    best = std::min(best, far);
  }
  return best;
}

/// Top-down parallel-jaw grasp widths from the object's silhouette seen from above.
/// For each closing direction (2 degree steps) the silhouette is cut into strips as wide as a finger pad
/// (20 mm) along the closing direction; the opening a strip needs is the extent of the silhouette inside
/// it. A strip counts as stable only if each jaw's contact (the extreme column, within 0.5 mm) is reached
/// more than 5 mm inside the pad or at both of its edges - otherwise the jaw would touch a rounded flank at
/// the pad's corner and squeeze the object out sideways (a ball gripped off-centre).
GraspWidths grasp_widths(const std::vector<cv::Point2f>& pts, const std::vector<std::array<int, 3>>& tris) {
  constexpr double res = 0.5e-3, pad = 20e-3, tol = 0.5e-3, edge = 5e-3;
  double reach = 0;
  for (const auto& q : pts) reach = std::max(reach, std::hypot(static_cast<double>(q.x), static_cast<double>(q.y)));
  const int N = static_cast<int>(std::ceil(2 * reach / res)) + 16;
  const cv::Point2f c(N / 2.0f, N / 2.0f);
  cv::Mat sil = cv::Mat::zeros(N, N, CV_8U);
  constexpr int shift = 4;
  for (const auto& t : tris) {
    cv::Point poly[3];
    for (int k = 0; k < 3; ++k) {
      const auto& q = pts[t[k]];
      poly[k] = cv::Point(static_cast<int>(std::lround((c.x + q.x / res) * (1 << shift))),
                          static_cast<int>(std::lround((c.y + q.y / res) * (1 << shift))));
    }
    cv::fillConvexPoly(sil, poly, 3, cv::Scalar(255), cv::LINE_8, shift);
  }
  const int W = static_cast<int>(std::lround(pad / res)), tolp = static_cast<int>(std::lround(tol / res));
  const int edgep = static_cast<int>(std::lround(edge / res));
  std::optional<double> best_fit;
  double best_any = std::numeric_limits<double>::infinity();
  cv::Mat rot;
  std::vector<int> left(N), right(N);
  for (int deg = 0; deg < 180; deg += 2) {
    cv::warpAffine(sil, rot, cv::getRotationMatrix2D(c, deg, 1.0), sil.size(), cv::INTER_NEAREST);
    for (int r = 0; r < N; ++r) {
      // First and last filled column; the scans stop there, as most of a row is empty.
      const auto* row = rot.ptr<std::uint8_t>(r);
      const auto filled = [](std::uint8_t v) { return v != 0; };
      const auto* first = std::find_if(row, row + N, filled);
      if (first == row + N) {
        left[r] = right[r] = -1;
        continue;
      }
      const auto last = std::find_if(std::make_reverse_iterator(row + N), std::make_reverse_iterator(first), filled);
      left[r] = static_cast<int>(first - row);
      right[r] = static_cast<int>(&*last - row);
    }
    for (int r0 = 0; r0 + W <= N; r0 += 2) {
      int lo = N, hi = -1;
      for (int r = r0; r < r0 + W; ++r)
        if (left[r] >= 0) {
          lo = std::min(lo, left[r]);
          hi = std::max(hi, right[r]);
        }
      if (hi < 0) continue;
      // Where along the pad each jaw touches.
      auto stable = [&](bool is_left) {
        bool interior = false, first = false, last = false;
        for (int r = r0; r < r0 + W; ++r) {
          if (left[r] < 0) continue;
          const bool touch = is_left ? left[r] <= lo + tolp : right[r] >= hi - tolp;
          if (!touch) continue;
          if (r < r0 + edgep)
            first = true;
          else if (r >= r0 + W - edgep)
            last = true;
          else
            interior = true;
        }
        return interior || (first && last);
      };
      if (!stable(true) || !stable(false)) continue;
      const double width = (hi - lo + 1) * res;
      best_any = std::min(best_any, width);
      if (width >= 15e-3 && width <= 70e-3 && (!best_fit || width < *best_fit)) best_fit = width;
    }
  }
  return {best_fit, best_any};
}

/// A point in the 2D frame of a pose seen from above: the down coordinate dropped, the other two kept as a
/// right-handed frame (u x v = up), which for the authored pose is (x, y).
Vector2d seen_from_above(const RestingPose& pose, const Vector3d& q) {
  return Vector2d(q[(pose.axis + 1) % 3], -pose.sign * q[(pose.axis + 2) % 3]);
}

/// The six candidate resting poses (docs/objects.md, "fits_every_pose"). For each axis direction pointing down:
/// the support polygon is the 2D hull of the vertices within 1 mm of the lowest extent, the pose is stable when
/// the centre of mass projects at least 2 mm inside it, and the silhouette is the mesh seen from above. The
/// authored pose's silhouette is the one `upright` was measured on, so it takes that result.
std::vector<RestingPose> resting_poses(const std::vector<Vector3d>& pos, const std::vector<std::array<int, 3>>& tris,
                                       const Vector3d& centroid, const GraspWidths& upright) {
  constexpr double support_band = 1e-3, min_margin = 2e-3;
  auto to_cv = [](const Vector2d& q) { return cv::Point2f(static_cast<float>(q.x()), static_cast<float>(q.y())); };
  std::vector<RestingPose> poses;
  for (const auto& [axis, sign] : std::vector<std::pair<int, int>>{{2, -1}, {2, 1}, {0, -1}, {0, 1}, {1, -1}, {1, 1}}) {
    RestingPose pose;
    pose.axis = axis;
    pose.sign = sign;
    double lowest = -std::numeric_limits<double>::infinity();  // depth grows downwards: sign * q[axis]
    for (const auto& q : pos) lowest = std::max(lowest, sign * q[axis]);
    std::vector<cv::Point2f> contact, support;
    for (const auto& q : pos)
      if (sign * q[axis] >= lowest - support_band) contact.push_back(to_cv(seen_from_above(pose, q)));
    cv::convexHull(contact, support);
    pose.support_margin = cv::pointPolygonTest(support, to_cv(seen_from_above(pose, centroid)), true);
    pose.stable = pose.support_margin >= min_margin;
    poses.push_back(pose);
  }
  // The silhouettes, where they count (rasterising one costs more than all the other checks of the object).
  const bool any_stable = std::any_of(poses.begin(), poses.end(), [](const RestingPose& p) { return p.stable; });
  for (RestingPose& pose : poses) {
    if (any_stable && !pose.stable) continue;
    if (pose.axis == 2 && pose.sign < 0) {
      pose.grasp = upright;
      continue;
    }
    std::vector<Vector2d> view;
    view.reserve(pos.size());
    Vector2d lo = Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& q : pos) {
      view.push_back(seen_from_above(pose, q));
      lo = lo.cwiseMin(view.back());
      hi = hi.cwiseMax(view.back());
    }
    // Centred on its box: grasp_widths rasterises a disc about the origin, which then stays small.
    std::vector<cv::Point2f> silhouette;
    silhouette.reserve(view.size());
    for (const auto& q : view) silhouette.push_back(to_cv(q - (lo + hi) / 2));
    pose.grasp = grasp_widths(silhouette, tris);
  }
  return poses;
}

/// Reads a written mesh back with assimp and checks it: triangles only, closed and consistently wound
/// (every edge used once in each direction after welding equal positions), every shell with positive
/// volume (outward winding), finite values, unit vertex normals that agree with their faces.
Measured check_mesh_file(const fs::path& file, bool require_normals = true) {
  const std::string fname = file.string();
  Assimp::Importer importer;
  const aiScene* sc = importer.ReadFile(fname, aiProcess_Triangulate);
  if (!sc || !sc->mRootNode) fail(fname, std::string("assimp cannot read it back: ") + importer.GetErrorString());
  std::map<std::array<float, 3>, std::uint32_t> weld;
  std::vector<Vector3d> pos;
  std::vector<std::array<std::uint32_t, 3>> tris;
  std::vector<std::array<Vector3d, 3>> tri_normals;
  bool has_normals = true;
  for (unsigned mi = 0; mi < sc->mNumMeshes; ++mi) {
    const aiMesh* m = sc->mMeshes[mi];
    if (!m->HasNormals()) {
      if (require_normals) fail(fname, "mesh " + std::to_string(mi) + " has no vertex normals");
      has_normals = false;
    }
    std::vector<std::uint32_t> map(m->mNumVertices);
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D& q = m->mVertices[v];
      const aiVector3D nq = m->HasNormals() ? m->mNormals[v] : aiVector3D(0, 0, 1);
      for (float x : {q.x, q.y, q.z, nq.x, nq.y, nq.z})
        if (!std::isfinite(x)) fail(fname, "vertex " + std::to_string(v) + " is not finite");
      if (std::abs(nq.Length() - 1.0f) > 1e-3f)
        fail(fname, "vertex " + std::to_string(v) + " normal has length " + std::to_string(nq.Length()));
      const std::array<float, 3> key{q.x, q.y, q.z};
      auto [it, inserted] = weld.emplace(key, static_cast<std::uint32_t>(pos.size()));
      if (inserted) pos.emplace_back(q.x, q.y, q.z);
      map[v] = it->second;
    }
    for (unsigned fi = 0; fi < m->mNumFaces; ++fi) {
      const aiFace& face = m->mFaces[fi];
      if (face.mNumIndices != 3)
        fail(fname, "face " + std::to_string(fi) + " has " + std::to_string(face.mNumIndices) + " corners");
      std::array<Vector3d, 3> tn;
      for (int k = 0; k < 3; ++k) {
        const aiVector3D nq = m->HasNormals() ? m->mNormals[face.mIndices[k]] : aiVector3D(0, 0, 0);
        tn[k] = Vector3d(nq.x, nq.y, nq.z);
      }
      tris.push_back({map[face.mIndices[0]], map[face.mIndices[1]], map[face.mIndices[2]]});
      tri_normals.push_back(tn);
    }
  }
  Measured out;
  out.has_normals = has_normals;
  out.triangles = tris.size();
  if (tris.empty()) fail(fname, "no triangles");

  // Directed edges: a closed, consistently wound surface uses each edge exactly once per direction.
  std::unordered_map<std::uint64_t, int> directed;
  auto key = [](std::uint32_t a, std::uint32_t b) { return (static_cast<std::uint64_t>(a) << 32) | b; };
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const auto& t = tris[i];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) fail(fname, "triangle " + std::to_string(i) + " is degenerate");
    for (int k = 0; k < 3; ++k) ++directed[key(t[k], t[(k + 1) % 3])];
  }
  for (const auto& [k, count] : directed) {
    const auto a = static_cast<std::uint32_t>(k >> 32), b = static_cast<std::uint32_t>(k & 0xffffffffu);
    const auto rev = directed.find(key(b, a));
    const int rc = rev == directed.end() ? 0 : rev->second;
    if (count != 1 || rc != 1) {
      std::ostringstream s;
      s << "edge (" << pos[a].x() << ", " << pos[a].y() << ", " << pos[a].z() << ") -> (" << pos[b].x() << ", "
        << pos[b].y() << ", " << pos[b].z() << ") is used " << count << " time(s) this way and " << rc
        << " the other: mesh is not closed and consistently wound";
      fail(fname, s.str());
    }
  }
  // Shells (connected components) and their signed volumes; normals against face orientation.
  std::vector<std::uint32_t> parent(pos.size());
  std::iota(parent.begin(), parent.end(), 0u);
  std::function<std::uint32_t(std::uint32_t)> root = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : tris) {
    parent[root(t[1])] = root(t[0]);
    parent[root(t[2])] = root(t[0]);
  }
  std::map<std::uint32_t, double> shell_volume;
  Vector3d volume_moment = Vector3d::Zero();  // sum of tetrahedron volume x centroid, origin as apex
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const auto& t = tris[i];
    const Vector3d& a = pos[t[0]];
    const Vector3d& b = pos[t[1]];
    const Vector3d& c = pos[t[2]];
    shell_volume[root(t[0])] += a.dot(b.cross(c)) / 6.0;
    volume_moment += a.dot(b.cross(c)) / 6.0 * (a + b + c) / 4.0;
    const Vector3d fn = (b - a).cross(c - a);
    const Vector3d vn = tri_normals[i][0] + tri_normals[i][1] + tri_normals[i][2];
    if (fn.norm() < 1e-14) fail(fname, "triangle " + std::to_string(i) + " has zero area");
    if (vn.norm() > 0 && fn.normalized().dot(vn.normalized()) < 0.2)
      fail(fname, "triangle " + std::to_string(i) + ": vertex normals disagree with the winding (cos " +
                      std::to_string(fn.normalized().dot(vn.normalized())) + ")");
  }
  out.shells = shell_volume.size();
  for (const auto& [r, v] : shell_volume) {
    if (!(v > 0)) fail(fname, "a shell has signed volume " + std::to_string(v) + " m^3 (inward winding)");
    out.volume += v;
  }
  out.centroid = volume_moment / out.volume;
  out.lo = out.hi = pos.front();
  for (const auto& q : pos) {
    out.lo = out.lo.cwiseMin(q);
    out.hi = out.hi.cwiseMax(q);
  }
  std::vector<cv::Point2f> pts;
  pts.reserve(pos.size());
  for (const auto& q : pos) pts.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
  out.hull_min_width = min_caliper_width(pts);
  std::vector<std::array<int, 3>> itris;
  for (const auto& t : tris) itris.push_back({static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
  const GraspWidths upright = grasp_widths(pts, itris);
  out.grasp_width = upright.fit;
  out.narrowest_stable = upright.narrowest_stable;
  out.resting_poses = resting_poses(pos, itris, out.centroid, upright);
  return out;
}

void check_object(const std::string& fname, const Spec& spec, const Built& b, const Measured& m) {
  std::ostringstream s;
  s << std::setprecision(4);
  if (m.triangles > 3000) fail(fname, "has " + std::to_string(m.triangles) + " triangles, expected <= 3000");
  if (std::abs(m.lo.z()) > 1e-6) {
    s << "lowest point at z = " << m.lo.z() << " m, expected 0";
    fail(fname, s.str());
  }
  const double cx = (m.lo.x() + m.hi.x()) / 2, cy = (m.lo.y() + m.hi.y()) / 2;
  if (std::abs(cx) > 1e-6 || std::abs(cy) > 1e-6) {
    s << "bounding-box centre at (" << cx << ", " << cy << ") m, expected (0, 0)";
    fail(fname, s.str());
  }
  const Vector3d size = m.hi - m.lo;
  for (int i = 0; i < 3; ++i)
    if (size[i] < 0.005 || size[i] > 0.35) {
      s << "size along "
        << "xyz"[i] << " is " << size[i] << " m, expected 0.005 to 0.35";
      fail(fname, s.str());
    }
  if (b.mass < 0.05 || b.mass > 1.0) {
    s << "mass " << b.mass << " kg, expected 0.05 to 1.0";
    fail(fname, s.str());
  }
  if (spec.fit == Fit::fits && !m.grasp_width) {
    s << "intended to fit the gripper but has no stable top-down grasp width in 15-70 mm (narrowest "
      << m.narrowest_stable * 1e3 << " mm)";
    fail(fname, s.str());
  }
  if (spec.fit == Fit::too_wide && (m.hull_min_width <= 0.09 || m.narrowest_stable <= 0.08)) {
    s << "intended too wide but its narrowest horizontal extent is " << m.hull_min_width * 1e3
      << " mm (must be > 90) and narrowest stable grasp " << m.narrowest_stable * 1e3 << " mm (must be > 80)";
    fail(fname, s.str());
  }
}

// ---------------------------------------------------------------------------------------------
// Object asset YAML.
// ---------------------------------------------------------------------------------------------
void write_yaml(const fs::path& file, const std::string& name, const std::string& mesh_file,
                const std::string& collision_file, const Spec& spec, const Built& b, bool fits_every_pose,
                std::uint64_t seed) {
  YAML::Emitter e;
  e.SetDoublePrecision(6);
  e << YAML::Comment("Generated by make_objects --seed " + std::to_string(seed) + " (family " + spec.family + ", " +
                     spec.split + "); see docs/objects.md");
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << name;
  e << YAML::Key << "mesh" << YAML::Value << mesh_file;
  e << YAML::Key << "scale" << YAML::Value << 1.0;
  e << YAML::Key << "mass" << YAML::Value << round_to(b.mass, 0.001);
  e << YAML::Key << "friction" << YAML::Value << round_to(b.friction, 0.01);
  e << YAML::Key << "rolling_friction" << YAML::Value << round_to(b.rolling_friction, 0.0001);
  e << YAML::Key << "spinning_friction" << YAML::Value << round_to(b.spinning_friction, 0.0001);
  e << YAML::Key << "restitution" << YAML::Value << round_to(b.restitution, 0.01);
  e << YAML::Key << "color" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < 3; ++i) e << round_to(b.color[i], 0.01);
  e << YAML::EndSeq;
  if (!collision_file.empty()) {
    e << YAML::Key << "collision" << YAML::Value << "convex_parts";
    e << YAML::Key << "collision_mesh" << YAML::Value << collision_file;
  } else {
    e << YAML::Key << "collision" << YAML::Value << (b.concave ? "convex_decomposition" : "convex_hull");
  }
  e << YAML::Key << "tags" << YAML::Value << YAML::Flow << YAML::BeginSeq << spec.family
    << (spec.fit == Fit::fits ? "fits" : "too_wide");
  if (fits_every_pose) e << "fits_every_pose";
  e << YAML::EndSeq;
  e << YAML::EndMap;
  if (!e.good()) throw std::runtime_error(file.string() + ": YAML emitter error: " + e.GetLastError());
  std::ofstream os(file, std::ios::binary);
  os << e.c_str() << "\n";
  if (!os) throw std::runtime_error(file.string() + ": cannot write");
}

/// Parses a written object YAML back and checks it holds exactly the loader's keys with the intended values.
void check_yaml(const fs::path& file, const std::string& name, const Built& b, bool fits_every_pose) {
  const std::string f = file.string();
  const YAML::Node y = YAML::LoadFile(f);
  static const std::vector<std::string> keys{
      "name",        "mesh",  "scale",     "mass", "friction", "rolling_friction", "spinning_friction",
      "restitution", "color", "collision", "tags"};
  for (const auto& kv : y) {
    const auto k = kv.first.as<std::string>();
    if (std::find(keys.begin(), keys.end(), k) == keys.end() && k != "collision_mesh")
      fail(f, "unexpected key '" + k + "'");
  }
  if ((y["collision"].as<std::string>() == "convex_parts") != !b.parts.empty() ||
      (y["collision_mesh"] && !fs::exists(file.parent_path() / y["collision_mesh"].as<std::string>())))
    fail(f, "collision: convex_parts must name an existing collision_mesh exactly when the object has parts");
  for (const auto& k : keys)
    if (!y[k]) fail(f, "missing key '" + k + "'");
  if (y["name"].as<std::string>() != name) fail(f, "name: expected " + name + ", got " + y["name"].as<std::string>());
  if (!fs::exists(file.parent_path() / y["mesh"].as<std::string>()))
    fail(f, "mesh: file " + y["mesh"].as<std::string>() + " does not exist beside the YAML");
  if (std::abs(y["mass"].as<double>() - b.mass) > 5e-4)
    fail(f, "mass: expected " + std::to_string(b.mass) + ", got " + y["mass"].as<std::string>());
  const auto color = y["color"].as<std::vector<double>>();
  if (color.size() != 3) fail(f, "color: expected 3 values, got " + std::to_string(color.size()));
  for (int i = 0; i < 3; ++i)
    if (!(color[i] >= 0 && color[i] <= 1))
      fail(f, "color[" + std::to_string(i) + "]: expected in [0, 1], got " + std::to_string(color[i]));
  const auto tags = y["tags"].as<std::vector<std::string>>();
  const auto n_class = std::count(tags.begin(), tags.end(), "fits") + std::count(tags.begin(), tags.end(), "too_wide");
  if (n_class != 1) fail(f, "tags: expected exactly one of fits / too_wide, got " + std::to_string(n_class));
  // fits_every_pose refines fits, so it comes right after it, and only where the measure says so.
  const auto every_pose = std::find(tags.begin(), tags.end(), "fits_every_pose");
  const auto n_every_pose = std::count(tags.begin(), tags.end(), "fits_every_pose");
  if (n_every_pose != (fits_every_pose ? 1 : 0))
    fail(f, std::string("tags: the mesh ") + (fits_every_pose ? "fits" : "does not fit") +
                " in every stable resting pose, so expected fits_every_pose " + (fits_every_pose ? "once" : "absent") +
                ", got it " + std::to_string(n_every_pose) + " time(s)");
  if (fits_every_pose && (every_pose == tags.begin() || *std::prev(every_pose) != "fits"))
    fail(f, "tags: fits_every_pose must follow fits, got it after '" +
                (every_pose == tags.begin() ? std::string("nothing") : *std::prev(every_pose)) + "'");
}

}  // namespace

namespace {

std::string fmt_mm(double metres, int digits = 1) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << metres * 1e3;
  return s.str();
}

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

/// `--self-test`: the checks and measures against shapes whose answers are known, and against broken
/// meshes they must reject. Writes into a folder under the system temp directory. Returns the exit code.
int self_test() {
  const fs::path dir = fs::temp_directory_path() / ("make_objects_self_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  int failures = 0;
  auto expect = [&](bool ok, const std::string& what) {
    std::cout << (ok ? "ok    " : "FAIL  ") << what << "\n";
    if (!ok) ++failures;
  };
  auto write = [&](const Mesh& m, const std::string& file) {
    const fs::path path = dir / file;
    const auto scene = to_scene(m, "t", Vector3d(0.5, 0.5, 0.5));
    Assimp::Exporter ex;
    if (ex.Export(scene.get(), path.extension().string().substr(1), path.string()) != aiReturn_SUCCESS)
      throw std::runtime_error(path.string() + ": export failed: " + ex.GetErrorString());
    return path;
  };
  auto rejects = [&](const Mesh& m, const std::string& file, const std::string& message) {
    try {
      check_mesh_file(write(m, file));
      expect(false, file + " is rejected (" + message + ")");
    } catch (const CheckError& e) {
      const bool named = std::string(e.what()).find(message) != std::string::npos;
      expect(named, file + " is rejected: " + e.what());
    }
  };
  auto near = [](double a, double b, double tol) { return std::abs(a - b) <= tol; };
  auto mm = [](double v) { return fmt_mm(v, 2) + " mm"; };

  // A 40 x 30 x 20 mm box in each format: exact volume and widths.
  Mesh cube = box(Vector3d(-0.02, -0.015, 0), Vector3d(0.04, 0.03, 0.02));
  for (const std::string ext : {"obj", "stl", "ply"}) {
    const Measured m = check_mesh_file(write(cube, "box." + ext));
    expect(near(m.volume, 24e-6, 1e-10), "box." + ext + " volume " + std::to_string(m.volume * 1e6) + " cm^3 (24)");
    expect(near(m.hull_min_width, 0.03, 1e-6), "box." + ext + " narrowest extent " + mm(m.hull_min_width) + " (30)");
    expect(m.grasp_width && near(*m.grasp_width, 0.03, 1e-3),
           "box." + ext + " grasp width " + mm(m.narrowest_stable) + " (30 within 1 mm)");
  }
  // Spheres: the polyhedron's volume is just below 4/3 pi R^3; the stable grasp is the diameter, not a flank.
  for (const double D : {0.06, 0.1}) {
    const Mesh s = sphere(D / 2, 24, 40);
    const Measured m = check_mesh_file(write(s, "sphere" + fmt_mm(D, 0) + ".obj"));
    const double exact = 4.0 / 3.0 * kPi * std::pow(D / 2, 3);
    expect(m.volume < exact && m.volume > 0.98 * exact,
           "sphere " + mm(D) + " volume within 2% below 4/3 pi R^3 (" + std::to_string(m.volume / exact) + ")");
    expect(near(m.narrowest_stable, D, 2e-3), "sphere " + mm(D) + " narrowest stable grasp " + mm(m.narrowest_stable));
    expect(D < 0.07 ? m.grasp_width.has_value() : !m.grasp_width.has_value(),
           "sphere " + mm(D) + (D < 0.07 ? " fits" : " does not fit"));
  }
  // A lathe cup: volume of the revolved profile, (pi R^2 H - pi r^2 (H - t)) for a straight-walled cup.
  {
    const double R = 0.03, r = 0.025, H = 0.08, t = 0.005;
    const Mesh cup = lathe({{0, 0}, {R, 0}, {R, H}, {r, H}, {r, t}, {0, t}}, 64);
    const Measured m = check_mesh_file(write(cup, "cup.obj"));
    const double exact = kPi * R * R * H - kPi * r * r * (H - t);
    const double poly = exact * std::sin(2 * kPi / 64) / (2 * kPi / 64);  // inscribed 64-gon area ratio
    expect(near(m.volume, poly, 1e-9),
           "cup volume " + std::to_string(m.volume * 1e6) + " cm^3 (" + std::to_string(poly * 1e6) + ")");
  }
  // Torus: Pappus, 2 pi^2 R r^2 (polygonal sections make it slightly smaller).
  {
    const Measured m = check_mesh_file(write(torus(0.025, 0.008, 48, 20), "torus.obj"));
    const double exact = 2 * kPi * kPi * 0.025 * 0.008 * 0.008;
    expect(m.volume < exact && m.volume > 0.97 * exact, "torus volume ratio " + std::to_string(m.volume / exact));
  }
  // Mugs: two overlapping closed shells; the narrowest stable grasp is across the handle.
  {
    Rng rng(1);
    Built mug = make_mug(rng);
    mug.mesh.to_bottom_centre();
    const Measured m = check_mesh_file(write(mug.mesh, "mug.obj"));
    expect(m.shells == 2, "mug has " + std::to_string(m.shells) + " shells (2)");
    expect(near(m.narrowest_stable, 2 * 1.25 * 5.5e-3, 1.5e-3),
           "mug handle grasp " + mm(m.narrowest_stable) + " (13.75)");
  }
  // fits_every_pose: the six axis poses, which of them are stable, and each stable pose's silhouette.
  auto stable_poses = [](const Measured& m) {
    std::string names;
    for (const RestingPose& p : m.resting_poses)
      if (p.stable) names += (names.empty() ? "" : " ") + p.axis_name();
    return names.empty() ? std::string("none") : names;
  };
  auto pose = [](const Measured& m, const std::string& axis_name) -> const RestingPose& {
    for (const RestingPose& p : m.resting_poses)
      if (p.axis_name() == axis_name) return p;
    throw std::logic_error("no pose " + axis_name);
  };
  auto fit_of = [&](const RestingPose& p) { return p.grasp && p.grasp->fit ? mm(*p.grasp->fit) : std::string("none"); };
  {
    // The 40 x 30 x 20 mm block rests on any face, and every view has a side within the stroke.
    const Measured m = check_mesh_file(dir / "box.obj");
    expect(stable_poses(m) == "-z +z -x +x -y +y", "box 40x30x20 stable poses: " + stable_poses(m) + " (all six)");
    expect(near(pose(m, "-x").support_margin, 0.01, 1e-6),
           "box 40x30x20 on its 30x20 end: centre of mass " + mm(pose(m, "-x").support_margin) + " inside (10)");
    const RestingPose& end = pose(m, "+x");
    expect(end.grasp && end.grasp->fit && near(*end.grasp->fit, 0.02, 1e-3),
           "box 40x30x20 on its end: grasp " + fit_of(end) + " (20 within 1 mm)");
    expect(m.fits_every_pose(), "box 40x30x20 fits_every_pose");
  }
  {
    // A cereal box 60 x 200 x 250 mm: lying flat (x down) its 200 x 250 face has no grasp, so it lacks the tag.
    const Measured m = check_mesh_file(write(box(Vector3d(-0.03, -0.1, 0), Vector3d(0.06, 0.2, 0.25)), "cereal.obj"));
    expect(stable_poses(m) == "-z +z -x +x -y +y", "box 60x200x250 stable poses: " + stable_poses(m) + " (all six)");
    for (const std::string axis : {"-z", "+z", "-y", "+y"}) {
      const RestingPose& p = pose(m, axis);
      expect(p.grasp && p.grasp->fit && near(*p.grasp->fit, 0.06, 1e-3),
             "box 60x200x250, " + p.name() + ": grasp " + fit_of(p) + " (60 within 1 mm)");
    }
    for (const std::string axis : {"-x", "+x"})
      expect(pose(m, axis).grasp && !pose(m, axis).grasp->fit,
             "box 60x200x250 lying flat, " + axis + " down: grasp " + fit_of(pose(m, axis)) + " (none)");
    expect(m.grasp_width && !m.fits_every_pose(), "box 60x200x250 fits upright, not fits_every_pose");
  }
  {
    // A slab 5 x 100 x 200 mm standing on its 5 x 100 end: its centre of mass is 2.5 mm inside the edge it
    // stands on, which the 2 mm margin accepts, so it counts as resting there (and on its 5 x 200 edges). Seen
    // from above standing it is 5 mm thin, too thin for a grasp, so it has neither tag.
    const Measured m = check_mesh_file(write(box(Vector3d(-0.0025, -0.05, 0), Vector3d(0.005, 0.1, 0.2)), "slab.obj"));
    expect(stable_poses(m) == "-z +z -x +x -y +y", "slab 5x100x200 stable poses: " + stable_poses(m) + " (all six)");
    expect(near(pose(m, "-z").support_margin, 0.0025, 1e-6),
           "slab 5x100x200 on its end: centre of mass " + mm(pose(m, "-z").support_margin) + " inside (2.5)");
    expect(!m.grasp_width && !m.fits_every_pose(), "slab 5x100x200 neither fits nor fits_every_pose");
  }
  {
    // A tile 3 x 40 x 100 mm standing on its 3 x 40 end topples (1.5 mm margin), and so it does from its
    // 3 x 100 edges; it rests only flat (x down), where it is grasped across 40 mm. It gets the tag although its
    // edge-on view, a 100 x 3 mm strip, has no grasp: the 100 x 3 x 40 box below is that view.
    const Measured m = check_mesh_file(write(box(Vector3d(-0.0015, -0.02, 0), Vector3d(0.003, 0.04, 0.1)), "tile.obj"));
    expect(stable_poses(m) == "-x +x", "tile 3x40x100 stable poses: " + stable_poses(m) + " (-x +x)");
    expect(near(pose(m, "-z").support_margin, 0.0015, 1e-6) && !pose(m, "-y").stable,
           "tile 3x40x100 on its end: centre of mass " + mm(pose(m, "-z").support_margin) + " inside (1.5), topples");
    expect(pose(m, "-x").grasp && pose(m, "-x").grasp->fit && near(*pose(m, "-x").grasp->fit, 0.04, 1e-3),
           "tile 3x40x100 lying flat: grasp " + fit_of(pose(m, "-x")) + " (40 within 1 mm)");
    expect(m.grasp_width && m.fits_every_pose(), "tile 3x40x100 fits_every_pose");
    const Measured edge_on =
        check_mesh_file(write(box(Vector3d(-0.05, -0.0015, 0), Vector3d(0.1, 0.003, 0.04)), "tile_edge.obj"));
    expect(!edge_on.grasp_width, "tile seen edge-on (100 x 3 mm) has no grasp in 15-70 mm");
  }
  {
    // A 40 mm cube standing on a corner: no candidate is stable, so all six views must fit (they do).
    Mesh corner = box(Vector3d(-0.02, -0.02, -0.02), Vector3d(0.04, 0.04, 0.04));
    corner.transform(rotation(Vector3d::UnitX(), kPi / 4))
        .transform(rotation(Vector3d::UnitY(), std::atan(std::sqrt(0.5))));  // body diagonal vertical
    const Measured m = check_mesh_file(write(corner.to_bottom_centre(), "corner.obj"));
    expect(stable_poses(m) == "none", "cube on a corner stable poses: " + stable_poses(m) + " (none)");
    expect(std::all_of(m.resting_poses.begin(), m.resting_poses.end(), [](const RestingPose& p) { return p.grasp; }) &&
               m.fits_every_pose(),
           "cube on a corner: all six views measured, fits_every_pose");
  }
  // The YAML check wants fits_every_pose exactly where measured, right after fits.
  {
    Built block;
    block.mesh = cube;
    const Spec spec{"box", "train", "obj", Fit::fits, nullptr};
    const fs::path yaml = dir / "block.yaml";
    auto check_tags = [&](const std::string& tags, bool measured, const std::string& message) {
      write_yaml(yaml, "block", "box.obj", "", spec, block, false, 7);
      std::ifstream in(yaml);
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      in.close();
      text.replace(text.find("tags: [box, fits]"), 17, "tags: " + tags);
      std::ofstream(yaml, std::ios::binary) << text;
      try {
        check_yaml(yaml, "block", block, measured);
        expect(message.empty(), "tags: " + tags + (measured ? " (measured)" : " (not measured)") + " accepted");
      } catch (const CheckError& e) {
        expect(!message.empty() && std::string(e.what()).find(message) != std::string::npos,
               "tags: " + tags + " rejected: " + e.what());
      }
    };
    check_tags("[box, fits, fits_every_pose]", true, "");
    check_tags("[box, fits]", true, "expected fits_every_pose once");
    check_tags("[box, fits, fits_every_pose]", false, "expected fits_every_pose absent");
    check_tags("[box, fits_every_pose, fits]", true, "must follow fits");
  }
  // Broken meshes must be rejected with the reason named.
  {
    Mesh open = cube;
    open.f.pop_back();
    rejects(open, "open.obj", "not closed");
    Mesh flipped = cube;
    std::swap(flipped.f[3][1], flipped.f[3][2]);
    rejects(flipped, "flipped.obj", "not closed");
    Mesh inside_out = cube;
    for (auto& t : inside_out.f) std::swap(t[1], t[2]);
    for (auto& v : inside_out.n) v = -v;
    rejects(inside_out, "inside_out.obj", "inward winding");
    Mesh bad_normals = cube;
    for (auto& v : bad_normals.n) v = -v;
    rejects(bad_normals, "bad_normals.obj", "disagree with the winding");
  }
  fs::remove_all(dir);
  std::cout << (failures ? std::to_string(failures) + " check(s) failed\n" : "all self-test checks passed\n");
  return failures ? 1 : 0;
}

}  // namespace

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
  bool run_self_test = false;
  app.add_flag("--self-test", run_self_test, "check the checks on shapes with known answers and on broken meshes");
  CLI11_PARSE(app, argc, argv);
  if (run_self_test) {
    try {
      return self_test();
    } catch (const std::exception& ex) {
      std::cerr << "make_objects: self-test: " << ex.what() << "\n";
      return 1;
    }
  }
  if (!check.empty()) return check_files(check);

  const auto t0 = std::chrono::steady_clock::now();
  try {
    const auto specs = object_set();
    std::map<std::string, int> counter;
    std::ostringstream manifest;
    manifest << "name,split,family,mesh,size_x_mm,size_y_mm,size_z_mm,triangles,shells,mass_kg,"
                "narrowest_grasp_mm,narrowest_extent_mm,fits_every_pose,class\n";
    std::cout << std::left << std::setw(16) << "name" << std::setw(6) << "split" << std::setw(13) << "family"
              << std::setw(15) << "size mm" << std::setw(6) << "tris" << std::setw(7) << "kg" << std::setw(7) << "grasp"
              << std::setw(7) << "extent"
              << "class\n";
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const Spec& spec = specs[i];
      std::seed_seq ss{static_cast<std::uint32_t>(seed & 0xffffffffu), static_cast<std::uint32_t>(seed >> 32),
                       static_cast<std::uint32_t>(i)};
      Rng rng(ss);
      Built b = spec.build(rng);
      const Vector3d offset = b.mesh.bottom_centre_offset();
      b.mesh.translate(offset);
      for (auto& part : b.parts) part.translate(offset);
      for (int k = 0; k < 3; ++k) b.color[k] = round_to(b.color[k], 0.01);  // same colour in mesh and YAML

      std::ostringstream nm;
      nm << spec.family << "_" << std::setw(2) << std::setfill('0') << ++counter[spec.family];
      const std::string name = nm.str();
      const fs::path dir = fs::path(out_dir) / spec.split;
      fs::create_directories(dir);
      const std::string mesh_file = name + "." + spec.format;
      const fs::path mesh_path = dir / mesh_file;

      const auto scene = to_scene(b.mesh, name, b.color);
      Assimp::Exporter exporter;
      if (exporter.Export(scene.get(), spec.format, mesh_path.string()) != aiReturn_SUCCESS)
        throw std::runtime_error(mesh_path.string() + ": assimp export failed: " + exporter.GetErrorString());

      const Measured m = check_mesh_file(mesh_path);
      check_object(mesh_path.string(), spec, b, m);
      const bool every_pose = spec.fit == Fit::fits && m.fits_every_pose();
      std::string collision_file;
      if (!b.parts.empty()) {
        // OBJ keeps the parts apart as groups, whatever the render mesh's format.
        collision_file = name + "_collision.obj";
        const auto parts = parts_scene(b.parts, name);
        if (exporter.Export(parts.get(), "objnomtl", (dir / collision_file).string()) != aiReturn_SUCCESS)
          throw std::runtime_error((dir / collision_file).string() +
                                   ": assimp export failed: " + exporter.GetErrorString());
        check_parts_file(dir / collision_file, b.parts.size());
      }
      write_yaml(dir / (name + ".yaml"), name, mesh_file, collision_file, spec, b, every_pose, seed);
      check_yaml(dir / (name + ".yaml"), name, b, every_pose);

      const Vector3d size = m.hi - m.lo;
      const std::string dims = fmt_mm(size.x(), 0) + "x" + fmt_mm(size.y(), 0) + "x" + fmt_mm(size.z(), 0);
      const std::string cls = spec.fit == Fit::fits ? "fits" : "too_wide";
      std::ostringstream mass;
      mass << std::fixed << std::setprecision(3) << b.mass;
      std::cout << std::left << std::setw(16) << name << std::setw(6) << spec.split << std::setw(13) << spec.family
                << std::setw(15) << dims << std::setw(6) << m.triangles << std::setw(7) << mass.str() << std::setw(7)
                << fmt_mm(m.narrowest_stable) << std::setw(7) << fmt_mm(m.hull_min_width) << cls
                << (every_pose ? ", fits_every_pose" : "") << "\n";
      manifest << name << "," << spec.split << "," << spec.family << "," << spec.split << "/" << mesh_file << ","
               << fmt_mm(size.x()) << "," << fmt_mm(size.y()) << "," << fmt_mm(size.z()) << "," << m.triangles << ","
               << m.shells << "," << mass.str() << "," << fmt_mm(m.narrowest_stable) << "," << fmt_mm(m.hull_min_width)
               << "," << (every_pose ? "yes" : "no") << "," << cls << "\n";
    }
    const fs::path mpath = fs::path(out_dir) / "manifest.csv";
    std::ofstream mf(mpath, std::ios::binary);
    mf << manifest.str();
    if (!mf) throw std::runtime_error(mpath.string() + ": cannot write");
  } catch (const std::exception& ex) {
    std::cerr << "make_objects: " << ex.what() << "\n";
    return 1;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "wrote and checked the object set in " << std::fixed << std::setprecision(2) << secs << " s\n";
  return 0;
}
