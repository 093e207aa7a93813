#pragma once
// A triangle mesh in its body's frame (the centre-of-mass frame), double precision. Concave and
// open meshes are allowed: haptic contact uses the real surface, dynamics the hull.
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace graspsim::contact {

/// Triangle soup with shared vertices; triangles index `vertices_m`.
struct TriangleMesh {
  std::vector<glm::dvec3> vertices_m;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// Throws std::invalid_argument naming `where` if the mesh is empty, has an index out of range,
/// a non-finite vertex, a degenerate (zero-area) triangle, or more triangles than Embree's 32-bit
/// primitive ids allow.
void validate_mesh(const TriangleMesh& mesh, std::string_view where);

}  // namespace graspsim::contact
