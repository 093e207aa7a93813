#pragma once
// What the sphere sweeps against a triangle (triangle_queries.cpp) and against a round primitive
// (round_surface.cpp) share (internal header): when a touch is a graze, and the first root of a
// moving point reaching a sphere or an infinite cylinder.
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace graspsim::contact::sweep {

// When a touching sphere's motion counts as tangential rather than approaching: its approach
// rate is below kApproachTolerance of the motion (rounding of a projection onto the contact
// plane and of the frame change, and planes merged within 4.5e-8 rad by the proxy) and it
// would sink at most kMaxGrazeDepth over the rest of the motion. The depth cap keeps a long
// motion from sinking by the rate times its length: 4e-11 m is under half the thinnest skin the
// contact model accepts (1e-10 m), so a graze never eats the skin; the next tick restores it.
// Planes merged by the proxy can then be slid along for up to 0.9 mm a tick.
inline constexpr double kApproachTolerance = 1e-7;
inline constexpr double kMaxGrazeDepth = 4e-11;

// The approach over the rest of the motion (-n . motion per unit t, times what is left of t)
// is small enough to call the touch a graze.
inline bool grazes(const glm::dvec3& n, const glm::dvec3& motion, double remaining) {
  const double approach = -glm::dot(n, motion);
  return approach <= kApproachTolerance * glm::length(motion) && approach * remaining <= kMaxGrazeDepth;
}

// First t in [0, 1] at which |d0 + m t| = sqrt(r2), from a start outside. The closest approach
// is formed as a vector rather than through the discriminant beta^2 - alpha gamma, which cancels
// catastrophically for a thin radius over a long motion (a 1e-10 m skin across 12 mm lost the
// edge a segment passed exactly through).
inline double first_contact(const glm::dvec3& d0, const glm::dvec3& m, double r2) {
  const double alpha = glm::dot(m, m);
  const double beta = glm::dot(d0, m);
  if (alpha <= 0.0 || beta >= 0.0) return -1.0;  // not approaching
  const glm::dvec3 closest = d0 - m * (beta / alpha);
  const double h2 = glm::dot(closest, closest);
  if (h2 > r2) return -1.0;
  // alpha (r2 - h2) is the discriminant; gamma / (-beta + sqrt) the stable smaller root
  const double gamma = glm::dot(d0, d0) - r2;
  const double t = gamma / (-beta + std::sqrt(alpha * (r2 - h2)));
  return t <= 1.0 ? t : -1.0;
}

}  // namespace graspsim::contact::sweep
