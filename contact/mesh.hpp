#pragma once
// A triangle mesh in its body's frame (the centre-of-mass frame), double precision. Concave and
// open meshes are allowed: haptic contact uses the real surface, dynamics the hull.
#include <string_view>

#include "sim/types.hpp"

namespace graspsim::contact {

/// sim's mesh type: vertices_m and triangles indexing them, in the body (centre-of-mass) frame.
using TriangleMesh = sim::TriangleMesh;

/// Throws std::invalid_argument naming `where` if the mesh is empty, has an index out of range,
/// a non-finite vertex, a degenerate (zero-area) triangle, or more triangles than Embree's 32-bit
/// primitive ids allow.
void validate_mesh(const TriangleMesh& mesh, std::string_view where);

/// Whether the mesh is a closed, consistently oriented surface: every edge shared by exactly two
/// triangles, once in each direction, vertices at the same position counting as one (meshes
/// often repeat them per face, for normals or texture seams). Only such a mesh has an inside.
bool closed_surface(const TriangleMesh& mesh);

/// Whether the mesh bounds a convex body: closed, connected, every edge convex or flat (within
/// 1e-9 of the mesh's size). No proxy can rest in a concave crease of such a mesh.
bool convex_surface(const TriangleMesh& mesh);

}  // namespace graspsim::contact
