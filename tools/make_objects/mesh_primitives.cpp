// The mesh primitives of the object families (mesh_primitives.hpp).

#include "make_objects/mesh_primitives.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace make_objects {

double uniform(Rng& rng, double a, double b) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return a + (b - a) * u;
}

double round_to(double v, double step) { return std::round(v / step) * step; }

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

Mesh box(const Vector3d& lo, const Vector3d& size) {
  const std::vector<Vector2d> rect{{lo.x(), lo.y()},
                                   {lo.x() + size.x(), lo.y()},
                                   {lo.x() + size.x(), lo.y() + size.y()},
                                   {lo.x(), lo.y() + size.y()}};
  return extrude(rect, {{0, 1, 2}, {0, 2, 3}}, lo.z(), lo.z() + size.z());
}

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

Mesh sweep(const std::vector<Vector3d>& c, const std::vector<double>& ra, const std::vector<double>& rb, int sides,
           const std::function<double(double)>& wobble) {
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

std::pair<Vector3d, Vector3d> torus_point(double R, double r, int major, int minor, int i, int j) {
  const double u = 2 * kPi * i / major;
  const double v = 2 * kPi * j / minor;
  const Vector3d nr(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
  const Vector3d pos(R * std::cos(u), R * std::sin(u), 0);
  return {pos + r * nr, nr};
}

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

Mesh sphere(double R, int rings, int segments) {
  std::vector<ProfilePoint> prof;
  for (int i = 0; i <= rings; ++i) {
    const double th = -kPi / 2 + kPi * i / rings;
    prof.push_back({i == 0 || i == rings ? 0.0 : R * std::cos(th), R * std::sin(th), false});
  }
  return lathe(prof, segments);
}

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

double volume(const Mesh& m) {
  double v = 0;
  for (const auto& t : m.f) v += m.p[t[0]].dot(m.p[t[1]].cross(m.p[t[2]])) / 6.0;
  return v;
}

}  // namespace make_objects
