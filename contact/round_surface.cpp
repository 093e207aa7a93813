// Exact queries against a round primitive (round_surface.hpp). A capsule is the Minkowski sum of
// its core segment and a ball: a sphere of radius r touches it where the sphere's centre reaches
// the capsule of radius R + r, an infinite cylinder about the core's line between its ends and a
// sphere about either end (Ericson 2005, Real-Time Collision Detection, 5.3.7).
#include "contact/round_surface.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "contact/sweep_roots.hpp"
#include "contact/triangle_queries.hpp"  // kSweepTouchSlack
#include "sim/closest_points.hpp"

namespace graspsim::contact {
namespace {

// First t in [0, 1] at which a point from start along motion, outside the capsule of radius
// sqrt(r2) about s's core, reaches it: the cylinder's root where it lies between the ends, else
// the nearer end sphere's.
double first_contact_with_core(const glm::dvec3& start, const glm::dvec3& motion, const RoundSurface& s, double r2) {
  double best = -1.0;
  const auto consider = [&best](double t) {
    if (t >= 0.0 && (best < 0.0 || t < best)) best = t;
  };
  const glm::dvec3 e = s.b_m - s.a_m;
  const double ee = glm::dot(e, e);
  if (ee > 0.0) {
    const glm::dvec3 d0 = start - s.a_m;
    const glm::dvec3 u = d0 - e * (glm::dot(d0, e) / ee);
    const glm::dvec3 w = motion - e * (glm::dot(motion, e) / ee);
    const double t = sweep::first_contact(u, w, r2);
    if (t >= 0.0) {
      const double along = glm::dot(start + motion * t - s.a_m, e) / ee;
      if (along >= 0.0 && along <= 1.0) consider(t);
    }
    consider(sweep::first_contact(start - s.b_m, motion, r2));
  }
  consider(sweep::first_contact(start - s.a_m, motion, r2));
  return best;
}

}  // namespace

glm::dvec3 core_point(const RoundSurface& s, const glm::dvec3& p) {
  return s.a_m + (s.b_m - s.a_m) * sim::closest_on_segment(p, s.a_m, s.b_m);
}

double round_distance(const RoundSurface& s, const glm::dvec3& p) { return glm::length(p - core_point(s, p)) - s.radius_m; }

double segment_round_distance(const glm::dvec3& p, const glm::dvec3& q, const RoundSurface& s) {
  if (p == q) return round_distance(s, p);
  double u = 0.0, v = 0.0;
  glm::dvec3 on_segment, on_core;
  sim::closest_segment_segment(p, q, s.a_m, s.b_m, u, v, on_segment, on_core);
  return glm::length(on_segment - on_core) - s.radius_m;
}

bool closest_on_round(const RoundSurface& s, const glm::dvec3& p, glm::dvec3& point_out, glm::dvec3& normal_out) {
  const glm::dvec3 core = core_point(s, p);
  const glm::dvec3 away = p - core;
  const double len = glm::length(away);
  if (!(len > 0.0)) return false;
  normal_out = away / len;
  point_out = core + normal_out * s.radius_m;
  return true;
}

double sweep_sphere_round(const glm::dvec3& start, const glm::dvec3& motion, double radius_m, const RoundSurface& s,
                          double t_max) {
  const glm::dvec3 core = core_point(s, start);
  const glm::dvec3 away = start - core;
  const double d0 = glm::length(away);
  const double reach = s.radius_m + radius_m;
  if (d0 <= reach + kSweepTouchSlack) {
    // touching or inside: the distance to the core is convex along a line, so the sign of its
    // derivative at t = 0 (along the outward normal) decides whether the motion ever gets closer
    if (!(d0 > 0.0)) return glm::dot(motion, motion) > 0.0 ? 0.0 : -1.0;
    return sweep::grazes(away / d0, motion, 1.0) ? -1.0 : 0.0;
  }
  // the distance stays above its tangent at t = 0: beyond reach over [0, t_max] if that is
  const double slope = glm::dot(away, motion) / d0;
  const double margin = 1e-12 * (std::abs(start.x) + std::abs(start.y) + std::abs(start.z) + glm::length(motion) +
                                 glm::length(core - start) + reach);
  if (d0 + std::min(slope, 0.0) * t_max > reach + margin) return -1.0;
  const double t = first_contact_with_core(start, motion, s, reach * reach);
  if (t < 0.0 || t > t_max) return -1.0;
  // a first touch at which the motion is tangential is a graze, as for a triangle
  if (t > 0.0) {
    const glm::dvec3 at = start + motion * t;
    const glm::dvec3 out = at - core_point(s, at);
    const double len = glm::length(out);
    if (len > 0.0 && sweep::grazes(out / len, motion, 1.0 - t)) return -1.0;
  }
  return t;
}

double segment_round_intersection(const glm::dvec3& p, const glm::dvec3& d, const RoundSurface& s) {
  const double r2 = s.radius_m * s.radius_m;
  const double start = round_distance(s, p);
  if (start == 0.0) return 0.0;
  if (start > 0.0) return first_contact_with_core(p, d, s, r2);
  // from inside: the distance to the core is convex along the segment, so it leaves the solid
  // once, where the reversed segment from an end outside first meets it
  const glm::dvec3 end = p + d;
  if (!(round_distance(s, end) >= 0.0)) return -1.0;
  const double back = first_contact_with_core(end, -d, s, r2);
  return back >= 0.0 ? 1.0 - back : 1.0;
}

}  // namespace graspsim::contact
