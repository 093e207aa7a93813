#pragma once
// Collision geometry of the whole hand (issue 24, first part): one capsule per skinned segment
// (each phalanx, each metacarpal, the palm), fitted once at load to the skin it stands for and
// carried by its bone as the skin is. A capsule is the set of points within radius_m of the
// segment [a_m, b_m]; its distance to a point is |x - closest point of the segment| - r, so the
// fit's error over a vertex is |dist(v, [a, b]) - r|, and the fit minimises the largest such
// error over the vertices the segment carries (a minimax fit, reported per segment).
//
// Which vertices a segment carries: those whose largest skinning weight is the segment's slot
// (hand_mesh.hpp), at the mesh's rest posture. The segment's frame is its bone frame
// (bone_poses(); the palm's is the palm frame), so the fitted capsule follows the bone rigidly.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "avatar/hand_mesh.hpp"

namespace graspsim::avatar {

/// One segment's capsule in its bone frame, and how well it stands for its skin.
struct SegmentCapsule {
  bool present = false;      ///< false for a slot no vertex is carried by (the thumb's mp)
  glm::dvec3 a_m{0.0};       ///< segment ends, bone frame (m)
  glm::dvec3 b_m{0.0};
  double radius_m = 0.0;
  std::size_t vertex_count = 0;  ///< vertices the fit was measured over
  double max_error_m = 0.0;      ///< max over them of |dist(v, [a, b]) - r|
  double rms_error_m = 0.0;
};

/// The hand's capsules, one per skinning slot (kSkinSlots: bone_slot() order, then the palm).
struct HandCollision {
  std::array<SegmentCapsule, kSkinSlots> segments;
};

/// The vertices each segment carries (those whose heaviest weight is its slot), at rest, in the
/// segment's frame; kSkinSlots lists (allocates).
std::array<std::vector<glm::dvec3>, kSkinSlots> segment_points(const HandMesh& mesh);

/// Fits every segment's capsule to `mesh` (once, at load; allocates).
HandCollision fit_hand_collision(const HandMesh& mesh);

/// A segment's name for reports: "thumb.pp", "index.mc", ..., "palm".
std::string segment_name(int slot);

/// A capsule in the world.
struct WorldCapsule {
  glm::dvec3 a_m{0.0}, b_m{0.0};
  double radius_m = 0.0;
};

/// The capsules at posture q with the palm frame at `wrist` in the world (absent slots get
/// radius 0 and both ends at the palm origin). Allocates nothing.
void world_capsules(const HandCollision& collision, const Skeleton& skeleton, const JointVector& q, const Pose& wrist,
                    std::array<WorldCapsule, kSkinSlots>& out);

/// Signed distance from x to the capsule's surface (m; negative inside).
double capsule_distance(const glm::dvec3& a, const glm::dvec3& b, double radius, const glm::dvec3& x);

}  // namespace graspsim::avatar
