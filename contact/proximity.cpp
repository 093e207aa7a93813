#include "contact/proximity.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "contact/surface_bvh.hpp"
#include "contact/triangle_queries.hpp"
#include "sim/closest_points.hpp"

namespace graspsim::contact {

struct ProximityModel::Impl {
  RTCDevice device = nullptr;
  std::vector<RTCScene> mesh_scenes;     // one Embree BVH per mesh: segment casts, closest points
  std::vector<SurfaceBvh> gather_bvh;    // one per mesh: the gathers (surface_bvh.hpp says why)
  std::vector<glm::dvec3> bound_centre;  // per mesh, body frame
  std::vector<double> bound_radius_m;    // per mesh
  std::vector<char> closed;              // per mesh: every edge shared by two triangles, once each way
};

constexpr std::size_t kFrontierCapacity = 64;
constexpr std::size_t kNeighbourhoodCapacity = 64;

// What one querying proxy keeps of one body, in the body frame (so it rides with the body).
// Neither changes an answer: each lists a superset of what the queries it serves could reach,
// and every answer is decided exactly and ordered by id.
struct BodyCache {
  // The frontier of a ball about the proxy: the subtrees the ball reaches. Queries inside the
  // ball start there and skip the levels above, which every query near the proxy would pass
  // through.
  struct {
    glm::dvec3 centre{0.0};
    double radius_m = -1.0;  // < 0: never built
    std::uint32_t count = 0;
    bool usable = false;     // false: the ball's frontier did not fit; walk from the root
  } frontier;
  std::array<std::uint32_t, kFrontierCapacity> frontier_nodes;

  // The neighbourhood: every slot whose triangle may lie within radius_m of the segment [a, b],
  // listed. A query whose reach lies inside it needs only those slots, in place of a walk: a
  // sliding proxy makes three or four queries a tick along the way it goes, and at a million
  // triangles each walk would pass some sixty nodes to the same handful of leaves. It is built
  // around the query that left the last one, stretched the way the proxy went since then
  // (see serve_from_neighbourhood), so a proxy sliding steadily keeps one for several ticks.
  struct {
    glm::dvec3 a{0.0}, b{0.0};
    double radius_m = -1.0;  // < 0: none
    glm::dvec3 origin{0.0};  // where the query that built it started
    std::uint32_t count = 0;
    bool usable = false;     // false (once built): its slots did not fit; queries inside it walk
    bool wanted = true;      // the last query reached a slot: build one about the next that leaves
  } near;
  std::array<std::uint32_t, kNeighbourhoodCapacity> near_slots;
  std::array<double, kNeighbourhoodCapacity> near_bound;  // lower bound on the slot's distance from [a, b]
  // where along [a, b] (as a fraction of it) a point within radius_m of the slot can lie
  std::array<double, kNeighbourhoodCapacity> near_from, near_to;

