// The hand's collision shapes (hand_shapes.hpp).
#include "scenes/hand/hand_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "sim/model.hpp"

namespace graspsim::scenes {
namespace {

constexpr double kHullTargetFraction = 0.8;

// CGAL's hull of the points, through sim's model builder (a static body, so that no mass is
// asked for), brought back from the body's frame into the segment's.
sim::ConvexPolytope hull_of(const std::vector<glm::dvec3>& points, int slot) {
  sim::ModelBuilder builder;
  sim::BodySettings body;
  body.name = "hand segment " + avatar::segment_name(slot);
  body.motion = sim::MotionType::static_body;
  body.shape = sim::ConvexHullSettings{points};
  const sim::Model model = [&] {
    builder.add_body(body);
    return builder.build();
  }();
  const sim::Body& b = model.body(0);
  sim::ConvexPolytope hull = b.polytope;
  // x_body = shape_in_body x_segment: the polytope's vertices and planes back by its inverse
  const glm::dquat back = glm::conjugate(b.shape_in_body.orientation);
  for (glm::dvec3& v : hull.vertices_m) v = back * (v - b.shape_in_body.position_m);
  hull.interior_m = back * (hull.interior_m - b.shape_in_body.position_m);
  for (sim::ConvexPolytope::Face& f : hull.faces) {
    const glm::dvec3 n = back * f.normal;
    f.offset_m -= glm::dot(f.normal, b.shape_in_body.position_m);
    f.normal = n;
  }
  return hull;
}

// The deepest any point lies below the surface of a part holding it; outside every part, its
// distance to the nearest (so a point the parts miss counts too).
double union_error(const std::vector<sim::ConvexPolytope>& parts, const glm::dvec3& x) {
  double deepest = -std::numeric_limits<double>::infinity();
  for (const sim::ConvexPolytope& h : parts) deepest = std::max(deepest, depth_inside(h, x));
  return std::abs(deepest);
}

// Splits the points in halves across `axis` (at the median), each half taking the points within
// `overlap_m` of the cut too, so that the parts' hulls meet without a gap.
void split(const std::vector<glm::dvec3>& points, int axis, double overlap_m, std::vector<glm::dvec3>& lo, std::vector<glm::dvec3>& hi) {
  std::vector<double> along;
  along.reserve(points.size());
  for (const glm::dvec3& p : points) along.push_back(p[axis]);
  std::nth_element(along.begin(), along.begin() + static_cast<std::ptrdiff_t>(along.size() / 2), along.end());
  const double cut = along[along.size() / 2];
  for (const glm::dvec3& p : points) {
    if (p[axis] <= cut + overlap_m) lo.push_back(p);
    if (p[axis] >= cut - overlap_m) hi.push_back(p);
  }
}

double worst_depth(const sim::ConvexPolytope& hull, const std::vector<glm::dvec3>& points) {
  double worst = 0.0;
  for (const glm::dvec3& x : points) worst = std::max(worst, std::abs(depth_inside(hull, x)));
  return worst;
}

// Hulls of the points, split while a part errs by more than the tolerance over its own points:
// across whichever of the three axes leaves the halves' hulls the smaller error (a hollow, as the
// palm's, is cut only across the axis it lies along).
void fit_parts(const std::vector<glm::dvec3>& points, int slot, double tolerance_m, int budget,
               std::vector<sim::ConvexPolytope>& out) {
  sim::ConvexPolytope whole = hull_of(points, slot);
  if (worst_depth(whole, points) <= tolerance_m || budget < 2) {
    out.push_back(std::move(whole));
    return;
  }
  double best = std::numeric_limits<double>::infinity();
  std::vector<glm::dvec3> best_lo, best_hi;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<glm::dvec3> lo, hi;
    split(points, axis, tolerance_m, lo, hi);
    if (lo.size() < 8 || hi.size() < 8 || lo.size() == points.size() || hi.size() == points.size()) continue;
    const double e = std::max(worst_depth(hull_of(lo, slot), lo), worst_depth(hull_of(hi, slot), hi));
    if (e < best) {
      best = e;
      best_lo = std::move(lo);
      best_hi = std::move(hi);
    }
  }
  if (best_lo.empty()) {
    out.push_back(std::move(whole));
    return;
  }
  fit_parts(best_lo, slot, tolerance_m, budget / 2, out);
  fit_parts(best_hi, slot, tolerance_m, budget - budget / 2, out);
}

}  // namespace

double depth_inside(const sim::ConvexPolytope& hull, const glm::dvec3& x) {
  double depth = std::numeric_limits<double>::infinity();
  for (const sim::ConvexPolytope::Face& f : hull.faces) depth = std::min(depth, f.offset_m - glm::dot(f.normal, x));
  return depth;
}

HandShapes fit_hand_shapes(const avatar::HandMesh& mesh, double tolerance_m) {
  const auto points = avatar::segment_points(mesh);
  const avatar::HandCollision capsules = avatar::fit_hand_collision(mesh);
  HandShapes out;
  for (int s = 0; s < avatar::kSkinSlots; ++s) {
    const auto& p = points[static_cast<std::size_t>(s)];
    SegmentShape& shape = out.segments[static_cast<std::size_t>(s)];
    shape.capsule = capsules.segments[static_cast<std::size_t>(s)];
    shape.vertex_count = p.size();
    if (!shape.capsule.present) continue;
    if (shape.capsule.max_error_m <= tolerance_m) {
      shape.kind = SegmentShapeKind::capsule;
      shape.max_error_m = shape.capsule.max_error_m;
      shape.rms_error_m = shape.capsule.rms_error_m;
      continue;
    }
    try {
      // hulls are split to 80 % of the tolerance, so that no segment sits on the bound by rounding
      fit_parts(p, s, kHullTargetFraction * tolerance_m, kMaxHullParts, shape.hulls);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("hand segment " + avatar::segment_name(s) + ": no capsule within " +
                                  std::to_string(tolerance_m * 1e3) + " mm and no hull (" + e.what() + ")");
    }
    shape.kind = SegmentShapeKind::hull;
    double worst = 0.0, sum2 = 0.0;
    for (const glm::dvec3& x : p) {
      const double d = union_error(shape.hulls, x);
      worst = std::max(worst, d);
      sum2 += d * d;
    }
    shape.max_error_m = worst;
    shape.rms_error_m = std::sqrt(sum2 / static_cast<double>(p.size()));
  }
  return out;
}

}  // namespace graspsim::scenes
