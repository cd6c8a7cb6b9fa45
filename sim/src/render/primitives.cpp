// Simple closed meshes (box, sphere, cylinder) with outward counter-clockwise winding.
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "graspbench/render/renderer.hpp"

namespace graspbench::sim {
namespace {

void addQuad(RenderMesh& m, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
             const Eigen::Vector3f& d, const Eigen::Vector3f& normal) {
  const auto base = static_cast<uint32_t>(m.positions.size());
  for (const Eigen::Vector3f* p : {&a, &b, &c, &d}) {
    m.positions.push_back(*p);
    m.normals.push_back(normal);
  }
  for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
}

}  // namespace

RenderMesh makeBoxMesh(const Eigen::Vector3f& size, const Eigen::Vector4f& color) {
  if (!(size.minCoeff() > 0.f) || !size.allFinite())
    throw std::invalid_argument("makeBoxMesh: size: expected > 0 on every axis, got (" + std::to_string(size.x()) +
                                ", " + std::to_string(size.y()) + ", " + std::to_string(size.z()) + ")");
  RenderMesh m;
  m.color = color;
  const Eigen::Vector3f h = size / 2.f;
  // For each axis and sign: a face whose corners run counter-clockwise seen from outside.
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {1.f, -1.f}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = sign;
      auto corner = [&](float su, float sv) {
        Eigen::Vector3f p;
        p[axis] = sign * h[axis];
        p[u] = su * h[u];
        p[v] = sv * h[v];
        return p;
      };
      if (sign > 0)
        addQuad(m, corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1), n);
      else
        addQuad(m, corner(-1, -1), corner(-1, 1), corner(1, 1), corner(1, -1), n);
    }
  }
  return m;
}

RenderMesh makeSphereMesh(float radius, int segments, int rings, const Eigen::Vector4f& color) {
  if (!(radius > 0.f) || segments < 3 || rings < 2)
    throw std::invalid_argument("makeSphereMesh: expected radius > 0, segments >= 3, rings >= 2, got " +
                                std::to_string(radius) + ", " + std::to_string(segments) + ", " +
                                std::to_string(rings));
  RenderMesh m;
  m.color = color;
  const float pi = std::numbers::pi_v<float>;
  for (int r = 0; r <= rings; ++r) {
    const float theta = pi * static_cast<float>(r) / static_cast<float>(rings);  // from +z down to -z
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.f * pi * static_cast<float>(s) / static_cast<float>(segments);
      const Eigen::Vector3f n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      m.positions.push_back(radius * n);
      m.normals.push_back(n);
    }
  }
  const auto row = static_cast<uint32_t>(segments + 1);
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = r * row + s, b = a + 1, c = a + row, d = c + 1;
      if (r != 0) m.indices.insert(m.indices.end(), {a, c, b});  // skip degenerate pole triangles
      if (r != rings - 1) m.indices.insert(m.indices.end(), {b, c, d});
    }
  }
  return m;
}

RenderMesh makeCylinderMesh(float radius, float length, int segments, const Eigen::Vector4f& color) {
  if (!(radius > 0.f) || !(length > 0.f) || segments < 3)
    throw std::invalid_argument("makeCylinderMesh: expected radius > 0, length > 0, segments >= 3, got " +
                                std::to_string(radius) + ", " + std::to_string(length) + ", " +
                                std::to_string(segments));
  RenderMesh m;
  m.color = color;
  const float pi = std::numbers::pi_v<float>, hz = length / 2.f;
  // Side: a ring of vertex pairs with radial normals.
  for (int s = 0; s <= segments; ++s) {
    const float phi = 2.f * pi * static_cast<float>(s) / static_cast<float>(segments);
    const Eigen::Vector3f n(std::cos(phi), std::sin(phi), 0.f);
    m.positions.push_back(radius * n + Eigen::Vector3f(0, 0, -hz));
    m.normals.push_back(n);
    m.positions.push_back(radius * n + Eigen::Vector3f(0, 0, hz));
    m.normals.push_back(n);
  }
  for (int s = 0; s < segments; ++s) {
    const uint32_t a = 2 * s, b = a + 1, c = a + 2, d = a + 3;  // a, c bottom; b, d top
    m.indices.insert(m.indices.end(), {a, c, d, a, d, b});
  }
  // Caps: a centre vertex and a ring each, flat normals.
  for (float sign : {1.f, -1.f}) {
    const auto centre = static_cast<uint32_t>(m.positions.size());
    const Eigen::Vector3f n(0, 0, sign);
    m.positions.emplace_back(0.f, 0.f, sign * hz);
    m.normals.push_back(n);
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.f * pi * static_cast<float>(s) / static_cast<float>(segments);
      m.positions.emplace_back(radius * std::cos(phi), radius * std::sin(phi), sign * hz);
      m.normals.push_back(n);
    }
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = centre + 1 + s, b = a + 1;
      if (sign > 0)
        m.indices.insert(m.indices.end(), {centre, a, b});
      else
        m.indices.insert(m.indices.end(), {centre, b, a});
    }
  }
  return m;
}

}  // namespace graspbench::sim
