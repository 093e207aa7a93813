// The proximity queries that follow a segment: gathers, segment and sphere casts, each decided in
// double from the mesh (or a body's round surface) and ordered by (body, triangle)
// (proximity.hpp); the point queries are in proximity_point_queries.cpp.
#include <algorithm>
#include <cmath>

#include "contact/proximity_detail.hpp"
#include "contact/triangle_queries.hpp"

namespace graspsim::contact {
namespace {

struct GatherContext {
  const ProximityModel* model;
  const SurfaceBvh* bvh;
  std::uint32_t body;
  glm::dvec3 a_body, b_body;
  double radius_m;
  SegmentReach reach;  // the query with the prefilter's slack, far above its rounding

  Candidate* out;
  std::size_t count, capacity;
  bool overflow;
};

// One slot the hierarchy could not rule out: its own disc (face plane and bounding radius) is a
// prefilter, then the exact double distance decides.
void gather_slot(GatherContext& ctx, std::uint32_t slot) {
  if (surely_beyond(ctx.reach, ctx.bvh->triangle_disc(slot))) return;
  const std::uint32_t t = ctx.bvh->triangle(slot);
  glm::dvec3 a, b, c;
  ctx.model->triangle_in_body(ctx.body, t, a, b, c);
  // the distance from the midpoint bounds the segment's: |d_seg - d_mid| <= half its length,
  // so the exact segment test only runs where the bound cannot decide
  const glm::dvec3 mid = (ctx.a_body + ctx.b_body) * 0.5;
  const double d_mid = point_triangle_distance(mid, a, b, c);
  const double half = 0.5 * glm::length(ctx.b_body - ctx.a_body);
  if (d_mid - half > ctx.radius_m) return;
  const double d = half == 0.0 ? d_mid : segment_triangle_distance(ctx.a_body, ctx.b_body, a, b, c);
  if (d > ctx.radius_m) return;
  if (ctx.count == ctx.capacity) {
    ctx.overflow = true;
    return;
  }
  ctx.out[ctx.count++] = Candidate{ctx.body, t, d};
}

// A round body's one element, its exact surface (triangle 0), within reach of the segment or not.
void gather_round(GatherContext& ctx, const RoundSurface& round) {
  const double d = segment_round_distance(ctx.a_body, ctx.b_body, round);
  if (d > ctx.radius_m) return;
  if (ctx.count == ctx.capacity) {
    ctx.overflow = true;
    return;
  }
  ctx.out[ctx.count++] = Candidate{ctx.body, 0, d};
}

void gather_body(GatherContext& ctx, double slack, BodyCache* c, double bound_radius_m) {
  ctx.reach = make_segment_reach(ctx.a_body, ctx.b_body, ctx.radius_m, slack);
  find_slots<false>(*ctx.bvh, c, ctx.reach, ctx.a_body, ctx.b_body, slack, bound_radius_m,
                    [&ctx](std::uint32_t slot) { gather_slot(ctx, slot); });
}

}  // namespace

bool ProximityScene::gather(const glm::dvec3& a, const glm::dvec3& b, double radius_m, std::size_t cache) {
  const auto& mi = model_->bvhs();
  KeptCast& kept = impl_->kept;
  if (kept.valid && cache != kNoCache && cache == kept.cache && a == b &&
      point_segment_distance(a, kept.a, kept.b) + radius_m <= kept.reach_m) {
    // every triangle within radius_m of a is among those the cast kept: decide them exactly, as
    // gather_slot would (same expressions, so the same bits)
    kept.valid = false;
    std::size_t out = 0;
    for (std::size_t i = 0; i < kept.count; ++i) {
      const Candidate c = candidates_[i];
      const glm::dvec3 p = impl_->world_to_body[c.body] * (a - poses_[c.body].position_m);
      const RoundSurface* round = model_->round_surface(c.body);
      glm::dvec3 ta, tb, tc;
      if (round == nullptr) model_->triangle_in_body(c.body, c.triangle, ta, tb, tc);
      const double d = round != nullptr ? segment_round_distance(p, p, *round) : point_triangle_distance(p, ta, tb, tc);
      if (d <= radius_m) candidates_[out++] = Candidate{c.body, c.triangle, d};
    }
    std::sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(out), candidate_less);
    candidate_count_ = out;
    return true;
  }
  kept.valid = false;
  GatherContext ctx{model_, nullptr, kNoBody, {}, {}, radius_m, {}, candidates_.data(), 0, candidates_.size(), false};
  for (std::uint32_t body = 0; body < poses_.size(); ++body) {
    const std::uint32_t mesh = model_->mesh_index_of(body);
    if (mesh == kNoMesh) continue;
    // top level: the body's bounding sphere, in double
    const glm::dvec3 a_body = impl_->world_to_body[body] * (a - poses_[body].position_m);
    const glm::dvec3 b_body = impl_->world_to_body[body] * (b - poses_[body].position_m);
    const double slack = prefilter_tolerance_m(a_body, b_body, radius_m, mi.bound_radius_m[mesh]);
    if (beyond_body(mi, mesh, a_body, b_body, radius_m, slack)) continue;
    // bottom level: the mesh's gather hierarchy, in the body frame, or its round surface
    ctx.body = body;
    ctx.bvh = &mi.gather_bvh[mesh];
    ctx.a_body = a_body;
    ctx.b_body = b_body;
    if (const RoundSurface* round = model_->round_surface(body)) {
      gather_round(ctx, *round);
      continue;
    }
    gather_body(ctx, slack, cache_of(cache, body), mi.bound_radius_m[mesh]);
  }
  std::sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(ctx.count), candidate_less);
  // each triangle sits in one leaf, but keep each (body, triangle) once whatever the hierarchy
  const auto same = [](const Candidate& x, const Candidate& y) { return x.body == y.body && x.triangle == y.triangle; };
  candidate_count_ = static_cast<std::size_t>(
      std::unique(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(ctx.count), same) -
      candidates_.begin());
  return !ctx.overflow;
}

