#pragma once
// Closest-point routines on points, segments and convex polygons (Ericson 2005, "Real-Time
// Collision Detection", 5.1). Internal header.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "sim/types.hpp"

namespace graspsim::sim {

/// Parameter t in [0, 1] of the point of segment ab closest to p.
inline double closest_on_segment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  if (len2 <= 0.0) return 0.0;
  return std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0);
}

/// Closest points c1 = p1 + s (q1 - p1) and c2 = p2 + t (q2 - p2) of two segments.
inline void closest_segment_segment(const glm::dvec3& p1, const glm::dvec3& q1, const glm::dvec3& p2,
                                    const glm::dvec3& q2, double& s, double& t, glm::dvec3& c1, glm::dvec3& c2) {
  const glm::dvec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  const double eps = 1e-30;
  if (a <= eps && e <= eps) {
    s = t = 0.0;
  } else if (a <= eps) {
    s = 0.0;
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = glm::dot(d1, r);
    if (e <= eps) {
      t = 0.0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = glm::dot(d1, d2);
      const double denom = a * e - b * b;
      // parallel segments: any s works; take 0 and let the clamps below settle t
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + s * d1;
  c2 = p2 + t * d2;
}

/// Closest point to p on a convex polygon (vertices counter-clockwise about unit normal n).
template <class VertexAt>
glm::dvec3 closest_on_polygon(const glm::dvec3& p, const glm::dvec3& n, double offset, std::uint32_t count,
                              VertexAt vertex) {
  const glm::dvec3 y = p - (glm::dot(n, p) - offset) * n;  // projection on the plane
  bool inside = true;
  for (std::uint32_t k = 0; k < count && inside; ++k) {
    const glm::dvec3 a = vertex(k), b = vertex((k + 1) % count);
    if (glm::dot(glm::cross(b - a, y - a), n) < 0.0) inside = false;
  }
  if (inside) return y;
  glm::dvec3 best = vertex(0);
  double best_d2 = INFINITY;
  for (std::uint32_t k = 0; k < count; ++k) {
    const glm::dvec3 a = vertex(k), b = vertex((k + 1) % count);
    const glm::dvec3 q = a + closest_on_segment(p, a, b) * (b - a);
    const double d2 = glm::dot(q - p, q - p);
    if (d2 < best_d2) best_d2 = d2, best = q;
  }
  return best;
}

}  // namespace graspsim::sim
