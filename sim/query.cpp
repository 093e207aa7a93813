// Contacts of a shape outside the world with its bodies (query.hpp).
#include "sim/query.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "sim/narrowphase.hpp"

namespace graspsim::sim {
namespace {

// The radius about the shape's origin that holds the whole shape.
double reach_of(const QueryShape& s) {
  if (s.kind == ShapeKind::sphere) return s.radius_m;
  if (s.kind == ShapeKind::capsule) return s.half_height_m + s.radius_m;
  double r = 0.0;
  for (const glm::dvec3& v : s.polytope->vertices_m) r = std::max(r, glm::length(v));
  return r;
}

// Whether a ball reaches the body's world box (its local box turned by the pose) within margin.
bool ball_reaches(const Body& body, const Pose& pose, const glm::dvec3& centre, double radius) {
  if (body.kind == ShapeKind::half_space) return true;
  const glm::dmat3 r = glm::mat3_cast(pose.orientation);
  const glm::dvec3 c = pose.position_m + r * body.local_bounds_center_m;
  glm::dvec3 half(0.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) half[i] += std::abs(r[j][i]) * body.local_bounds_half_m[j];
  const glm::dvec3 d = glm::max(glm::abs(centre - c) - half, glm::dvec3(0.0));
  return glm::dot(d, d) <= radius * radius;
}

}  // namespace

void bound_query_shape(QueryShape& shape) {
  shape.bound_centre_m = glm::dvec3(0.0);
  if (shape.kind != ShapeKind::convex_hull || shape.polytope == nullptr || shape.polytope->vertices_m.empty()) {
    shape.bound_radius_m = reach_of(shape);
    return;
  }
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::dvec3& v : shape.polytope->vertices_m) {
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  shape.bound_centre_m = 0.5 * (lo + hi);
  double r = 0.0;
  for (const glm::dvec3& v : shape.polytope->vertices_m) r = std::max(r, glm::length(v - shape.bound_centre_m));
  shape.bound_radius_m = r;
}

QueryScratch::QueryScratch(const Model& model, std::span<const ConvexPolytope* const> query_polytopes) {
  std::size_t vertices = std::max<std::size_t>(model.max_polytope_vertices, 8);
  std::size_t faces = std::max<std::size_t>(model.max_polytope_faces, 6);
  std::size_t edges = std::max<std::size_t>(model.max_polytope_edges, 12);
  std::size_t face_vertices = model.max_face_vertices;
  for (const ConvexPolytope* p : query_polytopes) {
    vertices = std::max(vertices, p->vertices_m.size());
    faces = std::max(faces, p->faces.size());
    edges = std::max(edges, p->edges.size());
    for (const ConvexPolytope::Face& f : p->faces) face_vertices = std::max<std::size_t>(face_vertices, f.count);
  }
  // the sizes the step's own scratch takes (state.cpp), over the model's and the query's shapes
  const std::size_t clip = 2 * face_vertices + 8;
  vertices_.resize(vertices);
  face_normals_.resize(faces);
  edge_arcs_.resize(3 * edges);
  clip_in_.resize(clip);
  clip_out_.resize(clip);
  clip_in_ids_.resize(clip);
  clip_out_ids_.resize(clip);
  candidates_.resize(std::max(clip, vertices));
}

std::size_t query_contacts(const Model& model, const State& state, const QueryShape& shape, const Pose& pose,
                           double margin_m, QueryScratch& w, std::span<QueryContact> out) {
  const NarrowphaseBuffers buffers{w.vertices_, w.face_normals_, w.edge_arcs_, w.clip_in_, w.clip_out_,
                                   w.clip_in_ids_, w.clip_out_ids_, w.candidates_};
  const ConvexShape query{shape.kind, shape.polytope, shape.radius_m, shape.half_height_m};
  const bool bounded = shape.bound_radius_m > 0.0;
  const double reach = (bounded ? shape.bound_radius_m : reach_of(shape)) + margin_m;
  const glm::dvec3 centre = bounded ? pose.position_m + pose.orientation * shape.bound_centre_m : pose.position_m;
  std::size_t found = 0;
  ContactManifold m;
  for (BodyId b = 0; b < model.body_count(); ++b) {
    const Body& body = model.bodies[b];
    const Pose pb = state.pose(b);
    if (!ball_reaches(body, pb, centre, reach)) continue;
    const bool compound = body.kind == ShapeKind::compound;
    const std::size_t parts = compound ? body.parts.size() : 1;
    for (std::size_t k = 0; k < parts; ++k) {
      // the body first: the manifold's normal then points from it to the query shape
      collide_shapes(compound ? part_of(body, k) : shape_of(body), pb, query, pose, margin_m, buffers, nullptr, m);
      for (std::uint32_t i = 0; i < m.point_count; ++i, ++found) {
        if (found < out.size()) out[found] = {b, m.points[i].position_m, m.normal, m.points[i].separation_m};
      }
    }
  }
  return found;
}

}  // namespace graspsim::sim