CastHit ProximityScene::segment_cast(const glm::dvec3& start, const glm::dvec3& end) {
  const auto& mi = model_->bvhs();
  impl_->kept.valid = false;  // its refinement reuses the candidates
  CastHit result;
  const glm::dvec3 d = end - start;
  if (!(glm::length(d) > 0.0)) return result;
  for (std::uint32_t body = 0; body < poses_.size(); ++body) {
    const std::uint32_t mesh = model_->mesh_index_of(body);
    if (mesh == kNoMesh) continue;
    const glm::dmat3& w2b = impl_->world_to_body[body];
    const glm::dvec3 o = w2b * (start - poses_[body].position_m);
    const glm::dvec3 dir = w2b * d;
    if (point_segment_distance(mi.bound_centre[mesh], o, o + dir) > mi.bound_radius_m[mesh]) continue;
    if (const RoundSurface* round = model_->round_surface(body)) {
      const double t = segment_round_intersection(o, dir, *round);
      glm::dvec3 point, n;
      if (t >= 0.0 && (!result.hit() || t < result.fraction) && closest_on_round(*round, o + dir * t, point, n)) {
        result.fraction = t;
        result.body = body;
        result.triangle = 0;
        n = poses_[body].orientation * n;
        result.normal = glm::dot(n, d) > 0.0 ? -n : n;
      }
      continue;
    }
    const double len = glm::length(dir);
    // Embree proposes the first float hit; it may be a false positive near an edge, so refine
    // in double among the triangles around it and continue past it if none is really hit
    double from = 0.0;
    for (int attempt = 0; attempt < 8 && from <= 1.0; ++attempt) {
      const glm::dvec3 org = o + dir * from;
      const double margin = float_margin_m(org, mi.bound_radius_m[mesh]);
      RTCRayHit rh = embree_ray(org, dir / len, 0.0f, static_cast<float>(len * (1.0 - from) + margin));
      if (!embree_hit(mi.mesh_scenes[mesh], rh)) break;
      const double t_float = from + static_cast<double>(rh.ray.tfar) / len;
      const glm::dvec3 p = org + dir * (t_float - from);
      GatherContext ctx{model_, &mi.gather_bvh[mesh], body, p, p, margin, {}, candidates_.data(), 0,
                        candidates_.size(), false};
      gather_body(ctx, prefilter_tolerance_m(p, p, margin, mi.bound_radius_m[mesh]), nullptr, 0.0);
      std::sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(ctx.count), candidate_less);
      bool found = false;
      for (std::size_t i = 0; i < ctx.count; ++i) {
        glm::dvec3 a, b, c;
        model_->triangle_in_body(body, candidates_[i].triangle, a, b, c);
        const double t = segment_triangle_intersection(o, dir, a, b, c);
        if (t >= 0.0 && (!result.hit() || t < result.fraction)) {
          found = true;
          result.fraction = t;
          result.body = body;
          result.triangle = candidates_[i].triangle;
          const glm::dvec3 n = poses_[body].orientation * glm::normalize(glm::cross(b - a, c - a));
          result.normal = glm::dot(n, d) > 0.0 ? -n : n;
        }
      }
      candidate_count_ = 0;
      if (found) break;
      from = t_float + margin / len;
    }
  }
  if (result.hit()) result.point_m = start + d * result.fraction;
  return result;
}

