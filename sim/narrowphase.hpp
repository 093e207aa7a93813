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
  std::span<glm::dvec3> edge_arcs;     ///< >= most edges
  std::span<glm::dvec3> clip_in, clip_out;  ///< >= 2 x largest face + 8
  std::span<std::uint32_t> clip_in_ids, clip_out_ids;
  std::span<ContactPoint> candidates;  ///< >= both of the above
  std::span<double> face_sides;        ///< >= most faces
};

/// One convex shape as the pair functions see it: a body's own shape, or one part of a
/// compound (then kind is convex_hull; never compound).
struct ConvexShape {
  ShapeKind kind = ShapeKind::sphere;
  const ConvexPolytope* polytope = nullptr;  ///< box, hull or part
  double radius_m = 0.0;                     ///< sphere, capsule
  double half_height_m = 0.0;                ///< capsule
};

/// The shape of a body that is not a compound.
ConvexShape shape_of(const Body& body);
/// Part k of a compound body.
ConvexShape part_of(const Body& body, std::size_t k);

/// Finds the contact points of shapes a and b (of bodies a < b) at poses pa and pb (their
/// bodies' poses) that are closer than margin_m, reduced to at most 4 with persistent feature
/// ids; the normal points from a to b. Sets out.point_count = 0 when they are apart.
/// Impulses are left zero. `previous` (or nullptr) is the pair's manifold of the last step,
/// whose first point the reduction keeps first while it is nearly the deepest.
void collide_shapes(const ConvexShape& a, const Pose& pa, const ConvexShape& b, const Pose& pb, double margin_m,
                    const NarrowphaseBuffers& buffers, const ContactManifold* previous, ContactManifold& out);
/// collide_shapes for two bodies that are not compounds (a compound collides part by part).
void collide_bodies(const Body& a, const Pose& pa, const Body& b, const Pose& pb, double margin_m,
                    const NarrowphaseBuffers& buffers, ContactManifold& out);

// Pair functions, each with its normal from the first shape to the second, points in world.
// They append candidates (any number) and return the count; collide_bodies reduces to 4.
std::size_t collide_half_space(const ConvexShape& plane, const Pose& pp, const ConvexShape& other, const Pose& po, double margin,
                               const NarrowphaseBuffers& buf, glm::dvec3& normal);
std::size_t collide_sphere_sphere(const ConvexShape& a, const Pose& pa, const ConvexShape& b, const Pose& pb, double margin,
                                  const NarrowphaseBuffers& buf, glm::dvec3& normal);
std::size_t collide_sphere_capsule(const ConvexShape& a, const Pose& pa, const ConvexShape& b, const Pose& pb, double margin,
                                   const NarrowphaseBuffers& buf, glm::dvec3& normal);
std::size_t collide_capsule_capsule(const ConvexShape& a, const Pose& pa, const ConvexShape& b, const Pose& pb, double margin,
                                    const NarrowphaseBuffers& buf, glm::dvec3& normal);
/// Polytope (box or hull) first, sphere or capsule second.
std::size_t collide_polytope_round(const ConvexShape& a, const Pose& pa, const ConvexShape& b, const Pose& pb, double margin,
                                   const NarrowphaseBuffers& buf, glm::dvec3& normal);
/// Two polytopes: separating-axis test over faces and edge pairs with Gauss-map pruning,
/// then reference/incident face clipping (Gregorius 2013, 2015).
std::size_t collide_polytopes(const ConvexShape& a, const Pose& pa, const ConvexShape& b, const Pose& pb, double margin,
                              const NarrowphaseBuffers& buf, glm::dvec3& normal);

}  // namespace graspsim::sim