  ProximityScene::CacheStats stats;
};

// What the last sphere cast kept for the point gather that usually follows it (see sphere_cast):
// every triangle that may lie within reach_m of the segment [a, b] where it stopped, in the
// first `count` candidates.
struct KeptCast {
  bool valid = false;
  std::size_t cache = kNoCache;
  glm::dvec3 a{0.0}, b{0.0};
  double reach_m = 0.0;
  std::size_t count = 0;
};

// Beyond the reach a cast is asked to keep: a gather at the point where the cast stopped, with
// that reach, then lies inside what it kept despite the rounding of the stop point.
constexpr double kKeepMargin = 1e-9;

struct ProximityScene::Impl {
  std::vector<glm::dmat3> world_to_body;  // conjugate rotation of each pose, as a matrix
  KeptCast kept;
  std::vector<BodyCache> body_caches;     // [cache * bodies + body]
  std::size_t caches = 0;
};

namespace {

// Embree answers in single precision: widen every query by this much so that no candidate
// is lost, then decide in double. Queries run in the body frame, so the scale is the mesh's.
double float_margin_m(const glm::dvec3& p_body, double bound_radius_m) {
  return 1e-7 + 1e-6 * (std::abs(p_body.x) + std::abs(p_body.y) + std::abs(p_body.z) + bound_radius_m);
}

// Slack of the gather's prefilter: its arithmetic rounds at ~1e-16 of these lengths.
double prefilter_tolerance_m(const glm::dvec3& a_body, const glm::dvec3& b_body, double radius_m, double bound_radius_m) {
  return 1e-12 * (std::abs(a_body.x) + std::abs(a_body.y) + std::abs(a_body.z) + std::abs(b_body.x) +
                  std::abs(b_body.y) + std::abs(b_body.z) + radius_m + 2.0 * bound_radius_m) + 1e-15;
}

void check_device(RTCDevice device, const char* what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) {
    throw std::runtime_error(std::string("contact: Embree failed while ") + what + " (error " +
                             std::to_string(static_cast<int>(err)) + ")");
  }
}

// An Embree ray from org along dir over [tnear, tfar], in float, and the first hit on scene.
RTCRayHit embree_ray(const glm::dvec3& org, const glm::dvec3& dir, float tnear, float tfar) {
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(org.x);
  rh.ray.org_y = static_cast<float>(org.y);
  rh.ray.org_z = static_cast<float>(org.z);
  rh.ray.dir_x = static_cast<float>(dir.x);
  rh.ray.dir_y = static_cast<float>(dir.y);
  rh.ray.dir_z = static_cast<float>(dir.z);
  rh.ray.tnear = tnear;
  rh.ray.tfar = tfar;
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xffffffffu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}
bool embree_hit(RTCScene scene, RTCRayHit& rh) {
  RTCIntersectContext ictx;
  rtcInitIntersectContext(&ictx);
  rtcIntersect1(scene, &ictx, &rh);
  return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
}

bool candidate_less(const Candidate& x, const Candidate& y) {
  return x.body != y.body ? x.body < y.body : x.triangle < y.triangle;
}

double point_segment_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  return glm::length(p - (a + (b - a) * sim::closest_on_segment(p, a, b)));
}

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

// How far beyond a query a frontier's ball reaches: a proxy moving less than this between
// rebuilds keeps using it (0.1 m/s is 20 ticks, four neighbourhood builds).
constexpr double kFrontierMargin = 2e-3;
// Queries longer than twice this walk from the root and leave the frontier be. It admits the
// neighbourhood builds (a query stretched by up to 0.5 mm), which are most of the walks.
constexpr double kFrontierMaxHalf = 1e-3;

// Walks bvh for q, whose segment is [a, b] with reach q.reach_m, through the frontier of cache c
// when it holds q, else from the root, rebuilding the frontier about a short query first.
template <bool kNearFirst, class OnSlot>
void walk(const SurfaceBvh& bvh, BodyCache& c, const SegmentReach& q, const glm::dvec3& a, const glm::dvec3& b,
          double slack_m, OnSlot&& on_slot) {
  auto& f = c.frontier;
  const bool inside = f.radius_m >= 0.0 &&
                      std::max(glm::length(a - f.centre), glm::length(b - f.centre)) + q.reach_m <= f.radius_m;
  if (!inside) {
    const double half = 0.5 * glm::length(b - a);
    if (half > kFrontierMaxHalf) return bvh.visit<kNearFirst>(q, on_slot);  // a long motion: leave f be
    f.centre = (a + b) * 0.5;
    // where the wide ball's subtrees do not fit (a fine mesh, a big reach), a ball a tenth as
    // wide beyond the query may: else every query inside it would walk from the root
    std::size_t n = kFrontierCapacity + 1;
    for (const double margin : {kFrontierMargin, 0.1 * kFrontierMargin}) {
      f.radius_m = half + q.reach_m + margin;
      n = bvh.frontier(make_segment_reach(f.centre, f.centre, f.radius_m, slack_m), c.frontier_nodes.data(),
                       kFrontierCapacity);
      if (n <= kFrontierCapacity) break;
    }
    f.usable = n <= kFrontierCapacity;
    f.count = f.usable ? static_cast<std::uint32_t>(n) : 0u;
  }
  if (!f.usable) return bvh.visit<kNearFirst>(q, on_slot);
  bvh.visit<kNearFirst>(c.frontier_nodes.data(), f.count, q, on_slot);
}

// The neighbourhood reaches this far beyond the reach of the query it is built about: room for
// the way a slide turns and for the first micrometres of a drop back onto the surface.
constexpr double kNeighbourhoodMargin = 1e-5;
// It is stretched by the way the proxy went since the last one was built, up to this much: a
// steady slide at 0.1 m/s rebuilds it every five ticks.
constexpr double kNeighbourhoodMaxStretch = 5e-4;
// Queries longer than this (a drop from high above, a push out) walk and leave it be.
constexpr double kNeighbourhoodMaxQuery = 1e-3;
// Where one did not fit (a mesh finer than a 64-slot neighbourhood), queries within this of it
// walk without trying again, and the next try is without the stretch.
constexpr double kNeighbourhoodBackOff = 1e-3;

