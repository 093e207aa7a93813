#include "contact/soft_finger.hpp"

#include <algorithm>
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

TorsionStep torsion_step(double proxy_angle_rad, double relative_angle_rad, double max_torque_n_m,
                         double stiffness_n_m_per_rad) {
  if (stiffness_n_m_per_rad <= 0.0) return {relative_angle_rad, 0.0, true};
  const double lag = relative_angle_rad - proxy_angle_rad;
  const double max_lag = max_torque_n_m / stiffness_n_m_per_rad;
  if (std::abs(lag) <= max_lag) return {proxy_angle_rad, -stiffness_n_m_per_rad * lag, false};
  const double proxy = relative_angle_rad - std::copysign(max_lag, lag);
  return {proxy, stiffness_n_m_per_rad * (proxy - relative_angle_rad), true};
}

double twist_about(glm::dquat q, const glm::dvec3& n) {
  if (q.w < 0.0) q = -q;
  return 2.0 * std::atan2(q.x * n.x + q.y * n.y + q.z * n.z, q.w);
}

double torsion_limit_n_m(const SoftFingerSettings& settings, const FrictionPair& friction, const TorsionContact& c) {
  const double mu = c.torsion_slipping ? friction.dynamic_friction : friction.static_friction;
  double tau_max = torsion_gamma_m(settings, mu, c.normal_force_n) * c.normal_force_n;
  // the limit curve's f_t,max is the linear contact's cone
  const double mu_t = c.slipping ? friction.dynamic_friction : friction.static_friction;
  if (settings.limit_curve && mu_t > 0.0) {
    const double ratio = std::min(1.0, c.cone_offset_m / (mu_t * c.depth_m));
    tau_max *= std::sqrt(1.0 - ratio * ratio);
  }
  return tau_max;
}

TorsionTorque torsion_torque(const SoftFingerSettings& settings, const TorsionTwist& twist) {
  const double max_torque_n_m = twist.max_torque_n_m, twist_rate_rad_per_s = twist.twist_rate_rad_per_s;
  const double last_twist_rate_rad_per_s = twist.last_twist_rate_rad_per_s;
  const TorsionStep ts =
      torsion_step(twist.proxy_angle_rad, twist.relative_angle_rad, max_torque_n_m, settings.torsional_stiffness_n_m_per_rad);
  if (ts.slipping) return {ts.proxy_angle_rad, ts.torque_n_m, true};
  // damping while stuck, and the whole never beyond tau_max. Where the limit cuts the damper's
  // share, the proxy angle gives way by that much, so that the spring never stores what friction
  // could not pass: the damping stays passive through the clamp (cut from the torque alone, it
  // vanished near the limit and the spring overshot, and a step at 0.9 of the limit slipped for
  // good once mu_d < 0.9 mu_s). Giving way is a slip (mu_d from the next tick) only while the
  // twist is not being brought to rest; a transient that the static limit is stopping stays stuck.
  const double torque = ts.torque_n_m - settings.torsional_damping_n_m_s_per_rad * twist_rate_rad_per_s;
  if (std::abs(torque) <= max_torque_n_m) return {ts.proxy_angle_rad, torque, false};
  const double passed = std::copysign(max_torque_n_m, torque);
  // the spring's torque is k_r (theta_p - theta_rel): theta_p moves by (passed - torque) / k_r
  const double proxy = ts.proxy_angle_rad + (passed - torque) / settings.torsional_stiffness_n_m_per_rad;
  const bool not_stopping = twist_rate_rad_per_s * last_twist_rate_rad_per_s > 0.0 &&
                            std::abs(twist_rate_rad_per_s) >= std::abs(last_twist_rate_rad_per_s);
  return {proxy, passed, not_stopping};
}

}  // namespace graspsim::contact
