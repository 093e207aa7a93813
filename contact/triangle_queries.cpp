#include "contact/triangle_queries.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "contact/sweep_roots.hpp"
#include "sim/closest_points.hpp"  // segment-segment (Ericson 5.1.9), shared with sim

namespace graspsim::contact {
namespace {

using sweep::first_contact;
using sweep::grazes;

// How far (relative to the largest coordinate) a closest point on an edge or vertex can lie off
// its exact place by rounding: a few ulps.
constexpr double kEdgeRounding = 16.0 * 2.220446049250313e-16;

}  // namespace

ClosestOnTriangle closest_point_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                            const glm::dvec3& c) {
  // Voronoi regions of the triangle, Ericson 5.1.5.
  const glm::dvec3 ab = b - a;
  const glm::dvec3 ac = c - a;
  const glm::dvec3 ap = p - a;
  const double d1 = glm::dot(ab, ap);
  const double d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, false};
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp);
  const double d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, false};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + ab * (d1 / (d1 - d3)), false};
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp);
  const double d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, false};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + ac * (d2 / (d2 - d6)), false};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return {b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), false};
  }
  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), true};
}

bool contact_normal(const glm::dvec3& p, const ClosestOnTriangle& closest, const glm::dvec3& a, const glm::dvec3& b,
                    const glm::dvec3& c, glm::dvec3& normal_out) {
  const glm::dvec3 away = p - closest.point;
  if (closest.on_face_interior) {
    // the exact face normal: better conditioned than a tiny difference vector
    const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
    const double side = glm::dot(away, n);
    if (side == 0.0) return false;
    normal_out = side > 0.0 ? n : -n;
    return true;
  }
  const double len = glm::length(away);
  if (!(len > 0.0)) return false;
  // On an edge or a vertex the closest point is rounded to about an ulp of the coordinates; a
  // point over the face whose difference vector leans off the face normal by no more than that
  // (a proxy resting on the diagonal of a flat quad, 1e-10 m above it: a 1e-7 rad tilt, and a
  // frictionless plate pushed sideways) gets the face normal, as its coplanar neighbour does.
  const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
  const double side = glm::dot(away, n);
  const double scale = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), std::abs(a.x), std::abs(a.y),
                                 std::abs(a.z), std::abs(b.x), std::abs(b.y), std::abs(b.z), std::abs(c.x),
                                 std::abs(c.y), std::abs(c.z)});
  if (side != 0.0 && glm::length(away - n * side) <= kEdgeRounding * scale) {
    normal_out = side > 0.0 ? n : -n;
    return true;
  }
  normal_out = away / len;
  return true;
}