// Lists in c's neighbourhood every slot that may lie within reach of [a, b] (radius_m plus the
// rounding slack); stops the walk as soon as more than fit. False if they do not fit.
bool build_neighbourhood(const SurfaceBvh& bvh, BodyCache& c, const glm::dvec3& a, const glm::dvec3& b,
                         double radius_m, double bound_radius_m) {
  auto& nb = c.near;
  nb.a = a;
  nb.b = b;
  nb.radius_m = radius_m;
  const double slack = prefilter_tolerance_m(a, b, radius_m, bound_radius_m);
  SegmentReach wide = make_segment_reach(a, b, radius_m, slack);
  std::uint32_t n = 0;
  walk<false>(bvh, c, wide, a, b, slack, [&](std::uint32_t slot) {
    if (n > kNeighbourhoodCapacity) return;
    const double lb2 = lower_bound2(wide, bvh.triangle_disc(slot));
    if (lb2 > wide.reach_m * wide.reach_m) return;
    if (n == kNeighbourhoodCapacity) {  // one too many: end the walk here
      ++n;
      reach_nothing(wide);
      return;
    }
    c.near_slots[n] = slot;
    c.near_bound[n] = std::sqrt(lb2);
    ++n;
  });
  nb.usable = n <= kNeighbourhoodCapacity;
  nb.count = nb.usable ? n : 0u;
  // Where along [a, b] a point within reach of each slot can lie. A triangle point is its disc's
  // centre plus a height of at most the half thickness along the normal plus an in-plane offset
  // of at most the radius. A point of [a, b] within reach of it lies at least h above the slab
  // (h: the segment's least height beyond the half thickness), so its own in-plane offset from
  // the centre is at most radius + sqrt(reach^2 - h^2): the offset is linear along [a, b], which
  // bounds the fractions. For a 5 mm finger touching a slot this allows a few tenths of a
  // millimetre either side of it, where a ball about the centre allowed five. Not for a segment
  // under a micrometre, or one nearly along the normal, whose fractions would round badly.
  const glm::dvec3 d = b - a;
  const double dd = glm::dot(d, d);
  const double reach = wide.reach_m;
  for (std::uint32_t i = 0; i < nb.count; ++i) {
    c.near_from[i] = -std::numeric_limits<double>::infinity();
    c.near_to[i] = std::numeric_limits<double>::infinity();
    if (dd < 1e-12) continue;
    const DiscBound& disc = bvh.triangle_disc(c.near_slots[i]);
    const glm::dvec3 u = a - disc.centre;
    const double hu = glm::dot(u, disc.normal), hv = glm::dot(d, disc.normal);
    const glm::dvec3 up = u - disc.normal * hu, vp = d - disc.normal * hv;
    const double vv = glm::dot(vp, vp);
    if (vv < 1e-6 * dd) continue;
    // Padded far beyond the rounding of these lengths (1e-16 of the coordinates). Near h = reach
    // the root is steep, so a rounding of h moves it by far more than itself; the disc's half
    // thickness (at least 1e-15 m plus 1e-14 of its size) already covers that, and the slack
    // taken off h before the root keeps it covered whatever the disc.
    const double h = std::min(reach, std::max(0.0, least_height(hu, hu + hv) - disc.half_thickness_m - slack));
    const double lateral = (disc.radius_m + std::sqrt((reach - h) * (reach + h))) * (1.0 + 1e-9) + slack;
    const double t_mid = -glm::dot(up, vp) / vv;
    const glm::dvec3 w = up + vp * t_mid;
    const double gap2 = lateral * lateral - glm::dot(w, w);
    const double half = std::sqrt(std::max(0.0, gap2) / vv);
    const double pad = 1e-9 + 1e-12 * (std::abs(t_mid) + half);
    c.near_from[i] = t_mid - half - pad;
    c.near_to[i] = t_mid + half + pad;
  }
  return nb.usable;
}

