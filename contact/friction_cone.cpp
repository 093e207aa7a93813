#include "contact/friction_cone.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace graspsim::contact {

FrictionConeStep friction_cone_step(const glm::dvec3& proxy, const glm::dvec3& goal, double depth_m,
                                    const FrictionPair& friction, double hysteresis, bool slipping,
                                    bool update_state) {
  const double mu_s = friction.static_friction;
  const double mu_d = friction.dynamic_friction;
  const glm::dvec3 offset = proxy - goal;
  const double r = glm::length(offset);
  if (update_state) {
    // theta = angle between the normal and x_p - x_d, so tan(theta) = r / d
    const double theta = std::atan2(r, depth_m);
    if (mu_d > mu_s) {
      slipping = true;
    } else if (slipping) {
      slipping = !(theta < hysteresis * std::atan(mu_d));
    } else {
      slipping = theta > std::atan(mu_s);
    }
  }
  const double mu = slipping ? mu_d : mu_s;
  const double rim = mu * depth_m;  // R = mu d
  if (r > rim) return {goal + offset * (rim / r), slipping};
  return {proxy, slipping};
}

glm::dvec3 limit_to_cone(const glm::dvec3& force, const glm::dvec3& normal, double mu) {
  const double f_n = glm::dot(force, normal);
  if (!(f_n > 0.0)) return glm::dvec3(0.0);
  const glm::dvec3 f_t = force - normal * f_n;
  const double t = glm::length(f_t);
  const double limit = mu * f_n;
  return t <= limit ? force : normal * f_n + f_t * (limit / t);
}

double cone_excess(const glm::dvec3& force, const glm::dvec3& normal, double mu) {
  const double f_n = glm::dot(force, normal);
  const double t = glm::length(force - normal * f_n);
  return std::max(0.0, t - mu * std::max(f_n, 0.0));
}

}  // namespace graspsim::contact
