#pragma once
// Contacts of a convex shape the world does not hold (a hand segment) with the world's bodies,
// found by the step's own narrowphase, so that the shape touches spheres, capsules, boxes, hulls,
// compounds (part by part) and the ground exactly as the bodies touch each other. The world is
// not changed: the caller decides what the contacts do (scenes/hand: the soft-synergy hand).
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "sim/contact_manifold.hpp"
#include "sim/model.hpp"
#include "sim/state.hpp"

namespace graspsim::sim {

/// A convex shape outside the model, in its own frame: a sphere, a capsule along z
/// (half_height_m either side of the origin) or a polytope (the caller keeps it alive).
struct QueryShape {
  ShapeKind kind = ShapeKind::capsule;
  const ConvexPolytope* polytope = nullptr;  ///< convex_hull
  double radius_m = 0.0;                     ///< sphere, capsule
  double half_height_m = 0.0;                ///< capsule
  /// A ball holding the shape, in its frame (bound_query_shape sets it; a radius of 0: the ball
  /// about the origin is found at each query, by a pass over a polytope's vertices).
  glm::dvec3 bound_centre_m{0.0};
  double bound_radius_m = 0.0;
};

/// Sets the shape's bounding ball once (its centre the middle of its extent), so that a query
/// tests bodies against it and not against a larger ball about the frame's origin.
void bound_query_shape(QueryShape& shape);

/// One point where a query shape touches a body.
struct QueryContact {
  BodyId body = 0;
  glm::dvec3 position_m{0.0};  ///< world, midway between the surfaces
  glm::dvec3 normal{0.0, 0.0, 1.0};  ///< unit, from the body to the query shape
  double separation_m = 0.0;   ///< signed gap along the normal (negative: penetration)
};

/// The narrowphase's working memory for queries of the given shapes on one model, sized once so
/// that a query allocates nothing. It also keeps, for each of the query polytopes and each
/// body, a face whose plane held the two apart at the last query (speed only: a query finds
/// exactly what it would without it).
class QueryScratch {
 public:
  QueryScratch(const Model& model, std::span<const ConvexPolytope* const> query_polytopes);

  /// Shape-body pairs (a compound's parts each) the narrowphase has tested over this scratch's
  /// queries: what the bounding tests before it leave (a cost counter, never reset).
  std::uint64_t pair_tests() const { return pair_tests_; }

 private:
  friend std::size_t query_contacts(const Model&, const State&, const QueryShape&, const Pose&, double, QueryScratch&,
                                    std::span<QueryContact>);
  std::vector<glm::dvec3> vertices_, face_normals_, edge_arcs_, clip_in_, clip_out_;
  std::vector<double> face_sides_;
  std::vector<std::uint32_t> clip_in_ids_, clip_out_ids_;
  std::vector<ContactPoint> candidates_;
  // one pair's manifold, made once (zeroing its points on every query was a tenth of its time)
  ContactManifold manifold_;
  std::uint64_t pair_tests_ = 0;
  // Each body's world box (a half-space: its plane), kept with the pose it was made at: the
  // shapes of one tick query the same poses (it was made afresh for each of them).
  struct BodyBound {
    Pose pose;
    bool known = false;
    glm::dvec3 centre_m{0.0}, half_m{0.0};  ///< a half-space: its normal in centre_m, dot(n, position) in half_m.x
  };
  std::vector<BodyBound> body_bounds_;
  // The last separating face of each query polytope and body (query.cpp, "separating faces"):
  // the polytopes sorted by address with their rows, then a row of body_count entries each.
  std::vector<std::pair<const ConvexPolytope*, std::uint32_t>> polytope_rows_;
  std::vector<std::int32_t> separating_;
  std::size_t body_count_ = 0;
};

/// The contacts (up to 4 per body or compound part) of `shape` at `pose` with every body whose
/// box (a half-space: whose plane) its bounding ball reaches within margin_m, written into `out`
/// in body order; returns how many were found (more than out.size() means some were left out).
/// Allocates nothing.
std::size_t query_contacts(const Model& model, const State& state, const QueryShape& shape, const Pose& pose,
                           double margin_m, QueryScratch& scratch, std::span<QueryContact> out);

}  // namespace graspsim::sim
