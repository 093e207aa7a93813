#pragma once
// What the proximity files share (internal header): the model's built BVHs, the scene's scratch,
// and the rounding bounds every query uses.
#include <embree3/rtcore.h>

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "contact/proximity.hpp"
#include "contact/proximity_cache.hpp"
#include "contact/surface_bvh.hpp"
#include "sim/closest_points.hpp"

namespace graspsim::contact {

/// The built part of a ProximityModel, per mesh (ProximityModel::bvhs()).
struct MeshBvhs {
  RTCDevice device = nullptr;
  std::vector<RTCScene> mesh_scenes;     // one Embree BVH per mesh: segment casts, closest points
  std::vector<SurfaceBvh> gather_bvh;    // one per mesh: the gathers (surface_bvh.hpp says why)
  std::vector<glm::dvec3> bound_centre;  // per mesh, body frame
  std::vector<double> bound_radius_m;    // per mesh
  std::vector<char> closed;              // per mesh: every edge shared by two triangles, once each way
  std::vector<char> convex;              // per mesh: it bounds a convex body (mesh.hpp)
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

inline BodyCache* ProximityScene::cache_of(std::size_t cache, std::uint32_t body) {
  if (cache >= impl_->caches) return nullptr;
  return &impl_->body_caches[cache * poses_.size() + body];
}

// Embree answers in single precision: widen every query by this much so that no candidate
// is lost, then decide in double. Queries run in the body frame, so the scale is the mesh's.
inline double float_margin_m(const glm::dvec3& p_body, double bound_radius_m) {
  return 1e-7 + 1e-6 * (std::abs(p_body.x) + std::abs(p_body.y) + std::abs(p_body.z) + bound_radius_m);
}

// Slack of the gather's prefilter: its arithmetic rounds at ~1e-16 of these lengths.
inline double prefilter_tolerance_m(const glm::dvec3& a_body, const glm::dvec3& b_body, double radius_m,
                                   double bound_radius_m) {
  return 1e-12 * (std::abs(a_body.x) + std::abs(a_body.y) + std::abs(a_body.z) + std::abs(b_body.x) +
                  std::abs(b_body.y) + std::abs(b_body.z) + radius_m + 2.0 * bound_radius_m) + 1e-15;
}

// An Embree ray from org along dir over [tnear, tfar], in float, and the first hit on scene.
inline RTCRayHit embree_ray(const glm::dvec3& org, const glm::dvec3& dir, float tnear, float tfar) {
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
inline bool embree_hit(RTCScene scene, RTCRayHit& rh) {
  RTCIntersectContext ictx;
  rtcInitIntersectContext(&ictx);
  rtcIntersect1(scene, &ictx, &rh);
  return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
}

inline bool candidate_less(const Candidate& x, const Candidate& y) {
  return x.body != y.body ? x.body < y.body : x.triangle < y.triangle;
}

inline double point_segment_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  return glm::length(p - (a + (b - a) * sim::closest_on_segment(p, a, b)));
}

// The bodies a query walks: all of them, or only_body alone (none if there is no such body).
// Skipping the others one by one would make carry_proxy's cast per moved body quadratic in the
// bodies.
struct BodyRange {
  std::uint32_t first, end;
};
inline BodyRange bodies_to_walk(std::uint32_t only_body, std::size_t count) {
  const auto n = static_cast<std::uint32_t>(count);
  if (only_body == kNoBody) return {0, n};
  return only_body < n ? BodyRange{only_body, only_body + 1} : BodyRange{0, 0};
}

// Top level: whether a body's bounding sphere (its mesh's, in the body frame) is surely beyond
// reach of the segment [a, b] in that frame.
inline bool beyond_body(const MeshBvhs& mi, std::uint32_t mesh, const glm::dvec3& a, const glm::dvec3& b,
                        double reach_m, double slack_m) {
  return point_segment_distance(mi.bound_centre[mesh], a, b) > mi.bound_radius_m[mesh] + reach_m + slack_m;
}

}  // namespace graspsim::contact
