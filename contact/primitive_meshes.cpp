#include "contact/primitive_meshes.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace graspsim::contact {

TriangleMesh box_mesh(const glm::dvec3& h, int n) {
  if (n < 1 || !(h.x > 0.0 && h.y > 0.0 && h.z > 0.0)) {
    throw std::invalid_argument("box_mesh: half extents must be positive and subdivisions >= 1");
  }
  TriangleMesh mesh;
  // each face: axis k, sign s; u and v span it so that u x v points outwards
  for (int k = 0; k < 3; ++k) {
    for (int s = -1; s <= 1; s += 2) {
      const int ku = (k + 1) % 3;
      const int kv = (k + 2) % 3;
      const auto base = static_cast<std::uint32_t>(mesh.vertices_m.size());
      for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
          glm::dvec3 p(0.0);
          p[k] = s * h[k];
          p[ku] = h[ku] * (-1.0 + 2.0 * i / n);
          p[kv] = h[kv] * (-1.0 + 2.0 * j / n);
          mesh.vertices_m.push_back(p);
        }
      }
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const std::uint32_t a = base + static_cast<std::uint32_t>(j * (n + 1) + i);
          const std::uint32_t b = a + 1;
          const std::uint32_t c = a + static_cast<std::uint32_t>(n + 1);
          const std::uint32_t d = c + 1;
          if (s > 0) {
            mesh.triangles.push_back({a, b, d});
            mesh.triangles.push_back({a, d, c});
          } else {
            mesh.triangles.push_back({a, d, b});
            mesh.triangles.push_back({a, c, d});
          }
        }
      }
    }
  }
  return mesh;
}

TriangleMesh sphere_mesh(double radius_m, int rings, int segments) {
  if (!(radius_m > 0.0) || rings < 2 || segments < 3) {
    throw std::invalid_argument("sphere_mesh: radius must be positive, rings >= 2, segments >= 3");
  }
  TriangleMesh mesh;
  mesh.vertices_m.push_back({0.0, 0.0, radius_m});
  for (int i = 1; i < rings; ++i) {
    const double theta = std::numbers::pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / segments;
      mesh.vertices_m.push_back(
          {radius_m * std::sin(theta) * std::cos(phi), radius_m * std::sin(theta) * std::sin(phi), radius_m * std::cos(theta)});
    }
  }
  mesh.vertices_m.push_back({0.0, 0.0, -radius_m});
  const auto ring = [segments](int i, int j) {
    return static_cast<std::uint32_t>(1 + (i - 1) * segments + (j % segments));
  };
  const auto south = static_cast<std::uint32_t>(mesh.vertices_m.size() - 1);
  for (int j = 0; j < segments; ++j) {
    mesh.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
    for (int i = 1; i < rings - 1; ++i) {
      mesh.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      mesh.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
    mesh.triangles.push_back({ring(rings - 1, j), south, ring(rings - 1, j + 1)});
  }
  return mesh;
}

}  // namespace graspsim::contact
