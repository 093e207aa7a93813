#pragma once
// Closed triangle meshes of simple shapes, outward-facing, in their own centred frame: for
// tests, benchmarks and scenes that need a surface of a given size and triangle count, and the
// round primitives' surfaces tessellated for a stated radial error (the meshes contact keeps for
// sim's spheres and capsules, which it feels on their exact surfaces, round_surface.hpp).
#include <glm/vec3.hpp>

#include "contact/mesh.hpp"

namespace graspsim::contact {

/// A box with the given half extents, each face split into n x n squares (12 n^2 triangles).
TriangleMesh box_mesh(const glm::dvec3& half_extents_m, int subdivisions = 1);

/// A latitude-longitude sphere with `rings` bands and `segments` around (2 segments (rings - 1)
/// triangles), vertices exactly on the sphere.
TriangleMesh sphere_mesh(double radius_m, int rings, int segments);

/// The sphere of radius_m about the origin, as a geodesic icosphere (each icosahedron face cut
/// into n^2 triangles) whose radial error is at most max_radial_error_m: the smallest n that
/// meets it, the vertices pushed out so that the facets straddle the true surface (vertices
/// outside, facet centres inside, each by at most the error). Throws std::invalid_argument if the
/// error is not positive or would need more than 5 million triangles.
TriangleMesh sphere_surface_mesh(double radius_m, double max_radial_error_m);

/// The capsule along z (the segment z in [-half_height_m, half_height_m] swept by radius_m), as
/// latitude-longitude hemispheres joined by the cylinder, tessellated and pushed out as
/// sphere_surface_mesh is for the same error bound.
TriangleMesh capsule_surface_mesh(double radius_m, double half_height_m, double max_radial_error_m);

/// How far the mesh strays from the round surface of radius_m about the segment z in
/// [-half_height_m, half_height_m] (a point for 0): the largest |distance to the segment -
/// radius_m| over every point of every triangle.
double radial_error_m(const TriangleMesh& mesh, double radius_m, double half_height_m);

}  // namespace graspsim::contact