// Calls on_slot for every slot of the neighbourhood of c that q may reach if the neighbourhood
// holds q (both ends of q's segment [a, b] within its radius less q's reach of its segment: the
// distance to a segment is convex along a line, so the whole of q then lies inside), building a
// new one about a short query that left the last; false if the query must walk. The slots were
// listed by a walk with the neighbourhood's own reach and rounding slack, so they include every
// triangle within reach of q. No neighbourhood is built while the proxy's queries reach nothing
// (it floats clear of the surface, where a walk ends at the top levels).
template <class OnSlot>
bool serve_from_neighbourhood(const SurfaceBvh& bvh, BodyCache& c, const SegmentReach& q, const glm::dvec3& a,
                              const glm::dvec3& b, double bound_radius_m, OnSlot&& on_slot) {
  auto& nb = c.near;
  double off = 0.0;  // how far q's segment strays from the neighbourhood's
  double ta = 0.0, tb = 0.0;  // where its ends are nearest along the neighbourhood's segment
  const auto holds = [&] {
    if (nb.radius_m < 0.0) return false;
    const auto at = [&](double t) { return nb.a + (nb.b - nb.a) * t; };
    ta = sim::closest_on_segment(a, nb.a, nb.b);
    tb = sim::closest_on_segment(b, nb.a, nb.b);
    off = std::max(glm::length(a - at(ta)), glm::length(b - at(tb)));
    return off + q.reach_m <= nb.radius_m;
  };
  if (!holds()) {
    if (!nb.wanted || glm::length(b - a) > kNeighbourhoodMaxQuery) return false;
    const bool built = nb.radius_m >= 0.0;
    // the way the proxy went since the last build, along the query if it is a motion (so that
    // the query stays on the neighbourhood's segment), at most kNeighbourhoodMaxStretch; none
    // if the last build did not fit
    glm::dvec3 stretch = built && nb.usable ? a - nb.origin : glm::dvec3(0.0);
    if (a != b) {
      const glm::dvec3 u = glm::normalize(b - a);
      stretch = u * std::max(0.0, glm::dot(stretch, u));
    }
    const double len = glm::length(stretch);
    if (!std::isfinite(len)) {
      stretch = glm::dvec3(0.0);
    } else if (len > kNeighbourhoodMaxStretch) {
      stretch *= kNeighbourhoodMaxStretch / len;
    }
    nb.origin = a;
    ++c.stats.builds;
    const double radius = q.reach_m + kNeighbourhoodMargin;
    // without the stretch if that does not fit; if that does not either (a mesh so fine that
    // more than 64 slots lie about the query), walk until clear of it
    const bool fits = build_neighbourhood(bvh, c, a, b + stretch, radius, bound_radius_m) ||
                      (stretch != glm::dvec3(0.0) && build_neighbourhood(bvh, c, a, b, radius, bound_radius_m));
    if (!fits) nb.radius_m = q.reach_m + kNeighbourhoodBackOff;
  }
  if (!nb.usable || !holds()) return false;
  ++c.stats.served;
  // A point within reach of q is within reach + off of the point of the neighbourhood's
  // segment nearest to q there, which lies between ta and tb (the projection onto a segment is
  // monotone along a line): a slot at least reach + off from the segment, or near it only away
  // from [ta, tb], is beyond reach of q. The 1e-9 only absorbs the rounding of the fractions
  // where it is small; where it is not (a segment of a micrometre at 10 m), the slack in q's
  // reach, which bounds triangles within q's radius, is thousands of times larger.
  const double skip = q.reach_m + off;
  const double from = std::min(ta, tb) - 1e-9, to = std::max(ta, tb) + 1e-9;
  bool any = false;
  for (std::uint32_t i = 0; i < nb.count; ++i) {
    if (c.near_bound[i] <= skip && c.near_from[i] <= to && c.near_to[i] >= from) {
      any = true;
      on_slot(c.near_slots[i]);
    }
  }
  nb.wanted = any;
  return true;
}

// The slots q may reach, for on_slot: from c's neighbourhood where it serves q, else by a walk
// (which tells the neighbourhood whether the proxy is near anything).
template <bool kNearFirst, class OnSlot>
void find_slots(const SurfaceBvh& bvh, BodyCache* c, const SegmentReach& q, const glm::dvec3& a, const glm::dvec3& b,
                double slack_m, double bound_radius_m, OnSlot&& on_slot) {
  if (c == nullptr) return bvh.visit<kNearFirst>(q, on_slot);
  if (serve_from_neighbourhood(bvh, *c, q, a, b, bound_radius_m, on_slot)) return;
  ++c->stats.walks;
  bool any = false;
  walk<kNearFirst>(bvh, *c, q, a, b, slack_m, [&](std::uint32_t slot) {
    any = true;
    on_slot(slot);
  });
  c->near.wanted = any;
}

