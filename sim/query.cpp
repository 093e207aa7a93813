// Contacts of a shape outside the world with its bodies (query.hpp).
#include "sim/query.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>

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

// The rounding the ball's and the kept faces' tests allow for: the narrowphase transforms the
// shapes' points on its own path, a few 1e-16 m apart from theirs at the scenes' metre sizes.
constexpr double kBallSlackM = 1e-9;

// A body's world box: its local box turned by the pose (a half-space: its plane's normal and
// offset), made as the ball test below has always made it, so that a kept one gives the same bits.
void bound_body(const Body& body, const Pose& pose, glm::dvec3& centre_m, glm::dvec3& half_m) {
  if (body.kind == ShapeKind::half_space) {
    centre_m = pose.orientation * glm::dvec3(0.0, 0.0, 1.0);
    half_m = glm::dvec3(glm::dot(centre_m, pose.position_m), 0.0, 0.0);
    return;
  }
  const glm::dmat3 r = glm::mat3_cast(pose.orientation);
  centre_m = pose.position_m + r * body.local_bounds_center_m;
  half_m = glm::dvec3(0.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) half_m[i] += std::abs(r[j][i]) * body.local_bounds_half_m[j];
}

bool same_bits(const Pose& a, const Pose& b) {
  return std::memcmp(&a.position_m, &b.position_m, sizeof a.position_m) == 0 &&
         std::memcmp(&a.orientation, &b.orientation, sizeof a.orientation) == 0;
}

// Whether a ball reaches the body's world box (bound_body) within margin; a half-space: whether
// it dips within reach of the plane. The ball holds every point of the shape, so where it does
// not reach, collide_shapes finds no point within the margin either (collide_half_space: no
// vertex or core end within it) and the results are those without the test; it spares the
// pair test of every hand part high over the table.
bool ball_reaches(ShapeKind kind, const glm::dvec3& box_centre, const glm::dvec3& box_half, const glm::dvec3& centre, double radius) {
  if (kind == ShapeKind::half_space) return glm::dot(box_centre, centre) - box_half.x <= radius + kBallSlackM;
  const glm::dvec3 d = glm::max(glm::abs(centre - box_centre) - box_half, glm::dvec3(0.0));
  return glm::dot(d, d) <= radius * radius;
}

// ---- separating faces. A pair whose ball test passes is mostly apart still (a hand part beside
// the object it holds). The face whose plane held it apart last time, when it still holds it
// more than the margin (and the rounding) away, is a separating axis of the narrowphase's own
// (collide_polytopes tests every face and returns nothing at the first that holds the pair
// apart; collide_polytope_round the same over the polytope's faces), so the pair is skipped with
// nothing lost: the kept face only decides how soon an empty answer is known (a separating
// axis kept from frame to frame, as in Chung and Wang 1996, "Quick collision detection of
// polytopes in virtual environments").

constexpr std::int32_t kUnknown = -1;  // no face kept: look for one after an empty answer
constexpr std::int32_t kNoFace = -2;   // looked, none holds them apart: wait for a contact

bool by_address(const std::pair<const ConvexPolytope*, std::uint32_t>& a, const std::pair<const ConvexPolytope*, std::uint32_t>& b) {
  return std::less<const ConvexPolytope*>()(a.first, b.first);
}

bool is_polytope(ShapeKind k) { return k == ShapeKind::box || k == ShapeKind::convex_hull; }

// min over the shape's points x of dot(n, x) (n a world unit vector)
double support_below(const ConvexShape& s, const Pose& pose, const glm::dvec3& n) {
  const double at = glm::dot(n, pose.position_m);
  if (s.kind == ShapeKind::sphere) return at - s.radius_m;
  if (s.kind == ShapeKind::capsule)
    return at - std::abs(glm::dot(n, pose.orientation * glm::dvec3(0.0, 0.0, s.half_height_m))) - s.radius_m;
  const glm::dvec3 local = glm::conjugate(pose.orientation) * n;
  double lo = INFINITY;
  for (const glm::dvec3& v : s.polytope->vertices_m) lo = std::min(lo, glm::dot(local, v));
  return at + lo;
}

// How far face f of polytope `p` (at pose_p) holds `other` (at pose_o) off its plane.
double face_separation(const ConvexShape& p, const Pose& pose_p, std::uint32_t f, const ConvexShape& other, const Pose& pose_o) {
  const ConvexPolytope::Face& face = p.polytope->faces[f];
  const glm::dvec3 n = pose_p.orientation * face.normal;
  return support_below(other, pose_o, n) - (face.offset_m + glm::dot(n, pose_p.position_m));
}

// A kept face: 2 f for the body's face f, 2 f + 1 for the query shape's. Any face of the two
// that holds them apart will do, so a row that outlived its polytope (a scratch's list names
// them by address) costs a pair test at most; a face that is not there holds nothing apart.
double kept_separation(std::int32_t kept, const ConvexShape& body, const Pose& pb, const ConvexShape& query, const Pose& pq) {
  const auto f = static_cast<std::uint32_t>(kept >> 1);
  const bool of_query = (kept & 1) != 0;
  const ConvexShape& p = of_query ? query : body;
  if (!is_polytope(p.kind) || f >= p.polytope->faces.size()) return -INFINITY;
  return of_query ? face_separation(query, pq, f, body, pb) : face_separation(body, pb, f, query, pq);
}