CastHit ProximityScene::sphere_cast(const SphereCast& query) {
  const auto& mi = model_->bvhs();
  const glm::dvec3 start = query.start_m;
  const double radius_m = query.radius_m, keep_m = query.keep_m;
  const std::size_t cache = query.cache;
  const glm::dvec3 motion = query.end_m - start;
  CastHit hit;
  if (!(radius_m >= 0.0)) {  // no sphere (a caller's bug): no hit, with or without a cache
    impl_->kept.valid = false;
    return hit;
  }
  // the walk's reach: the sphere, or what the following gather will ask for if that is more
  // (at least as far as the sweep counts a sphere as touching)
  const bool keep = keep_m > 0.0 && cache != kNoCache;
  const double touch = radius_m + kSweepTouchSlack;
  const double reach = keep ? std::max(touch, keep_m + kKeepMargin) : touch;
  std::size_t kept = 0;
  bool kept_fits = false;
  impl_->kept.valid = false;
  if (keep) candidate_count_ = 0;  // the candidates are about to hold what the cast keeps
  // With a first window, the walk covers only that stretch of the motion at first, and the rest
  // only if nothing is hit in it. Hits beyond the window are not taken from that walk (a nearer
  // one might lie outside its reach), so the answer is the single walk's.
  const double len = glm::length(motion);
  const double window = query.first_window_m;
  const double first_end = window > 0.0 && window < 0.5 * len ? window / len : 1.0;
  for (double window_end = first_end;; window_end = 1.0) {
    kept = 0;
    kept_fits = keep;
    // one near-first walk per body, the segment cut back to each hit found: what lies beyond
    // the first contact is not examined
    const BodyRange walk = bodies_to_walk(query.only_body, poses_.size());
    for (std::uint32_t body = walk.first; body < walk.end; ++body) {
      const std::uint32_t mesh = model_->mesh_index_of(body);
      if (mesh == kNoMesh) continue;
      const glm::dmat3& w2b = impl_->world_to_body[body];
      const glm::dvec3 s = w2b * (start - poses_[body].position_m);
      const glm::dvec3 m = w2b * motion;
      const double limit = hit.hit() ? hit.fraction : window_end;
      const double slack = prefilter_tolerance_m(s, s + m, reach, mi.bound_radius_m[mesh]);
      if (beyond_body(mi, mesh, s, s + m * limit, reach, slack)) continue;
      if (const RoundSurface* round = model_->round_surface(body)) {
        // one element, the exact surface: kept whenever the body is within reach
        if (kept_fits && kept < candidates_.size()) {
          candidates_[kept++] = Candidate{body, 0, 0.0};
        } else {
          kept_fits = false;
        }
        const double t = sweep_sphere_round(s, m, radius_m, *round, limit);
        if (t >= 0.0 && !(hit.hit() && t == hit.fraction && !candidate_less({body, 0, 0.0}, {hit.body, hit.triangle, 0.0}))) {
          hit.fraction = t;
          hit.body = body;
          hit.triangle = 0;
        }
        continue;
      }
      const SurfaceBvh& bvh = mi.gather_bvh[mesh];
      SegmentReach q = make_segment_reach(s, s + m * limit, reach, slack);
      const auto on_slot = [&](std::uint32_t slot) {
        if (surely_beyond(q, bvh.triangle_disc(slot))) return;
        const std::uint32_t tri = bvh.triangle(slot);
        // the segment only shrinks, so whatever may touch its final extent is met here
        if (kept_fits) {
          if (kept < candidates_.size()) {
            candidates_[kept++] = Candidate{body, tri, 0.0};
          } else {
            kept_fits = false;
          }
        }
        glm::dvec3 a, b, c;
        model_->triangle_in_body(body, tri, a, b, c);
        // only a touch up to the nearest hit so far, or the window's end, can matter: the sweep
        // returns a later one as a miss (a hit lies within the window, so this bounds both)
        const double t = sweep_sphere_triangle(s, m, radius_m, a, b, c, hit.hit() ? hit.fraction : window_end);
        if (t < 0.0) return;
        // the first contact, ties to the lowest (body, triangle): independent of the walk's order
        if (hit.hit() && t == hit.fraction && !candidate_less({body, tri, 0.0}, {hit.body, hit.triangle, 0.0})) return;
        hit.fraction = t;
        hit.body = body;
        hit.triangle = tri;
        cut_at(q, s + m * t);
      };
      find_slots<true>(bvh, cache_of(cache, body), q, s, s + m * limit, slack, mi.bound_radius_m[mesh], on_slot);
    }
    if (hit.hit() || window_end == 1.0) break;
  }
  if (kept_fits) {
    impl_->kept = KeptCast{true, cache, start, start + motion * (hit.hit() ? hit.fraction : 1.0), reach, kept};
  }
  if (!hit.hit()) return hit;
  // the touching point and normal, exactly, from the hit triangle
  const glm::dvec3 centre = start + motion * hit.fraction;
  const BodyPose& pose = poses_[hit.body];
  const glm::dvec3 p = impl_->world_to_body[hit.body] * (centre - pose.position_m);
  if (const RoundSurface* round = model_->round_surface(hit.body)) {
    glm::dvec3 point = p, n = -impl_->world_to_body[hit.body] * motion;
    closest_on_round(*round, p, point, n);  // on the core (never for a proxy) the motion's way
    hit.point_m = to_world(pose, point);
    hit.normal = glm::normalize(pose.orientation * n);
    return hit;
  }
  glm::dvec3 a, b, c;
  model_->triangle_in_body(hit.body, hit.triangle, a, b, c);
  const ClosestOnTriangle closest = closest_point_on_triangle(p, a, b, c);
  glm::dvec3 n(0.0);
  if (!contact_normal(p, closest, a, b, c, n)) n = -impl_->world_to_body[hit.body] * motion;
  hit.point_m = to_world(pose, closest.point);
  hit.normal = glm::normalize(pose.orientation * n);
  return hit;
}

}  // namespace graspsim::contact
