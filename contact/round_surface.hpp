#pragma once
// The exact surface of a round primitive, sphere or capsule: the points within a radius of a
// segment, as sim simulates them. Contact touches these on the surface itself rather than on a
// tessellation (a 3 cm sphere's was up to 15 um outside it, and a squeeze set for 1 N came out
// 1.2 % high); the queries mirror triangle_queries.hpp's, in double, in the body frame.
#include <glm/vec3.hpp>

namespace graspsim::contact {

/// The solid of points within radius_m of the segment [a_m, b_m] (body frame): a sphere where
/// a_m == b_m, a capsule otherwise. radius_m == 0: no round surface (a mesh is felt instead).
struct RoundSurface {
  glm::dvec3 a_m{0.0}, b_m{0.0};  ///< the core segment
  double radius_m = 0.0;          ///< > 0 for a round surface
  /// Whether this describes a surface at all.
  bool exists() const { return radius_m > 0.0; }
};

/// The core point nearest p.
glm::dvec3 core_point(const RoundSurface& s, const glm::dvec3& p);

/// Signed distance from p to the surface: |p - core point| - radius, negative inside.
double round_distance(const RoundSurface& s, const glm::dvec3& p);

/// Signed distance from the segment [p, q] to the surface: its nearest approach to the core less
/// the radius (negative where it enters the solid).
double segment_round_distance(const glm::dvec3& p, const glm::dvec3& q, const RoundSurface& s);

/// The surface point nearest p and the outward unit normal there, for p off the core segment;
/// false on the core itself (no direction).
bool closest_on_round(const RoundSurface& s, const glm::dvec3& p, glm::dvec3& point_out, glm::dvec3& normal_out);

/// Sweep a sphere of radius_m from start along motion (t in [0, 1]) against the solid, by the
/// rules of sweep_sphere_triangle: the first t <= t_max at which it touches, or a negative number.
/// A sphere already within radius_m (+ kSweepTouchSlack) of the solid, or inside it, hits at
/// t = 0 only if the motion approaches the surface (along the outward normal, by more than a
/// rounding tolerance); a later touch that only grazes is no hit.
double sweep_sphere_round(const glm::dvec3& start, const glm::dvec3& motion, double radius_m, const RoundSurface& s,
                          double t_max = 1.0);

/// Segment [p, p + d] against the surface, two-sided (from outside in, or from inside out): t in
/// [0, 1] where it first crosses it, or negative if it does not.
double segment_round_intersection(const glm::dvec3& p, const glm::dvec3& d, const RoundSurface& s);

}  // namespace graspsim::contact
