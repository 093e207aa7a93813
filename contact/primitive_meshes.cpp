#include "contact/primitive_meshes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "contact/triangle_queries.hpp"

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

namespace {

// The 12 vertices of an icosahedron, (0, +-1, +-g), (+-1, +-g, 0), (+-g, 0, +-1) with g the golden
// ratio, on the unit sphere; its 20 faces are the triples of vertices two apart (its edge
// length), wound outwards.
void icosahedron(std::vector<glm::dvec3>& vertices, std::vector<std::array<std::uint32_t, 3>>& faces) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  vertices.clear();
  for (int k = 0; k < 3; ++k) {
    for (const double a : {-1.0, 1.0}) {
      for (const double b : {-g, g}) {
        glm::dvec3 v(0.0);
        v[(k + 1) % 3] = a;
        v[(k + 2) % 3] = b;
        vertices.push_back(glm::normalize(v));
      }
    }
  }
  const double edge2 = glm::dot(vertices[0] - vertices[2], vertices[0] - vertices[2]);  // (0, -1, -g), (0, 1, -g)
  const auto adjacent = [&](std::uint32_t i, std::uint32_t j) {
    const glm::dvec3 d = vertices[i] - vertices[j];
    return std::abs(glm::dot(d, d) - edge2) < 1e-9;
  };
  faces.clear();
  for (std::uint32_t i = 0; i < 12; ++i) {
    for (std::uint32_t j = i + 1; j < 12; ++j) {
      for (std::uint32_t k = j + 1; k < 12; ++k) {
        if (!adjacent(i, j) || !adjacent(j, k) || !adjacent(i, k)) continue;
        const glm::dvec3 n = glm::cross(vertices[j] - vertices[i], vertices[k] - vertices[i]);
        faces.push_back(glm::dot(n, vertices[i]) > 0.0 ? std::array{i, j, k} : std::array{i, k, j});
      }
    }
  }
}

// The geodesic unit sphere of frequency n. A vertex is named by its icosahedron vertices and
// integer weights (sorted by vertex), and its position is summed in that order, so that a vertex
// on an edge two faces share is one vertex, with the same bits from either face.
TriangleMesh geodesic_unit_sphere(int n) {
  std::vector<glm::dvec3> corners;
  std::vector<std::array<std::uint32_t, 3>> faces;
  icosahedron(corners, faces);
  TriangleMesh mesh;
  std::map<std::array<std::uint32_t, 6>, std::uint32_t> named;
  const auto vertex = [&](const std::array<std::uint32_t, 3>& f, int wb, int wc) {
    std::array<std::pair<std::uint32_t, std::uint32_t>, 3> w{{{f[0], static_cast<std::uint32_t>(n - wb - wc)},
                                                              {f[1], static_cast<std::uint32_t>(wb)},
                                                              {f[2], static_cast<std::uint32_t>(wc)}}};
    std::sort(w.begin(), w.end());
    std::array<std::uint32_t, 6> key{};
    glm::dvec3 p(0.0);
    int used = 0;
    for (const auto& [v, weight] : w) {
      if (weight == 0) continue;
      key[2 * used] = v;
      key[2 * used + 1] = weight;
      ++used;
      p += corners[v] * (static_cast<double>(weight) / n);
    }
    const auto [it, added] = named.emplace(key, static_cast<std::uint32_t>(mesh.vertices_m.size()));
    if (added) mesh.vertices_m.push_back(glm::normalize(p));
    return it->second;
  };
  for (const auto& f : faces) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; i + j < n; ++j) {
        const std::uint32_t a = vertex(f, i, j), b = vertex(f, i + 1, j), c = vertex(f, i, j + 1);
        mesh.triangles.push_back({a, b, c});
        if (i + j + 1 < n) mesh.triangles.push_back({b, vertex(f, i + 1, j + 1), c});
      }
    }
  }
  return mesh;
}

