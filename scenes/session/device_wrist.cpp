// The palm driven by a second device; device_wrist.hpp says what and why.
#include "scenes/session/device_wrist.hpp"

#include <cmath>

#include <glm/geometric.hpp>

namespace graspsim::scenes {

glm::dquat rotation_of(const glm::dvec3& rotation_rad) {
  const double angle = glm::length(rotation_rad);
  if (!(angle > 0.0)) return {1.0, 0.0, 0.0, 0.0};
  const glm::dvec3 axis = rotation_rad / angle;
  const double s = std::sin(0.5 * angle);
  return {std::cos(0.5 * angle), s * axis.x, s * axis.y, s * axis.z};
}

}  // namespace graspsim::scenes