// Top level: whether a body's bounding sphere (mesh's, in the body frame) is surely beyond reach
// of the segment [a, b] in its frame.
bool beyond_body(const ProximityModel::Impl& mi, std::uint32_t mesh, const glm::dvec3& a, const glm::dvec3& b,
                 double reach_m, double slack_m) {
  return point_segment_distance(mi.bound_centre[mesh], a, b) > mi.bound_radius_m[mesh] + reach_m + slack_m;
}

void gather_body(GatherContext& ctx, double slack, BodyCache* c, double bound_radius_m) {
  ctx.reach = make_segment_reach(ctx.a_body, ctx.b_body, ctx.radius_m, slack);
  find_slots<false>(*ctx.bvh, c, ctx.reach, ctx.a_body, ctx.b_body, slack, bound_radius_m,
                    [&ctx](std::uint32_t slot) { gather_slot(ctx, slot); });
}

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

}  // namespace

ProximityModel::ProximityModel(std::vector<TriangleMesh> meshes, std::vector<std::uint32_t> body_mesh)
    : meshes_(std::move(meshes)), body_mesh_(std::move(body_mesh)), impl_(std::make_unique<Impl>()) {
  for (std::size_t m = 0; m < meshes_.size(); ++m) validate_mesh(meshes_[m], "contact mesh " + std::to_string(m));
  for (std::size_t b = 0; b < body_mesh_.size(); ++b) {
    if (body_mesh_[b] != kNoMesh && body_mesh_[b] >= meshes_.size()) {
      throw std::invalid_argument("contact: body " + std::to_string(b) + " names mesh " +
                                  std::to_string(body_mesh_[b]) + " but there are " +
                                  std::to_string(meshes_.size()) + " meshes");
    }
  }
  impl_->device = rtcNewDevice("verbose=0");
  if (impl_->device == nullptr) throw std::runtime_error("contact: could not create an Embree device");
  for (const TriangleMesh& mesh : meshes_) {
    RTCScene scene = rtcNewScene(impl_->device);
    // no spatial splits (HIGH would add them): they help rays, but a point query then visits a
    // split triangle once per leaf it sits in, and the gathers are most of the tick
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
    RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.vertices_m.size()));
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (std::size_t i = 0; i < mesh.vertices_m.size(); ++i) {
      v[3 * i + 0] = static_cast<float>(mesh.vertices_m[i].x);
      v[3 * i + 1] = static_cast<float>(mesh.vertices_m[i].y);
      v[3 * i + 2] = static_cast<float>(mesh.vertices_m[i].z);
      lo = glm::min(lo, mesh.vertices_m[i]);
      hi = glm::max(hi, mesh.vertices_m[i]);
    }
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), mesh.triangles.size()));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) idx[3 * t + k] = mesh.triangles[t][k];
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
    check_device(impl_->device, "building a mesh BVH");
    impl_->mesh_scenes.push_back(scene);
    const glm::dvec3 centre = (lo + hi) * 0.5;
    double radius = 0.0;
    for (const glm::dvec3& p : mesh.vertices_m) radius = std::max(radius, glm::length(p - centre));
    impl_->bound_centre.push_back(centre);
    impl_->bound_radius_m.push_back(radius);
    impl_->closed.push_back(closed_surface(mesh) ? 1 : 0);  // mesh.cpp
    impl_->gather_bvh.emplace_back(impl_->device, mesh);
  }
}

ProximityModel::~ProximityModel() {
  for (RTCScene s : impl_->mesh_scenes) rtcReleaseScene(s);
  if (impl_->device != nullptr) rtcReleaseDevice(impl_->device);
}

const SurfaceBvh& ProximityModel::gather_hierarchy(std::uint32_t mesh) const { return impl_->gather_bvh.at(mesh); }

bool ProximityModel::closed(std::uint32_t mesh) const { return impl_->closed.at(mesh) != 0; }

const TriangleMesh* ProximityModel::body_mesh(std::uint32_t body) const {
  if (body >= body_mesh_.size() || body_mesh_[body] == kNoMesh) return nullptr;
  return &meshes_[body_mesh_[body]];
}

