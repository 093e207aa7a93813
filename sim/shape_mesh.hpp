#pragma once
// Triangle meshes of the primitive shapes and the polytope built from a convex mesh
// (internal header).
#include <string>

#include "sim/shape.hpp"
#include "sim/types.hpp"

namespace graspsim::sim {

TriangleMesh box_mesh(const glm::dvec3& half_extents_m);
/// Icosphere subdivided `subdivisions` times (20 * 4^n triangles).
TriangleMesh sphere_mesh(double radius_m, int subdivisions = 2);
/// Capsule along z: `segments` around, `rings` per hemisphere.
TriangleMesh capsule_mesh(double radius_m, double half_height_m, int segments = 16, int rings = 4);
/// Square of the given half size on z = 0, facing +z.
TriangleMesh half_space_mesh(double half_size_m);

/// Merges coplanar triangles of a closed convex mesh into polygon faces and lists the edges
/// between faces.
ConvexPolytope polytope_from_convex_mesh(const TriangleMesh& mesh);

/// CGAL's 3D convex hull of the points (the only CGAL user; convex_hull_cgal.cpp). Throws
/// std::invalid_argument naming `where` for NaN input or points that span no volume.
TriangleMesh convex_hull_mesh(const std::vector<glm::dvec3>& points_m, const std::string& where);

}  // namespace graspsim::sim