double sweep_sphere_triangle(const glm::dvec3& start, const glm::dvec3& motion, double radius_m, const glm::dvec3& a,
                             const glm::dvec3& b, const glm::dvec3& c, double t_max) {
  const double r2 = radius_m * radius_m;
  const ClosestOnTriangle now = closest_point_on_triangle(start, a, b, c);
  const glm::dvec3 away = start - now.point;
  const double touching = radius_m + kSweepTouchSlack;
  if (glm::dot(away, away) <= touching * touching) {
    // already touching: the distance to a convex set is convex along a line, so the sign of
    // its derivative at t = 0 decides whether the motion ever gets closer. The direction is
    // the one the constraint uses (the exact face normal on the face: a 0.1 nm difference of
    // 5 cm coordinates is only good to 1e-7)
    glm::dvec3 n(0.0);
    if (!contact_normal(start, now, a, b, c, n)) return glm::dot(motion, motion) > 0.0 ? 0.0 : -1.0;
    return grazes(n, motion, 1.0) ? -1.0 : 0.0;
  }
  // The distance to a convex set is convex along the motion, so it stays above its tangent at
  // t = 0: if that line stays beyond the radius over [0, t_max] the sphere cannot touch by then
  // (most triangles near a sliding proxy are ruled out here, before the face, edge and vertex
  // roots; so are those a proxy dropping onto the surface would meet only after the first).
  // The margin keeps this from ruling out what the exact roots below would find.
  const double d0 = std::sqrt(glm::dot(away, away));
  const double slope = glm::dot(away, motion) / d0;
  const double margin = 1e-12 * (std::abs(start.x) + std::abs(start.y) + std::abs(start.z) + glm::length(motion) +
                                 glm::length(a - start) + radius_m);
  if (d0 + std::min(slope, 0.0) * t_max > radius_m + margin) return -1.0;
  double best = -1.0;
  const auto consider = [&best](double t) {
    if (t >= 0.0 && (best < 0.0 || t < best)) best = t;
  };

  // face: the sphere's leading point reaches the plane inside the triangle
  const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
  const double s0 = glm::dot(n, start - a);
  const double sm = glm::dot(n, motion);
  const double side = s0 >= 0.0 ? 1.0 : -1.0;
  if (side * sm < 0.0 && side * s0 >= radius_m) {
    const double t = (side * s0 - radius_m) / (-side * sm);
    if (t <= 1.0) {
      const glm::dvec3 touch = start + motion * t - n * (side * radius_m);
      // inside test by edge cross products (same sign as n)
      const bool inside = glm::dot(glm::cross(b - a, touch - a), n) >= 0.0 &&
                          glm::dot(glm::cross(c - b, touch - b), n) >= 0.0 &&
                          glm::dot(glm::cross(a - c, touch - c), n) >= 0.0;
      if (inside) consider(t);
    }
  }

  // edges: the infinite cylinder around each edge, then the contact must lie on the edge
  const glm::dvec3 verts[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    const glm::dvec3& p0 = verts[i];
    const glm::dvec3 e = verts[(i + 1) % 3] - p0;
    const double ee = glm::dot(e, e);
    const glm::dvec3 d0 = start - p0;
    const glm::dvec3 u = d0 - e * (glm::dot(d0, e) / ee);
    const glm::dvec3 w = motion - e * (glm::dot(motion, e) / ee);
    const double t = first_contact(u, w, r2);
    if (t >= 0.0) {
      const double s = glm::dot(start + motion * t - p0, e) / ee;
      if (s >= 0.0 && s <= 1.0) consider(t);
    }
  }

  // vertices
  for (const glm::dvec3& v : verts) {
    const glm::dvec3 d0 = start - v;
    consider(first_contact(d0, motion, r2));
  }
  // A first touch at which the motion is tangential (a sphere sliding in a plane reaching the
  // coplanar triangle next to it) is a graze, not a hit, by the same rule as a start that
  // touches: the distance is convex along the motion, so it sinks below the radius by at most
  // the approach rate at the touch times what is left of the motion. Taking it as a hit would
  // stop a slide at every edge between coplanar triangles.
  if (best > t_max) return -1.0;
  if (best > 0.0) {
    const glm::dvec3 at = start + motion * best;
    glm::dvec3 n(0.0);
    if (contact_normal(at, closest_point_on_triangle(at, a, b, c), a, b, c, n) && grazes(n, motion, 1.0 - best)) {
      return -1.0;
    }
  }
  return best;
}

double segment_triangle_distance(const glm::dvec3& p, const glm::dvec3& q, const glm::dvec3& a, const glm::dvec3& b,
                                 const glm::dvec3& c) {
  if (segment_triangle_intersection(p, q - p, a, b, c) >= 0.0) return 0.0;
  double best = point_triangle_distance(p, a, b, c);
  best = std::min(best, point_triangle_distance(q, a, b, c));
  const glm::dvec3 verts[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    double s = 0.0, t = 0.0;
    glm::dvec3 c1, c2;
    sim::closest_segment_segment(p, q, verts[i], verts[(i + 1) % 3], s, t, c1, c2);
    best = std::min(best, glm::length(c1 - c2));
  }
  return best;
}

double segment_triangle_intersection(const glm::dvec3& p, const glm::dvec3& d, const glm::dvec3& a,
                                     const glm::dvec3& b, const glm::dvec3& c) {
  // Where the segment crosses the triangle's plane, from the signed heights of its ends, then
  // whether that point is inside. The crossing is always a point of the segment: a segment lying
  // in the plane up to rounding (heights of either sign at the rounding level) gives a point
  // inside only if the segment really passes over the triangle. (Moller-Trumbore's determinant is
  // then rounding-sized, and its u, v came out as garbage that passed: 1.5 mm read as 0.) A
  // segment exactly in the plane is left to the edge distances.
  const glm::dvec3 n = glm::cross(b - a, c - a);
  const double s0 = glm::dot(n, p - a);
  const double s1 = glm::dot(n, p + d - a);
  if ((s0 > 0.0 && s1 > 0.0) || (s0 < 0.0 && s1 < 0.0) || s0 == s1) return -1.0;
  const double t = s0 / (s0 - s1);
  const glm::dvec3 x = p + d * t;
  const bool inside = glm::dot(glm::cross(b - a, x - a), n) >= 0.0 && glm::dot(glm::cross(c - b, x - b), n) >= 0.0 &&
                      glm::dot(glm::cross(a - c, x - c), n) >= 0.0;
  return inside ? t : -1.0;
}

}  // namespace graspsim::contact