void ProximityModel::triangle_in_body(std::uint32_t body, std::uint32_t triangle, glm::dvec3& a, glm::dvec3& b,
                                      glm::dvec3& c) const {
  const TriangleMesh& mesh = meshes_[body_mesh_[body]];
  const auto& tri = mesh.triangles[triangle];
  a = mesh.vertices_m[tri[0]];
  b = mesh.vertices_m[tri[1]];
  c = mesh.vertices_m[tri[2]];
}

ProximityScene::ProximityScene(const ProximityModel& model, std::size_t candidate_capacity, std::size_t caches)
    : model_(model), impl_(std::make_unique<Impl>()), poses_(model.body_count()), candidates_(candidate_capacity) {
  impl_->world_to_body.assign(model.body_count(), glm::dmat3(1.0));
  impl_->caches = caches;
  impl_->body_caches.resize(caches * model.body_count());
}

ProximityScene::CacheStats ProximityScene::cache_stats(std::size_t cache) const {
  CacheStats sum;
  for (std::uint32_t body = 0; cache < impl_->caches && body < poses_.size(); ++body) {
    const CacheStats& s = impl_->body_caches[cache * poses_.size() + body].stats;
    sum.walks += s.walks;
    sum.served += s.served;
    sum.builds += s.builds;
  }
  return sum;
}

BodyCache* ProximityScene::cache_of(std::size_t cache, std::uint32_t body) {
  if (cache >= impl_->caches) return nullptr;
  return &impl_->body_caches[cache * poses_.size() + body];
}

ProximityScene::~ProximityScene() = default;

void ProximityScene::set_poses(std::span<const BodyPose> poses) {
  impl_->kept.valid = false;
  // Unit quaternions: within the 1e-6 the contact update allows, q and its conjugate are not
  // inverses, and a point carried into a body's frame and back (a proxy riding on it) would move
  // by |q|^2 - 1 times its lever arm (50 nm at 5 cm for a float-made quaternion).
  for (std::uint32_t b = 0; b < poses_.size() && b < poses.size(); ++b) {
    poses_[b] = BodyPose{poses[b].position_m, glm::normalize(poses[b].orientation)};
    impl_->world_to_body[b] = glm::transpose(glm::mat3_cast(poses_[b].orientation));
  }
}

