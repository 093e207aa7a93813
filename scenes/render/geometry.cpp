// Triangle lists for the renderer: normals by crease angle, object surfaces, marker shapes.
#include "scenes/render/geometry.hpp"

#include <cmath>
#include <map>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "contact/primitive_meshes.hpp"

namespace graspsim::render {
namespace {

// finer than the contact meshes: a drawn silhouette shows facets long before a finger feels them
constexpr double kRoundError_m = 2e-5;

struct Key {
  double x, y, z;
  bool operator<(const Key& o) const { return x != o.x ? x < o.x : y != o.y ? y < o.y : z < o.z; }
};

}  // namespace

DrawMesh shade_mesh(const std::vector<glm::dvec3>& vertices, const std::vector<std::array<std::uint32_t, 3>>& triangles,
                    double crease_deg) {
  const double cos_crease = std::cos(crease_deg * std::numbers::pi / 180.0);
  // faces around each position (vertices at one place count as one, as a welded mesh would)
  std::map<Key, std::vector<std::size_t>> around;
  std::vector<glm::dvec3> face_normal(triangles.size()), face_area(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const auto& tri = triangles[t];
    const glm::dvec3 c = glm::cross(vertices[tri[1]] - vertices[tri[0]], vertices[tri[2]] - vertices[tri[0]]);
    face_area[t] = c;  // twice the area along the normal: area-weighted sums
    const double l = glm::length(c);
    face_normal[t] = l > 0.0 ? c / l : glm::dvec3(0.0);
    for (const std::uint32_t v : tri) around[Key{vertices[v].x, vertices[v].y, vertices[v].z}].push_back(t);
  }
  DrawMesh out;
  out.positions.reserve(triangles.size() * 3);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (face_normal[t] == glm::dvec3(0.0)) continue;  // degenerate: nothing to see
    for (const std::uint32_t v : triangles[t]) {
      glm::dvec3 n(0.0);
      for (const std::size_t o : around[Key{vertices[v].x, vertices[v].y, vertices[v].z}]) {
        if (glm::dot(face_normal[o], face_normal[t]) >= cos_crease) n += face_area[o];
      }
      out.positions.emplace_back(vertices[v]);
      out.normals.emplace_back(glm::normalize(n));
      out.indices.push_back(static_cast<std::uint32_t>(out.indices.size()));
    }
  }
  // weld identical corners back together so the vertex count stays near the mesh's
  std::map<std::array<float, 6>, std::uint32_t> seen;
  DrawMesh welded;
  for (const std::uint32_t i : out.indices) {
    const std::array<float, 6> k = {out.positions[i].x, out.positions[i].y, out.positions[i].z,
                                    out.normals[i].x,   out.normals[i].y,   out.normals[i].z};
    const auto [it, fresh] = seen.emplace(k, static_cast<std::uint32_t>(welded.positions.size()));
    if (fresh) {
      welded.positions.push_back(out.positions[i]);
      welded.normals.push_back(out.normals[i]);
    }
    welded.indices.push_back(it->second);
  }
  return welded;
}

DrawMesh object_mesh(const scenes::SceneObject& object, const sim::Body& body) {
  if (const auto* s = std::get_if<scenes::SphereShape>(&object.shape)) {
    const contact::TriangleMesh m = contact::sphere_surface_mesh(s->radius_m, kRoundError_m * s->radius_m / 0.01);
    return shade_mesh(m.vertices_m, m.triangles, 60.0);
  }
  if (const auto* c = std::get_if<scenes::CapsuleShape>(&object.shape)) {
    const contact::TriangleMesh m = contact::capsule_surface_mesh(c->radius_m, c->half_height_m, kRoundError_m * c->radius_m / 0.01);
    return shade_mesh(m.vertices_m, m.triangles, 60.0);
  }
  if (const auto* p = std::get_if<scenes::PlaneShape>(&object.shape)) {
    const double h = p->half_size_m;
    return shade_mesh({{-h, -h, 0.0}, {h, -h, 0.0}, {h, h, 0.0}, {-h, h, 0.0}}, {{{0, 1, 2}}, {{0, 2, 3}}}, 1.0);
  }
  // sim's triangles are in the body (principal) frame: x_body = shape_in_body * x_shape
  const glm::dquat to_shape = glm::conjugate(body.shape_in_body.orientation);
  std::vector<glm::dvec3> v;
  v.reserve(body.mesh.vertices_m.size());
  for (const glm::dvec3& x : body.mesh.vertices_m) v.push_back(to_shape * (x - body.shape_in_body.position_m));
  return shade_mesh(v, body.mesh.triangles, 30.0);
}

