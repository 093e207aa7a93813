#include "contact/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

namespace graspsim::contact {

void validate_mesh(const TriangleMesh& mesh, std::string_view where) {
  const std::string place(where);
  if (mesh.vertices_m.empty() || mesh.triangles.empty()) {
    throw std::invalid_argument(place + ": the mesh has no triangles; give every body a surface mesh");
  }
  if (mesh.triangles.size() >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument(place + ": too many triangles for 32-bit primitive ids; split the mesh");
  }
  for (std::size_t i = 0; i < mesh.vertices_m.size(); ++i) {
    const glm::dvec3& v = mesh.vertices_m[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
      throw std::invalid_argument(place + ": vertex " + std::to_string(i) + " is not finite; fix the mesh");
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (std::uint32_t index : tri) {
      if (index >= mesh.vertices_m.size()) {
        throw std::invalid_argument(place + ": triangle " + std::to_string(t) + " indexes vertex " +
                                    std::to_string(index) + " of " + std::to_string(mesh.vertices_m.size()));
      }
    }
    const glm::dvec3 a = mesh.vertices_m[tri[0]];
    const glm::dvec3 n = glm::cross(mesh.vertices_m[tri[1]] - a, mesh.vertices_m[tri[2]] - a);
    if (!(glm::dot(n, n) > 0.0)) {
      throw std::invalid_argument(place + ": triangle " + std::to_string(t) +
                                  " has zero area; remove degenerate triangles");
    }
  }
}

namespace {

// Each vertex's stand-in: the first, in sorted order, of the vertices at its position.
std::vector<std::uint32_t> merged_vertices(const TriangleMesh& mesh) {
  const auto n = static_cast<std::uint32_t>(mesh.vertices_m.size());
  std::vector<std::uint32_t> order(n), same(n);
  for (std::uint32_t i = 0; i < n; ++i) order[i] = i;
  const auto less = [&](std::uint32_t x, std::uint32_t y) {
    const glm::dvec3 &a = mesh.vertices_m[x], &b = mesh.vertices_m[y];
    return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z != b.z ? a.z < b.z : x < y;
  };
  std::sort(order.begin(), order.end(), less);
  for (std::uint32_t i = 0; i < n; ++i) {
    const bool repeat = i > 0 && mesh.vertices_m[order[i]] == mesh.vertices_m[order[i - 1]];
    same[order[i]] = repeat ? same[order[i - 1]] : order[i];
  }
  return same;
}

std::uint64_t edge_key(const std::vector<std::uint32_t>& same, std::uint32_t from, std::uint32_t to) {
  return std::uint64_t{same[from]} << 32 | same[to];
}

}  // namespace

// Every directed edge must meet its reverse exactly once and itself only once. Kept out of the
// query code: its std::sort changes how GCC inlines the hot walks there.
bool closed_surface(const TriangleMesh& mesh) {
  const std::vector<std::uint32_t> same = merged_vertices(mesh);
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) edges.push_back(edge_key(same, t[k], t[(k + 1) % 3]));
  }
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;
  for (const std::uint64_t e : edges) {
    const std::uint64_t reverse = (e << 32) | (e >> 32);
    if (!std::binary_search(edges.begin(), edges.end(), reverse)) return false;
  }
  return true;
}

// A closed, connected surface whose every edge is convex or flat bounds a convex body: across
// each edge, the far corner of one triangle lies behind (or, within 1e-9 of the mesh's size, on)
// the other's plane.
bool convex_surface(const TriangleMesh& mesh) {
  if (!closed_surface(mesh)) return false;
  const std::vector<std::uint32_t> same = merged_vertices(mesh);
  const auto count = static_cast<std::uint32_t>(mesh.triangles.size());
  std::vector<std::pair<std::uint64_t, std::uint32_t>> edges;  // directed edge, its triangle
  edges.reserve(3 * mesh.triangles.size());
  for (std::uint32_t t = 0; t < count; ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) edges.emplace_back(edge_key(same, tri[k], tri[(k + 1) % 3]), t);
  }
  std::sort(edges.begin(), edges.end());
  double scale = 0.0;
  for (const glm::dvec3& v : mesh.vertices_m) scale = std::max({scale, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  std::vector<std::uint32_t> root(count);  // union-find over triangles that share an edge
  for (std::uint32_t t = 0; t < count; ++t) root[t] = t;
  const auto find = [&root](std::uint32_t t) {
    while (root[t] != t) t = root[t] = root[root[t]];
    return t;
  };
  for (std::uint32_t t = 0; t < count; ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t reverse = edge_key(same, tri[(k + 1) % 3], tri[k]);
      const auto other = std::lower_bound(edges.begin(), edges.end(), std::make_pair(reverse, std::uint32_t{0}));
      const auto& o = mesh.triangles[other->second];  // closed: the reverse edge is there, once
      const glm::dvec3 a = mesh.vertices_m[o[0]];
      const glm::dvec3 n = glm::normalize(glm::cross(mesh.vertices_m[o[1]] - a, mesh.vertices_m[o[2]] - a));
      if (glm::dot(n, mesh.vertices_m[tri[(k + 2) % 3]] - a) > 1e-9 * scale) return false;
      root[find(t)] = find(other->second);
    }
  }
  for (std::uint32_t t = 1; t < count; ++t) {
    if (find(t) != find(0)) return false;
  }
  return true;
}

}  // namespace graspsim::contact
