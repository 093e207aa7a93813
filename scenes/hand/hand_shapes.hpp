#pragma once
// The hand's collision shapes (issue 24): one per skinned segment, each within a stated distance
// of the skin it stands for, measured over the vertices the segment carries. A capsule
// (avatar/hand_collision.hpp: a minimax fit) where it is within the tolerance, since a capsule
// is the cheapest shape to collide; else CGAL's convex hulls of the segment's vertices (through
// sim's model builder, as every hull in graspsim): one hull, or where the skin is concave (the
// webs between the fingers, the hollow of the palm) a union of hulls of parts of the vertices,
// split in halves across the best axis until each part is within 80 % of the tolerance (at most
// kMaxHullParts). A vertex's error is its depth below the surface of the deepest part holding
// it (0 on a hull; the union's surface is at least that far out).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "avatar/hand_collision.hpp"
#include "sim/shape.hpp"
#include "sim/types.hpp"

namespace graspsim::scenes {

enum class SegmentShapeKind { none, capsule, hull };

/// One segment's shape, in the segment's (bone) frame.
struct SegmentShape {
  SegmentShapeKind kind = SegmentShapeKind::none;
  avatar::SegmentCapsule capsule;  ///< the capsule's fit, also where a hull was chosen (its error is reported)
  std::vector<sim::ConvexPolytope> hulls;  ///< kind hull: the parts, in the segment's frame
  std::size_t vertex_count = 0;
  double max_error_m = 0.0;  ///< of the chosen shape, over the segment's vertices
  double rms_error_m = 0.0;
};

struct HandShapes {
  std::array<SegmentShape, avatar::kSkinSlots> segments;
};

/// Most hull parts of one segment.
inline constexpr int kMaxHullParts = 8;

/// The default tolerance: 2 mm, the bound on the distance from a segment to its skin.
inline constexpr double kSegmentToleranceM = 0.002;

/// Fits every segment of `mesh` (once, at load; allocates). Throws std::invalid_argument naming
/// the segment when its vertices span no volume and no capsule fits within the tolerance.
HandShapes fit_hand_shapes(const avatar::HandMesh& mesh, double tolerance_m = kSegmentToleranceM);

/// The depth of x below the polytope's surface (m; negative outside, by the nearest face plane).
double depth_inside(const sim::ConvexPolytope& hull, const glm::dvec3& x);

}  // namespace graspsim::scenes
