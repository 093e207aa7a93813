// The point queries: the closest surface point and the inside test, each decided in double from
// the mesh or the round surface, ties to the lowest (body, triangle) (proximity.hpp).
#include <algorithm>
#include <cmath>

#include "contact/proximity_detail.hpp"
#include "contact/triangle_queries.hpp"

namespace graspsim::contact {
namespace {

struct ClosestContext {
  const ProximityModel* model;
  std::uint32_t body;
  glm::dvec3 p_body;
  double margin_m;
  Candidate best;
  glm::dvec3 best_point_body;
  bool found;
};

bool closest_callback(RTCPointQueryFunctionArguments* args) {
  auto& ctx = *static_cast<ClosestContext*>(args->userPtr);
  glm::dvec3 a, b, c;
  ctx.model->triangle_in_body(ctx.body, args->primID, a, b, c);
  const glm::dvec3 q = closest_point_on_triangle(ctx.p_body, a, b, c).point;
  const double d = glm::length(ctx.p_body - q);
  const Candidate cand{ctx.body, args->primID, d};
  // lexicographic (distance, body, triangle): independent of the traversal order
  if (d > ctx.best.distance_m) return false;
  if (ctx.found && d == ctx.best.distance_m && !candidate_less(cand, ctx.best)) return false;
  ctx.found = true;
  ctx.best = cand;
  ctx.best_point_body = q;
  const float shrunk = static_cast<float>(d + ctx.margin_m);
  if (shrunk < args->query->radius) {
    args->query->radius = shrunk;
    return true;
  }
  return false;
}

// A round body's one element, by the callback's rule.
void closest_on_round_body(ClosestContext& ctx, const RoundSurface& round, const glm::dvec3& p_body) {
  glm::dvec3 q, n;
  if (!closest_on_round(round, p_body, q, n)) return;  // on the core: no one nearest point
  const double d = glm::length(p_body - q);
  const Candidate cand{ctx.body, 0, d};
  if (d > ctx.best.distance_m) return;
  if (ctx.found && d == ctx.best.distance_m && !candidate_less(cand, ctx.best)) return;
  ctx.found = true;
  ctx.best = cand;
  ctx.best_point_body = q;
}

}  // namespace

std::uint32_t ProximityScene::inside_body(const glm::dvec3& p, double clearance_m) {
  const auto& mi = model_->bvhs();
  // near a surface the float rays cannot tell the sides apart: a point that near is not clear
  // (each body by its own float margin, which grows with its size)
  std::uint32_t nearest = kNoBody;
  double nearest_m = 0.0;
  for (std::uint32_t body = 0; body < poses_.size(); ++body) {
    const std::uint32_t mesh = model_->mesh_index_of(body);
    if (mesh == kNoMesh) continue;
    const glm::dvec3 p_body = impl_->world_to_body[body] * (p - poses_[body].position_m);
    const CastHit hit = closest_point(p, std::max(clearance_m, float_margin_m(p_body, mi.bound_radius_m[mesh])), body);
    if (!hit.hit()) continue;
    const double d = glm::length(hit.point_m - p);
    if (nearest == kNoBody || d < nearest_m) {
      nearest = body;
      nearest_m = d;
    }
  }
  if (nearest != kNoBody) return nearest;
  // three rays in directions no mesh is likely to line up with; a majority of odd crossing
  // counts is inside (one ray through an edge that Embree's float test leaks cannot decide it)
  static constexpr glm::dvec3 kDirections[3] = {
      {0.5773, 0.5774, 0.5776}, {-0.8017, 0.2672, 0.5345}, {0.1826, -0.9129, 0.3651}};
  for (std::uint32_t body = 0; body < poses_.size(); ++body) {
    const std::uint32_t mesh = model_->mesh_index_of(body);
    if (mesh == kNoMesh || !mi.closed[mesh]) continue;
    const glm::dvec3 p_body = impl_->world_to_body[body] * (p - poses_[body].position_m);
    if (const RoundSurface* round = model_->round_surface(body)) {
      if (round_distance(*round, p_body) < 0.0) return body;
      continue;
    }
    if (glm::length(p_body - mi.bound_centre[mesh]) > mi.bound_radius_m[mesh]) continue;
    const float reach = static_cast<float>(glm::length(p_body - mi.bound_centre[mesh]) + 2.0 * mi.bound_radius_m[mesh]);
    // past each hit by more than its float rounding, so the next call finds the next crossing
    const float step = static_cast<float>(1e-7 + 1e-6 * mi.bound_radius_m[mesh]);
    int odd = 0;
    for (const auto& dir : kDirections) {
      int crossings = 0;
      float from = 0.0f;
      for (int k = 0; k < 1024; ++k) {  // a bound on the loop; no body here folds that often
        RTCRayHit rh = embree_ray(p_body, dir, from, reach);
        if (!embree_hit(mi.mesh_scenes[mesh], rh)) break;
        ++crossings;
        from = rh.ray.tfar + step;
      }
      odd += crossings % 2;
    }
    if (odd >= 2) return body;
  }
  return kNoBody;
}

CastHit ProximityScene::closest_point(const glm::dvec3& p, double max_distance_m, std::uint32_t only_body) {
  const auto& mi = model_->bvhs();
  ClosestContext ctx{model_, kNoBody, {}, 0.0, {}, {}, false};
  ctx.best.distance_m = max_distance_m;
  const BodyRange walk = bodies_to_walk(only_body, poses_.size());
  for (std::uint32_t body = walk.first; body < walk.end; ++body) {
    const std::uint32_t mesh = model_->mesh_index_of(body);
    if (mesh == kNoMesh) continue;
    const glm::dvec3 p_body = impl_->world_to_body[body] * (p - poses_[body].position_m);
    if (glm::length(p_body - mi.bound_centre[mesh]) - mi.bound_radius_m[mesh] > ctx.best.distance_m) continue;
    ctx.body = body;
    if (const RoundSurface* round = model_->round_surface(body)) {
      closest_on_round_body(ctx, *round, p_body);
      continue;
    }
    ctx.p_body = p_body;
    ctx.margin_m = float_margin_m(p_body, mi.bound_radius_m[mesh]);
    RTCPointQuery query{static_cast<float>(p_body.x), static_cast<float>(p_body.y), static_cast<float>(p_body.z),
                        0.0f, static_cast<float>(ctx.best.distance_m + ctx.margin_m)};
    RTCPointQueryContext qctx;
    rtcInitPointQueryContext(&qctx);
    rtcPointQuery(mi.mesh_scenes[mesh], &query, &qctx, closest_callback, &ctx);
  }
  CastHit hit;
  if (!ctx.found) return hit;
  hit.fraction = 0.0;
  hit.body = ctx.best.body;
  hit.triangle = ctx.best.triangle;
  const BodyPose& pose = poses_[hit.body];
  hit.point_m = to_world(pose, ctx.best_point_body);
  const glm::dvec3 away = p - hit.point_m;
  const double len = glm::length(away);
  hit.normal = len > 0.0 ? away / len : glm::dvec3(0.0);
  return hit;
}

}  // namespace graspsim::contact
