// Narrowphase dispatch by shape kinds, and the reduction of a contact patch to 4 points.
#include <cmath>

#include "sim/math.hpp"
#include "sim/narrowphase.hpp"

namespace graspsim::sim {
namespace {

bool is_polytope(ShapeKind k) { return k == ShapeKind::box || k == ShapeKind::convex_hull; }

// Keeps the deepest point, the one farthest from it, the one making the largest triangle with
// those two, and the one farthest outside that triangle: the patch's area is kept and the
// deepest penetration is always resolved (the rule of Bullet and Jolt's manifold reduction).
// Near-ties (within rounding) go to the earlier candidate, so a resting patch keeps the same
// points, and their warm-start impulses, from step to step.
void reduce_to_four(std::span<ContactPoint> c, std::size_t count, const glm::dvec3& n, ContactManifold& out) {
  if (count <= 4) {
    for (std::size_t i = 0; i < count; ++i) out.points[i] = c[i];
    out.point_count = static_cast<std::uint32_t>(count);
    return;
  }
  const double tie = 1e-9;  // relative to the patch size
  double size = 0.0;
  for (std::size_t i = 1; i < count; ++i) size = std::max(size, glm::length(c[i].position_m - c[0].position_m));
  std::size_t i0 = 0;
  for (std::size_t i = 1; i < count; ++i)
    if (c[i].separation_m < c[i0].separation_m - tie * size) i0 = i;
  auto planar = [&](const glm::dvec3& d) { return d - glm::dot(d, n) * n; };
  std::size_t i1 = i0;
  double best = -1.0;
  for (std::size_t i = 0; i < count; ++i) {
    const glm::dvec3 d = planar(c[i].position_m - c[i0].position_m);
    const double d2 = glm::dot(d, d);
    if (d2 > best + tie * size * size) best = d2, i1 = i;
  }
  std::size_t i2 = i0;
  best = -1.0;
  for (std::size_t i = 0; i < count; ++i) {
    const double area = std::abs(glm::dot(glm::cross(c[i1].position_m - c[i0].position_m, c[i].position_m - c[i0].position_m), n));
    if (area > best + tie * size * size) best = area, i2 = i;
  }
  if (i2 == i0 || i2 == i1) {  // all on one line: its two ends carry the patch
    out.points[0] = c[i0];
    out.points[1] = c[i1];
    out.point_count = 2;
    return;
  }
  // orient the triangle counter-clockwise about n so "outside an edge" has one sign
  if (glm::dot(glm::cross(c[i1].position_m - c[i0].position_m, c[i2].position_m - c[i0].position_m), n) < 0.0)
    std::swap(i1, i2);
  const std::size_t tri[3] = {i0, i1, i2};
  std::size_t i3 = i0;
  best = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    for (int e = 0; e < 3; ++e) {
      const glm::dvec3& p = c[tri[e]].position_m;
      const glm::dvec3& q = c[tri[(e + 1) % 3]].position_m;
      const double outside = -glm::dot(glm::cross(q - p, c[i].position_m - p), n);
      if (outside > best + tie * size * size) best = outside, i3 = i;
    }
  }
  out.points[0] = c[i0];
  out.points[1] = c[i1];
  out.points[2] = c[i2];
  out.point_count = 3;
  if (i3 != i0 && i3 != i1 && i3 != i2) out.points[out.point_count++] = c[i3];
}

}  // namespace

void collide_bodies(const Body& a, const Pose& pa, const Body& b, const Pose& pb, double margin,
                    const NarrowphaseBuffers& buf, ContactManifold& out) {
  out.point_count = 0;
  glm::dvec3 normal(0.0, 0.0, 1.0);
  std::size_t count = 0;
  bool flip = false;
  const ShapeKind ka = a.kind, kb = b.kind;
  if (ka == ShapeKind::half_space) {
    count = collide_half_space(a, pa, b, pb, margin, buf, normal);
  } else if (kb == ShapeKind::half_space) {
    count = collide_half_space(b, pb, a, pa, margin, buf, normal), flip = true;
  } else if (is_polytope(ka) && is_polytope(kb)) {
    count = collide_polytopes(a, pa, b, pb, margin, buf, normal);
  } else if (is_polytope(ka)) {
    count = collide_polytope_round(a, pa, b, pb, margin, buf, normal);
  } else if (is_polytope(kb)) {
    count = collide_polytope_round(b, pb, a, pa, margin, buf, normal), flip = true;
  } else if (ka == ShapeKind::sphere && kb == ShapeKind::sphere) {
    count = collide_sphere_sphere(a, pa, b, pb, margin, buf, normal);
  } else if (ka == ShapeKind::sphere) {
    count = collide_sphere_capsule(a, pa, b, pb, margin, buf, normal);
  } else if (kb == ShapeKind::sphere) {
    count = collide_sphere_capsule(b, pb, a, pa, margin, buf, normal), flip = true;
  } else {
    count = collide_capsule_capsule(a, pa, b, pb, margin, buf, normal);
  }
  if (count == 0) return;
  out.normal = flip ? -normal : normal;
  reduce_to_four(buf.candidates, count, out.normal, out);
}

}  // namespace graspsim::sim
