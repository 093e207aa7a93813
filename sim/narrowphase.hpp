#pragma once
// Narrowphase: the contact manifold of one pair of bodies (internal header).
#include <span>

#include "sim/contact_manifold.hpp"
#include "sim/model.hpp"

namespace graspsim::sim {

/// Buffers the narrowphase works in (views of StepScratch, sized at build time).
struct NarrowphaseBuffers {
  std::span<glm::dvec3> vertices;      ///< >= largest polytope
  std::span<glm::dvec3> face_normals;  ///< >= most faces
  std::span<glm::dvec3> edge_arcs;     ///< >= 3 x most edges
  std::span<glm::dvec3> clip_in, clip_out;  ///< >= 2 x largest face + 8
  std::span<std::uint32_t> clip_in_ids, clip_out_ids;
  std::span<ContactPoint> candidates;  ///< >= both of the above
};

/// Finds the contact points of bodies a and b (a < b) at poses pa and pb that are closer than
/// margin_m, reduced to at most 4 with persistent feature ids; the normal points from a to b.
/// Sets out.point_count = 0 when they are apart. Impulses are left zero.
void collide_bodies(const Body& a, const Pose& pa, const Body& b, const Pose& pb, double margin_m,
                    const NarrowphaseBuffers& buffers, ContactManifold& out);

// Pair functions, each with its normal from the first shape to the second, points in world.
// They append candidates (any number) and return the count; collide_bodies reduces to 4.
std::size_t collide_half_space(const Body& plane, const Pose& pp, const Body& other, const Pose& po, double margin,
                               const NarrowphaseBuffers& buf, glm::dvec3& normal);
std::size_t collide_sphere_sphere(const Body& a, const Pose& pa, const Body& b, const Pose& pb, double margin,
                                  const NarrowphaseBuffers& buf, glm::dvec3& normal);
std::size_t collide_sphere_capsule(const Body& a, const Pose& pa, const Body& b, const Pose& pb, double margin,
                                   const NarrowphaseBuffers& buf, glm::dvec3& normal);
std::size_t collide_capsule_capsule(const Body& a, const Pose& pa, const Body& b, const Pose& pb, double margin,
                                    const NarrowphaseBuffers& buf, glm::dvec3& normal);
/// Polytope (box or hull) first, sphere or capsule second.
std::size_t collide_polytope_round(const Body& a, const Pose& pa, const Body& b, const Pose& pb, double margin,
                                   const NarrowphaseBuffers& buf, glm::dvec3& normal);
/// Two polytopes: separating-axis test over faces and edge pairs with Gauss-map pruning,
/// then reference/incident face clipping (Gregorius 2013, 2015).
std::size_t collide_polytopes(const Body& a, const Pose& pa, const Body& b, const Pose& pb, double margin,
                              const NarrowphaseBuffers& buf, glm::dvec3& normal);

}  // namespace graspsim::sim