// Capsule vertices at distance 1 from the segment [-h, h] on z: `segments` around, `rings` from
// each pole to its equator.
TriangleMesh unit_capsule(double h, int segments, int rings) {
  TriangleMesh mesh;
  const double pi = std::numbers::pi;
  std::vector<std::pair<double, double>> ring;  // (z, distance from the axis), top to bottom
  for (int i = 1; i <= rings; ++i) ring.emplace_back(h + std::cos(0.5 * pi * i / rings), std::sin(0.5 * pi * i / rings));
  for (int i = 0; i < rings; ++i) ring.emplace_back(-h - std::sin(0.5 * pi * i / rings), std::cos(0.5 * pi * i / rings));
  mesh.vertices_m.push_back({0.0, 0.0, h + 1.0});
  for (const auto& [z, rho] : ring) {
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * pi * s / segments;
      mesh.vertices_m.push_back({rho * std::cos(a), rho * std::sin(a), z});
    }
  }
  const auto bottom = static_cast<std::uint32_t>(mesh.vertices_m.size());
  mesh.vertices_m.push_back({0.0, 0.0, -h - 1.0});
  const auto at = [&](std::size_t r, int s) {
    return static_cast<std::uint32_t>(1 + r * segments + static_cast<std::size_t>(s % segments));
  };
  for (int s = 0; s < segments; ++s) {
    mesh.triangles.push_back({0, at(0, s), at(0, s + 1)});
    for (std::size_t r = 0; r + 1 < ring.size(); ++r) {
      mesh.triangles.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      mesh.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
    mesh.triangles.push_back({bottom, at(ring.size() - 1, s + 1), at(ring.size() - 1, s)});
  }
  return mesh;
}

// The least distance from the core segment [-h, h] on z to any triangle of a mesh whose vertices
// lie at distance 1 from it.
double inner_fraction(const TriangleMesh& mesh, double h) {
  const glm::dvec3 top(0.0, 0.0, h), bottom(0.0, 0.0, -h);
  double least = 1.0;
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 &a = mesh.vertices_m[t[0]], &b = mesh.vertices_m[t[1]], &c = mesh.vertices_m[t[2]];
    least = std::min(least, h > 0.0 ? segment_triangle_distance(top, bottom, a, b, c) : point_triangle_distance(top, a, b, c));
  }
  return least;
}

// Vertices at 1 from the core reach down to f (inner_fraction); pushed out to 2 / (1 + f), both
// stray by (1 - f) / (1 + f), of the radius.
double straddle_error(double f) { return (1.0 - f) / (1.0 + f); }

// Scales a unit mesh about its core so that its vertices lie at radius_m * 2 / (1 + f) from it.
TriangleMesh pushed_out(TriangleMesh mesh, double radius_m, double half_height_m, double unit_h, double f) {
  const double rho = radius_m * 2.0 / (1.0 + f);
  for (glm::dvec3& v : mesh.vertices_m) {
    const double core_z = std::clamp(v.z, -unit_h, unit_h);
    const glm::dvec3 out = v - glm::dvec3(0.0, 0.0, core_z);
    v = out * rho + glm::dvec3(0.0, 0.0, core_z * (unit_h > 0.0 ? half_height_m / unit_h : 0.0));
  }
  return mesh;
}

// The least n in [1, limit] for which error_of(n) <= error (the error falls as n grows, about as
// 1 / n^2: a facet's sag is the square of its size over twice the radius), or limit + 1 if none
// is. The guess from n = 8 bounds the search, so that a hopeless bound builds no large mesh.
template <class ErrorOf>
int least_fine_enough(double error, int limit, ErrorOf error_of) {
  const int probe = 8;
  const double guess = probe * std::sqrt(error_of(probe) / error);
  if (guess > 2.0 * limit) return limit + 1;
  int fine = std::clamp(static_cast<int>(std::ceil(guess)), 1, limit);
  while (error_of(fine) > error) {
    if (fine == limit) return limit + 1;
    fine = std::min(limit, 2 * fine);
  }
  int coarse = 0;  // too coarse (0: nothing is)
  while (fine - coarse > 1) {
    const int mid = (fine + coarse) / 2;
    (error_of(mid) <= error ? fine : coarse) = mid;
  }
  return fine;
}

void check_error(double radius_m, double max_radial_error_m, const char* what) {
  if (!(radius_m > 0.0) || !std::isfinite(radius_m) || !(max_radial_error_m > 0.0) ||
      !std::isfinite(max_radial_error_m)) {
    throw std::invalid_argument(std::string(what) +
                                ": the radius and max_radial_error_m must be positive lengths in metres "
                                "(1e-5 is 0.01 mm)");
  }
}

// A unit geodesic sphere of frequency n and its inner_fraction. Both are a pure function of n,
// and a compile asks for the same few many times (the frequency search builds several, the cost
// check and the contact model each mesh the same sphere, a sweep compiles the scene once a run:
// three quarters of a one-second pinch's run went here), so they are kept for the process, up to
// kKeptFrequency (20 n^2 triangles: some 2 MB at 64). A mutex: scenes compile on several threads.
struct UnitSphere {
  TriangleMesh mesh;
  double inner = 0.0;
};
constexpr int kKeptFrequency = 64;