bool ProximityScene::gather(const glm::dvec3& a, const glm::dvec3& b, double radius_m, std::size_t cache) {
  const auto& mi = model_.impl();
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
      glm::dvec3 ta, tb, tc;
      model_.triangle_in_body(c.body, c.triangle, ta, tb, tc);
      const double d = point_triangle_distance(p, ta, tb, tc);
      if (d <= radius_m) candidates_[out++] = Candidate{c.body, c.triangle, d};
    }
    std::sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(out), candidate_less);
    candidate_count_ = out;
    return true;
  }
  kept.valid = false;
  GatherContext ctx{&model_, nullptr, kNoBody, {}, {}, radius_m, {}, candidates_.data(), 0, candidates_.size(), false};
  for (std::uint32_t body = 0; body < poses_.size(); ++body) {
    const std::uint32_t mesh = model_.mesh_index_of(body);
    if (mesh == kNoMesh) continue;
    // top level: the body's bounding sphere, in double
    const glm::dvec3 a_body = impl_->world_to_body[body] * (a - poses_[body].position_m);
    const glm::dvec3 b_body = impl_->world_to_body[body] * (b - poses_[body].position_m);
    const double slack = prefilter_tolerance_m(a_body, b_body, radius_m, mi.bound_radius_m[mesh]);
    if (beyond_body(mi, mesh, a_body, b_body, radius_m, slack)) continue;
    // bottom level: the mesh's gather hierarchy, in the body frame
    ctx.body = body;
    ctx.bvh = &mi.gather_bvh[mesh];
    ctx.a_body = a_body;
    ctx.b_body = b_body;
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
  const auto& mi = model_.impl();
  impl_->kept.valid = false;  // its refinement reuses the candidates
  CastHit result;
  const glm::dvec3 d = end - start;
  if (!(glm::length(d) > 0.0)) return result;
  for (std::uint32_t body = 0; body < poses_.size(); ++body) {
    const std::uint32_t mesh = model_.mesh_index_of(body);
    if (mesh == kNoMesh) continue;
    const glm::dmat3& w2b = impl_->world_to_body[body];
    const glm::dvec3 o = w2b * (start - poses_[body].position_m);
    const glm::dvec3 dir = w2b * d;
    if (point_segment_distance(mi.bound_centre[mesh], o, o + dir) > mi.bound_radius_m[mesh]) continue;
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
      GatherContext ctx{&model_, &mi.gather_bvh[mesh], body, p, p, margin, {}, candidates_.data(), 0,
                        candidates_.size(), false};
      gather_body(ctx, prefilter_tolerance_m(p, p, margin, mi.bound_radius_m[mesh]), nullptr, 0.0);
      std::sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(ctx.count), candidate_less);
      bool found = false;
      for (std::size_t i = 0; i < ctx.count; ++i) {
        glm::dvec3 a, b, c;
        model_.triangle_in_body(body, candidates_[i].triangle, a, b, c);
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

CastHit ProximityScene::sphere_cast(const glm::dvec3& start, const glm::dvec3& end, double radius_m, std::size_t cache,
                                    double keep_m, double first_window_m, std::uint32_t only_body) {
  const auto& mi = model_.impl();
  const glm::dvec3 motion = end - start;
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
  const double first_end = first_window_m > 0.0 && first_window_m < 0.5 * len ? first_window_m / len : 1.0;
  for (double window_end = first_end;; window_end = 1.0) {
    kept = 0;
    kept_fits = keep;
    // one near-first walk per body, the segment cut back to each hit found: what lies beyond
    // the first contact is not examined
    for (std::uint32_t body = 0; body < poses_.size(); ++body) {
      const std::uint32_t mesh = model_.mesh_index_of(body);
      if (mesh == kNoMesh || (only_body != kNoBody && body != only_body)) continue;
      const glm::dmat3& w2b = impl_->world_to_body[body];
      const glm::dvec3 s = w2b * (start - poses_[body].position_m);
      const glm::dvec3 m = w2b * motion;
      const double limit = hit.hit() ? hit.fraction : window_end;
      const double slack = prefilter_tolerance_m(s, s + m, reach, mi.bound_radius_m[mesh]);
      if (beyond_body(mi, mesh, s, s + m * limit, reach, slack)) continue;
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
        model_.triangle_in_body(body, tri, a, b, c);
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
  glm::dvec3 a, b, c;
  model_.triangle_in_body(hit.body, hit.triangle, a, b, c);
  const BodyPose& pose = poses_[hit.body];
  const glm::dvec3 p = impl_->world_to_body[hit.body] * (centre - pose.position_m);
  const ClosestOnTriangle closest = closest_point_on_triangle(p, a, b, c);
  glm::dvec3 n(0.0);
  if (!contact_normal(p, closest, a, b, c, n)) n = -impl_->world_to_body[hit.body] * motion;
  hit.point_m = to_world(pose, closest.point);
  hit.normal = glm::normalize(pose.orientation * n);
  return hit;
}

std::uint32_t ProximityScene::inside_body(const glm::dvec3& p, double clearance_m) {
  const auto& mi = model_.impl();
  // near a surface the float rays cannot tell the sides apart: a point that near is not clear
  // (each body by its own float margin, which grows with its size)
  std::uint32_t nearest = kNoBody;
  double nearest_m = 0.0;
  for (std::uint32_t body = 0; body < poses_.size(); ++body) {
    const std::uint32_t mesh = model_.mesh_index_of(body);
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
    const std::uint32_t mesh = model_.mesh_index_of(body);
    if (mesh == kNoMesh || !mi.closed[mesh]) continue;
    const glm::dvec3 p_body = impl_->world_to_body[body] * (p - poses_[body].position_m);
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
  const auto& mi = model_.impl();
  ClosestContext ctx{&model_, kNoBody, {}, 0.0, {}, {}, false};
  ctx.best.distance_m = max_distance_m;
  for (std::uint32_t body = 0; body < poses_.size(); ++body) {
    const std::uint32_t mesh = model_.mesh_index_of(body);
    if (mesh == kNoMesh || (only_body != kNoBody && body != only_body)) continue;
    const glm::dvec3 p_body = impl_->world_to_body[body] * (p - poses_[body].position_m);
    if (glm::length(p_body - mi.bound_centre[mesh]) - mi.bound_radius_m[mesh] > ctx.best.distance_m) continue;
    ctx.body = body;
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
