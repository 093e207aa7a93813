#include "contact/cone_projection.hpp"

#include <glm/geometric.hpp>

namespace graspsim::contact {
namespace {

bool feasible(std::span<const glm::dvec3> normals, const glm::dvec3& z) {
  const double tol = 1e-12 * glm::length(z);
  for (const glm::dvec3& n : normals) {
    if (glm::dot(n, z) < -tol) return false;
  }
  return true;
}

}  // namespace

ConeProjection project_onto_cone(std::span<const glm::dvec3> normals, const glm::dvec3& y) {
  if (feasible(normals, y)) return {y, 0};
  ConeProjection best{glm::dvec3(0.0), 3};  // the apex is always feasible
  double best_d2 = glm::dot(y, y);
  const auto consider = [&](const glm::dvec3& z, int count) {
    const glm::dvec3 e = z - y;
    const double d2 = glm::dot(e, e);
    if ((d2 < best_d2 || (d2 == best_d2 && count < best.active_count)) && feasible(normals, z)) {
      best = {z, count};
      best_d2 = d2;
    }
  };
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const double s = glm::dot(normals[i], y);
    if (s < 0.0) consider(y - normals[i] * s, 1);
  }
  for (std::size_t i = 0; i < normals.size(); ++i) {
    for (std::size_t j = i + 1; j < normals.size(); ++j) {
      const glm::dvec3 l = glm::cross(normals[i], normals[j]);
      const double l2 = glm::dot(l, l);
      if (l2 < 1e-18) continue;  // parallel planes: the single-plane faces cover them
      consider(l * (glm::dot(y, l) / l2), 2);
    }
  }
  return best;
}

}  // namespace graspsim::contact