std::shared_ptr<const UnitSphere> unit_sphere(int n) {
  const auto make = [n] {
    auto u = std::make_shared<UnitSphere>();
    u->mesh = geodesic_unit_sphere(n);
    u->inner = inner_fraction(u->mesh, 0.0);
    return std::shared_ptr<const UnitSphere>(std::move(u));
  };
  if (n > kKeptFrequency) return make();
  static std::mutex mutex;
  static std::map<int, std::shared_ptr<const UnitSphere>> kept;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = kept.find(n);
    if (it != kept.end()) return it->second;
  }
  std::shared_ptr<const UnitSphere> made = make();  // outside the lock: another n may be made meanwhile
  const std::lock_guard<std::mutex> lock(mutex);
  return kept.emplace(n, std::move(made)).first->second;
}

}  // namespace

TriangleMesh sphere_surface_mesh(double radius_m, double max_radial_error_m) {
  check_error(radius_m, max_radial_error_m, "sphere_surface_mesh");
  const double relative = max_radial_error_m / radius_m;
  constexpr int kMaxFrequency = 512;  // 20 n^2: 5.2 million triangles
  const int n = least_fine_enough(relative, kMaxFrequency, [](int f) { return straddle_error(unit_sphere(f)->inner); });
  if (n > kMaxFrequency) {
    throw std::invalid_argument("sphere_surface_mesh: a radial error of " + std::to_string(max_radial_error_m) +
                                " m on a radius of " + std::to_string(radius_m) +
                                " m needs more than 5 million triangles; allow a larger error");
  }
  const std::shared_ptr<const UnitSphere> unit = unit_sphere(n);
  return pushed_out(unit->mesh, radius_m, 0.0, 0.0, unit->inner);
}

TriangleMesh capsule_surface_mesh(double radius_m, double half_height_m, double max_radial_error_m) {
  check_error(radius_m, max_radial_error_m, "capsule_surface_mesh");
  if (!(half_height_m >= 0.0) || !std::isfinite(half_height_m)) {
    throw std::invalid_argument("capsule_surface_mesh: half_height_m must be a length >= 0 in metres");
  }
  const double relative = max_radial_error_m / radius_m, unit_h = half_height_m / radius_m;
  // as many rings from pole to equator as a quarter of the segments: steps of about one angle
  const auto mesh_of = [unit_h](int quarter) { return unit_capsule(unit_h, 4 * quarter, quarter); };
  constexpr int kMaxQuarter = 512;  // 4 q segments, 2 q rings of two triangles: 4.2 million
  const int quarter = least_fine_enough(relative, kMaxQuarter,
                                        [&](int q) { return straddle_error(inner_fraction(mesh_of(q), unit_h)); });
  if (quarter > kMaxQuarter) {
    throw std::invalid_argument("capsule_surface_mesh: a radial error of " + std::to_string(max_radial_error_m) +
                                " m on a radius of " + std::to_string(radius_m) +
                                " m needs more than 4 million triangles; allow a larger error");
  }
  TriangleMesh unit = mesh_of(quarter);
  const double f = inner_fraction(unit, unit_h);
  return pushed_out(std::move(unit), radius_m, half_height_m, unit_h, f);
}

double radial_error_m(const TriangleMesh& mesh, double radius_m, double half_height_m) {
  const glm::dvec3 top(0.0, 0.0, half_height_m), bottom(0.0, 0.0, -half_height_m);
  double worst = 0.0;
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 &a = mesh.vertices_m[t[0]], &b = mesh.vertices_m[t[1]], &c = mesh.vertices_m[t[2]];
    // the distance to a segment is convex: a triangle's farthest point is a corner
    for (const glm::dvec3& v : {a, b, c}) {
      const double z = std::clamp(v.z, -half_height_m, half_height_m);
      worst = std::max(worst, glm::length(v - glm::dvec3(0.0, 0.0, z)) - radius_m);
    }
    const double nearest = half_height_m > 0.0 ? segment_triangle_distance(top, bottom, a, b, c)
                                               : point_triangle_distance(top, a, b, c);
    worst = std::max(worst, radius_m - nearest);
  }
  return worst;
}

}  // namespace graspsim::contact