std::vector<glm::dvec3> shadowed_patch(const glm::dvec3& origin, const glm::dquat& orientation, double h,
                                       const glm::dmat4& light_matrix, const glm::dvec2& lo, const glm::dvec2& hi) {
  // the light's uv is affine in the plane's coordinates (a, b): uv = u0 + a du + b dv
  const glm::dvec3 ex = orientation * glm::dvec3(1.0, 0.0, 0.0), ey = orientation * glm::dvec3(0.0, 1.0, 0.0);
  const auto uv = [&](const glm::dvec2& ab) {
    const glm::dvec4 c = light_matrix * glm::dvec4(origin + ab.x * ex + ab.y * ey, 1.0);
    return 0.5 * glm::dvec2(c) + 0.5;
  };
  // Sutherland and Hodgman (1974): the square clipped by each side of the box in turn
  std::vector<glm::dvec2> poly = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  const auto clip = [&](int axis, double bound, double sign) {
    std::vector<glm::dvec2> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
      const double da = sign * (uv(a)[axis] - bound), db = sign * (uv(b)[axis] - bound);
      if (da >= 0.0) out.push_back(a);
      if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    poly = std::move(out);
  };
  clip(0, lo.x, 1.0);
  clip(0, hi.x, -1.0);
  clip(1, lo.y, 1.0);
  clip(1, hi.y, -1.0);
  std::vector<glm::dvec3> world;
  if (poly.size() < 3) return world;
  for (const glm::dvec2& ab : poly) world.push_back(origin + ab.x * ex + ab.y * ey);
  return world;
}

DrawMesh unit_sphere() {
  const contact::TriangleMesh m = contact::sphere_mesh(1.0, 12, 24);
  return shade_mesh(m.vertices_m, m.triangles, 60.0);
}

namespace {

// a closed surface of revolution about z through the rings (radius, z), ends capped
DrawMesh revolve(const std::vector<std::pair<double, double>>& rings, int segments) {
  std::vector<glm::dvec3> v;
  std::vector<std::array<std::uint32_t, 3>> t;
  for (const auto& [r, z] : rings) {
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * std::numbers::pi * s / segments;
      v.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  }
  const auto at = [&](std::size_t ring, int s) { return static_cast<std::uint32_t>(ring * static_cast<std::size_t>(segments) + static_cast<std::size_t>(s % segments)); };
  for (std::size_t ring = 0; ring + 1 < rings.size(); ++ring) {
    for (int s = 0; s < segments; ++s) {
      t.push_back({at(ring, s), at(ring, s + 1), at(ring + 1, s + 1)});
      t.push_back({at(ring, s), at(ring + 1, s + 1), at(ring + 1, s)});
    }
  }
  const auto bottom = static_cast<std::uint32_t>(v.size());
  v.emplace_back(0.0, 0.0, rings.front().second);
  const auto top = static_cast<std::uint32_t>(v.size());
  v.emplace_back(0.0, 0.0, rings.back().second);
  for (int s = 0; s < segments; ++s) {
    t.push_back({bottom, at(0, s + 1), at(0, s)});
    if (rings.back().first > 0.0) t.push_back({top, at(rings.size() - 1, s), at(rings.size() - 1, s + 1)});
  }
  return shade_mesh(v, t, 50.0);
}

}  // namespace

DrawMesh unit_cylinder() { return revolve({{1.0, 0.0}, {1.0, 1.0}}, 16); }
DrawMesh unit_cone() { return revolve({{1.0, 0.0}, {0.0, 1.0}}, 16); }

}  // namespace graspsim::render
