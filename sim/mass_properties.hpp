#pragma once
// Exact volume, centre of mass and inertia tensor of every shape (internal header).
#include <cstddef>
#include <vector>

#include <glm/mat3x3.hpp>

#include "sim/types.hpp"

namespace graspsim::sim {

/// Mass properties at unit density, in the shape frame.
struct MassProperties {
  double volume_m3 = 0.0;
  glm::dvec3 center_m{0.0};
  glm::dmat3 inertia_about_center{0.0};  ///< per unit density (m^5)
};

MassProperties sphere_mass_properties(double radius_m);
MassProperties box_mass_properties(const glm::dvec3& half_extents_m);
/// Cylinder plus two hemispherical caps (parallel-axis theorem for the caps).
MassProperties capsule_mass_properties(double radius_m, double half_height_m);
/// Closed, outward-oriented triangle mesh by the divergence theorem: a sum of signed
/// tetrahedra (Mirtich 1996; covariance form of Blow & Binstock 2004).
MassProperties mesh_mass_properties(const TriangleMesh& mesh);

/// Most polygon clips union_mass_properties does (a few seconds of work): overlapping parts
/// multiply the slices, so the work is not bounded by the number of parts alone.
inline constexpr std::size_t kMaxUnionClips = 4'000'000;
/// The union of closed convex meshes, each overlap counted once (compound_mass.cpp). Throws
/// std::invalid_argument naming kMaxUnionClips when the overlaps need more work than that.
MassProperties union_mass_properties(const std::vector<TriangleMesh>& convex_parts);

/// Eigen-decomposition of a symmetric inertia tensor by cyclic Jacobi rotations:
/// inertia = R diag(principal) R^T with R = mat3_cast(rotation), a proper rotation.
void principal_axes(const glm::dmat3& inertia, glm::dvec3& principal_out, glm::dquat& rotation_out);

}  // namespace graspsim::sim
