#include "contact/mesh.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

namespace graspsim::contact {

void validate_mesh(const TriangleMesh& mesh, std::string_view where) {
  const std::string place(where);
  if (mesh.vertices_m.empty() || mesh.triangles.empty()) {
    throw std::invalid_argument(place + ": the mesh has no triangles; give every body a surface mesh");
  }
  if (mesh.triangles.size() >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument(place + ": too many triangles for 32-bit primitive ids; split the mesh");
  }
  for (std::size_t i = 0; i < mesh.vertices_m.size(); ++i) {
    const glm::dvec3& v = mesh.vertices_m[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
      throw std::invalid_argument(place + ": vertex " + std::to_string(i) + " is not finite; fix the mesh");
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (std::uint32_t index : tri) {
      if (index >= mesh.vertices_m.size()) {
        throw std::invalid_argument(place + ": triangle " + std::to_string(t) + " indexes vertex " +
                                    std::to_string(index) + " of " + std::to_string(mesh.vertices_m.size()));
      }
    }
    const glm::dvec3 a = mesh.vertices_m[tri[0]];
    const glm::dvec3 n = glm::cross(mesh.vertices_m[tri[1]] - a, mesh.vertices_m[tri[2]] - a);
    if (!(glm::dot(n, n) > 0.0)) {
      throw std::invalid_argument(place + ": triangle " + std::to_string(t) +
                                  " has zero area; remove degenerate triangles");
    }
  }
}

}  // namespace graspsim::contact