// The face of either shape that holds them farthest apart, if it does by more than `beyond`.
std::int32_t find_separating_face(const ConvexShape& body, const Pose& pb, const ConvexShape& query, const Pose& pq, double beyond) {
  std::int32_t best = kNoFace;
  double most = beyond;
  auto consider = [&](const ConvexShape& p, const Pose& pp, const ConvexShape& o, const Pose& po, std::int32_t side) {
    for (std::uint32_t f = 0; f < p.polytope->faces.size(); ++f) {
      const double s = face_separation(p, pp, f, o, po);
      if (s > most) most = s, best = static_cast<std::int32_t>(2 * f) + side;
    }
  };
  if (is_polytope(body.kind)) consider(body, pb, query, pq, 0);
  consider(query, pq, body, pb, 1);
  return best;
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
  edge_arcs_.resize(edges);
  face_sides_.resize(faces);
  clip_in_.resize(clip);
  clip_out_.resize(clip);
  clip_in_ids_.resize(clip);
  clip_out_ids_.resize(clip);
  candidates_.resize(std::max(clip, vertices));
  body_count_ = model.body_count();
  for (const ConvexPolytope* p : query_polytopes)
    polytope_rows_.emplace_back(p, static_cast<std::uint32_t>(polytope_rows_.size()));
  std::sort(polytope_rows_.begin(), polytope_rows_.end(), by_address);
  separating_.assign(polytope_rows_.size() * body_count_, kUnknown);
  body_bounds_.resize(body_count_);
}

std::size_t query_contacts(const Model& model, const State& state, const QueryShape& shape, const Pose& pose,
                           double margin_m, QueryScratch& w, std::span<QueryContact> out) {
  const NarrowphaseBuffers buffers{w.vertices_, w.face_normals_, w.edge_arcs_, w.clip_in_, w.clip_out_,
                                   w.clip_in_ids_, w.clip_out_ids_, w.candidates_, w.face_sides_};
  const ConvexShape query{shape.kind, shape.polytope, shape.radius_m, shape.half_height_m};
  const bool bounded = shape.bound_radius_m > 0.0;
  const double reach = (bounded ? shape.bound_radius_m : reach_of(shape)) + margin_m;
  const glm::dvec3 centre = bounded ? pose.position_m + pose.orientation * shape.bound_centre_m : pose.position_m;
  // this polytope's row of kept separating faces (none for a sphere, a capsule or a polytope
  // the scratch was not made for)
  std::int32_t* kept = nullptr;
  if (shape.kind == ShapeKind::convex_hull && w.body_count_ == model.body_count()) {
    const auto row = std::lower_bound(w.polytope_rows_.begin(), w.polytope_rows_.end(),
                                      std::pair<const ConvexPolytope*, std::uint32_t>(shape.polytope, 0), by_address);
    if (row != w.polytope_rows_.end() && row->first == shape.polytope) kept = &w.separating_[row->second * w.body_count_];
  }
  // a face must hold the pair apart by this much for the narrowphase's own test of it (on its
  // own rounding) to hold it apart by more than the margin too
  const double apart = margin_m + kBallSlackM;
  std::size_t found = 0;
  ContactManifold& m = w.manifold_;  // collide_shapes sets its count, normal and points afresh
  for (BodyId b = 0; b < model.body_count(); ++b) {
    const Body& body = model.bodies[b];
    const Pose pb = state.pose(b);
    QueryScratch::BodyBound spare;  // for a scratch made for another model
    QueryScratch::BodyBound& box = w.body_count_ == model.body_count() ? w.body_bounds_[b] : spare;
    if (!box.known || !same_bits(box.pose, pb)) {
      bound_body(body, pb, box.centre_m, box.half_m);
      box.pose = pb;
      box.known = true;
    }
    if (!ball_reaches(body.kind, box.centre_m, box.half_m, centre, reach)) continue;
    const bool compound = body.kind == ShapeKind::compound;
    const bool keeps = kept != nullptr && !compound && body.kind != ShapeKind::half_space;
    if (keeps && kept[b] >= 0) {
      if (kept_separation(kept[b], shape_of(body), pb, query, pose) > apart) continue;
      kept[b] = kUnknown;
    }
    const std::size_t parts = compound ? body.parts.size() : 1;
    for (std::size_t k = 0; k < parts; ++k) {
      // the body first: the manifold's normal then points from it to the query shape
      collide_shapes(compound ? part_of(body, k) : shape_of(body), pb, query, pose, margin_m, buffers, nullptr, m);
      ++w.pair_tests_;
      if (keeps) {
        if (m.point_count > 0) kept[b] = kUnknown;
        else if (kept[b] == kUnknown) kept[b] = find_separating_face(shape_of(body), pb, query, pose, apart);
      }
      for (std::uint32_t i = 0; i < m.point_count; ++i, ++found) {
        if (found < out.size()) out[found] = {b, m.points[i].position_m, m.normal, m.points[i].separation_m};
      }
    }
  }
  return found;
}

}  // namespace graspsim::sim
