#include "contact/soft_finger.hpp"

#include <cmath>
#include <numbers>

namespace graspsim::contact {

double torsion_gamma_m(const SoftFingerSettings& settings, double mu, double normal_force_n) {
  if (normal_force_n <= 0.0) return 0.0;
  const double a = settings.patch_exponent == 0.0
                       ? settings.patch_coefficient
                       : settings.patch_coefficient * std::pow(normal_force_n, settings.patch_exponent);
  const double shape = settings.pressure == PatchPressure::uniform ? 2.0 / 3.0 : 3.0 * std::numbers::pi / 16.0;
  return shape * mu * a;
}

TorsionStep torsion_step(double proxy_angle_rad, double relative_angle_rad, double max_torque_nm,
                         double stiffness_nm_per_rad) {
  if (stiffness_nm_per_rad <= 0.0) return {relative_angle_rad, 0.0, true};
  const double lag = relative_angle_rad - proxy_angle_rad;
  const double max_lag = max_torque_nm / stiffness_nm_per_rad;
  if (std::abs(lag) <= max_lag) return {proxy_angle_rad, -stiffness_nm_per_rad * lag, false};
  const double proxy = relative_angle_rad - std::copysign(max_lag, lag);
  return {proxy, stiffness_nm_per_rad * (proxy - relative_angle_rad), true};
}

}  // namespace graspsim::contact
