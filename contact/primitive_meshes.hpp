#pragma once
// Closed triangle meshes of simple shapes, outward-facing, in their own centred frame: for
// tests, benchmarks and scenes that need a surface of a given size and triangle count.
#include <glm/vec3.hpp>

#include "contact/mesh.hpp"

namespace graspsim::contact {

/// A box with the given half extents, each face split into n x n squares (12 n^2 triangles).
TriangleMesh box_mesh(const glm::dvec3& half_extents_m, int subdivisions = 1);

/// A latitude-longitude sphere with `rings` bands and `segments` around (2 segments (rings - 1)
/// triangles), vertices exactly on the sphere.
TriangleMesh sphere_mesh(double radius_m, int rings, int segments);

}  // namespace graspsim::contact
