#pragma once
// Friction-cone god-object (Harwin & Melder 2002). The proxy x_p stays put while the device
// point x_d lies inside the cone of half-angle atan(mu) whose axis is the contact normal and whose
// apex is x_d; otherwise it slides to the cone's rim. With F = k (x_p - x_d) this gives
// |F_t| / F_n = |x_p - g| / d <= mu, = mu while sliding.
#include <glm/vec3.hpp>

#include "contact/material.hpp"

namespace graspsim::contact {

/// One step of the friction cone.
struct FrictionConeStep {
  glm::dvec3 target;  ///< where the proxy should go (x_p itself while stuck)
  bool slipping;      ///< the state after the step
};

/// proxy: x_p; goal: g, the frictionless goal (x_d projected onto the active constraints);
/// depth_m: d = |g - x_d| > 0. State machine: stuck -> slipping when theta > atan(mu_s),
/// slipping -> stuck when theta < h atan(mu_d) (h = hysteresis, 0.6 in CHAI3D); always slipping
/// if mu_d > mu_s. update_state = false keeps `slipping` (later passes of the same tick).
FrictionConeStep friction_cone_step(const glm::dvec3& proxy, const glm::dvec3& goal, double depth_m,
                                    const FrictionPair& friction, double hysteresis, bool slipping,
                                    bool update_state);

/// The part of a coupling force `force` a frictional contact passes to the device and to the body:
/// along the unit `normal` it only pushes (F_n >= 0: zero force when the sum would pull), across it
/// at most mu F_n (Coulomb). The spring alone keeps to this by the cone step above; the damper's
/// share can leave it (a device pulled away fast, a tangential velocity), and a surface neither
/// sticks to a finger that leaves nor holds beyond its friction.
glm::dvec3 limit_to_cone(const glm::dvec3& force, const glm::dvec3& normal, double mu);

/// What limit_to_cone takes off the tangential part of `force`: max(0, |F_t| - mu max(F_n, 0))
/// (N). Zero for a force inside the cone; the whole |F_t| for one that pulls.
double cone_excess(const glm::dvec3& force, const glm::dvec3& normal, double mu);

}  // namespace graspsim::contact
