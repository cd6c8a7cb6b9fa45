// The checks of a written mesh on the file as read back, and its measures (checks.hpp).

#include "make_objects/checks.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace make_objects {

namespace fs = std::filesystem;

void fail(const std::string& file, const std::string& what) { throw CheckError(file + ": " + what); }

std::string fmt_mm(double metres, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << metres * 1e3;
  return s.str();
}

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

namespace {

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

/// A mesh file as read back: positions welded across its meshes, the triangles on them and their corners' normals.
struct ReadBack {
  std::vector<Vector3d> pos;                         ///< distinct positions, metres
  std::vector<std::array<std::uint32_t, 3>> tris;    ///< indices into pos, wound as in the file
  std::vector<std::array<Vector3d, 3>> tri_normals;  ///< each triangle's vertex normals (zero where the mesh has none)
  bool has_normals = true;                           ///< every mesh in the file carries vertex normals
};

/// Welds the vertices of `m` into `pos` by equal position (`weld` spans the file's meshes) and returns where each
/// vertex went; fails on a non-finite value or a normal that is not of unit length.
std::vector<std::uint32_t> weld_vertices(const std::string& fname, const aiMesh& m,
                                         std::map<std::array<float, 3>, std::uint32_t>& weld,
                                         std::vector<Vector3d>& pos) {
  std::vector<std::uint32_t> map(m.mNumVertices);
  for (unsigned v = 0; v < m.mNumVertices; ++v) {
    const aiVector3D& q = m.mVertices[v];
    const aiVector3D nq = m.HasNormals() ? m.mNormals[v] : aiVector3D(0, 0, 1);
    for (float x : {q.x, q.y, q.z, nq.x, nq.y, nq.z})
      if (!std::isfinite(x)) fail(fname, "vertex " + std::to_string(v) + " is not finite");
    if (std::abs(nq.Length() - 1.0f) > 1e-3f)
      fail(fname, "vertex " + std::to_string(v) + " normal has length " + std::to_string(nq.Length()));
    const std::array<float, 3> key{q.x, q.y, q.z};
    auto [it, inserted] = weld.emplace(key, static_cast<std::uint32_t>(pos.size()));
    if (inserted) pos.emplace_back(q.x, q.y, q.z);
    map[v] = it->second;
  }
  return map;
}

/// Appends the faces of `m` to `read` on the welded vertices `map`; fails on a face that is not a triangle.
void append_faces(const std::string& fname, const aiMesh& m, const std::vector<std::uint32_t>& map, ReadBack& read) {
  for (unsigned fi = 0; fi < m.mNumFaces; ++fi) {
    const aiFace& face = m.mFaces[fi];
    if (face.mNumIndices != 3)
      fail(fname, "face " + std::to_string(fi) + " has " + std::to_string(face.mNumIndices) + " corners");
    std::array<Vector3d, 3> tn;
    for (int k = 0; k < 3; ++k) {
      const aiVector3D nq = m.HasNormals() ? m.mNormals[face.mIndices[k]] : aiVector3D(0, 0, 0);
      tn[k] = Vector3d(nq.x, nq.y, nq.z);
    }
    read.tris.push_back({map[face.mIndices[0]], map[face.mIndices[1]], map[face.mIndices[2]]});
    read.tri_normals.push_back(tn);
  }
}

/// Reads `fname` with assimp (polygons triangulated) into one welded triangle list.
ReadBack read_back(const std::string& fname, bool require_normals) {
  Assimp::Importer importer;
  const aiScene* sc = importer.ReadFile(fname, aiProcess_Triangulate);
  if (!sc || !sc->mRootNode) fail(fname, std::string("assimp cannot read it back: ") + importer.GetErrorString());
  std::map<std::array<float, 3>, std::uint32_t> weld;
  ReadBack read;
  for (unsigned mi = 0; mi < sc->mNumMeshes; ++mi) {
    const aiMesh* m = sc->mMeshes[mi];
    if (!m->HasNormals()) {
      if (require_normals) fail(fname, "mesh " + std::to_string(mi) + " has no vertex normals");
      read.has_normals = false;
    }
    const std::vector<std::uint32_t> map = weld_vertices(fname, *m, weld, read.pos);
    append_faces(fname, *m, map, read);
  }
  return read;
}

/// Fails unless every triangle has three distinct corners and the surface is closed and consistently wound.
void check_closed(const std::string& fname, const std::vector<Vector3d>& pos,
                  const std::vector<std::array<std::uint32_t, 3>>& tris) {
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
}

/// The shells (connected components), their signed volumes and the volume centroid into `out`; fails on a
/// zero-area triangle, vertex normals against the winding, or a shell wound inward.
void measure_shells(const std::string& fname, const ReadBack& read, Measured& out) {
  const std::vector<Vector3d>& pos = read.pos;
  const std::vector<std::array<std::uint32_t, 3>>& tris = read.tris;
  const std::vector<std::array<Vector3d, 3>>& tri_normals = read.tri_normals;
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
}

/// The bounding box, the narrowest extent and the top-down grasp widths, upright and in the resting poses, into
/// `out`; the resting poses need `out.centroid`, so this stage comes after measure_shells().
void measure_silhouettes(const ReadBack& read, Measured& out) {
  const std::vector<Vector3d>& pos = read.pos;
  const std::vector<std::array<std::uint32_t, 3>>& tris = read.tris;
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
}

}  // namespace

Measured check_mesh_file(const fs::path& file, bool require_normals) {
  const std::string fname = file.string();
  const ReadBack read = read_back(fname, require_normals);
  Measured out;
  out.has_normals = read.has_normals;
  out.triangles = read.tris.size();
  if (read.tris.empty()) fail(fname, "no triangles");
  check_closed(fname, read.pos, read.tris);
  measure_shells(fname, read, out);
  measure_silhouettes(read, out);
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

}  // namespace make_objects
