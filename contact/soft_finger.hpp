#pragma once
// Soft-finger torsional friction (Barbagli, Frisoli, Salisbury & Bergamasco 2004): a contact
// resists rotation about its normal with |tau_n| <= gamma f_n, gamma = (2/3) mu a for a uniform
// pressure over a patch of radius a, (3 pi / 16) mu a for a Hertzian one, and a = c f_n^g.
// The proxy carries an angle theta_p about n: the one-dimensional friction cone. The limit curve
// (f_t / f_t,max)^2 + (tau / tau_max)^2 <= 1 couples it with the tangential force (Frisoli,
// Barbagli, Ruffaldi et al.).
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "contact/material.hpp"

namespace graspsim::contact {

/// The pressure over the contact patch, which sets gamma's shape factor.
enum class PatchPressure {
  uniform,  ///< gamma = (2/3) mu a
  hertz,    ///< gamma = (3 pi / 16) mu a
};

/// Torsional friction of a finger. torsional_stiffness = 0 or patch_coefficient = 0 disables it.
struct SoftFingerSettings {
  PatchPressure pressure = PatchPressure::uniform;  ///< the patch's pressure profile
  double patch_coefficient = 0.0;  ///< c in a = c f_n^g, metres per newton^g (g = 0: a = c metres)
  double patch_exponent = 0.0;     ///< g in [0, 1/3]; 1/3 is Hertz
  double torsional_stiffness_n_m_per_rad = 0.05;  ///< k_r of the torsional proxy spring
  double torsional_damping_n_m_s_per_rad = 0.0;   ///< on the object's twist rate relative to the finger
  /// Couple with the tangential force by the limit curve (Frisoli et al.):
  /// (f_t / f_t,max)^2 + (tau / tau_max)^2 <= 1, here by shrinking tau_max.
  bool limit_curve = false;
};

/// gamma (m) for a normal force f_n (N) and friction coefficient mu.
double torsion_gamma_m(const SoftFingerSettings& settings, double mu, double normal_force_n);

/// One step of the torsional proxy.
struct TorsionStep {
  double proxy_angle_rad;  ///< theta_p after the step
  double torque_n_m;       ///< k_r (theta_p - theta_rel): the spring's torque on the object about n
  bool slipping;           ///< theta_p had to move
};

/// theta_rel: the object's accumulated twist about n relative to the finger. Stuck while
/// k_r |theta_rel - theta_p| <= tau_max; otherwise theta_p moves to within tau_max / k_r of it.
TorsionStep torsion_step(double proxy_angle_rad, double relative_angle_rad, double max_torque_n_m,
                         double stiffness_n_m_per_rad);

/// The twist of the rotation q about the unit axis n (swing-twist decomposition), in (-pi, pi].
double twist_about(glm::dquat q, const glm::dvec3& n);

/// The contact as torsion_limit_n_m reads it.
struct TorsionContact {
  double normal_force_n = 0.0;
  bool torsion_slipping = false;  ///< the torsional proxy slides: gamma with mu_d
  bool slipping = false;          ///< the linear contact slides: its cone is mu_d's
  double cone_offset_m = 0.0;     ///< the proxy's distance from its frictionless goal
  double depth_m = 0.0;           ///< the device point's depth below the proxy's plane
};

/// tau_max of a contact pressed with normal_force_n: gamma f_n with mu_d while the torsion slips
/// (torsion_slipping), mu_s while it sticks. With the limit curve, shrunk by
/// sqrt(1 - (f_t / f_t,max)^2), where f_t / f_t,max = cone_offset_m / (mu depth_m) is the
/// linear contact's place in its own cone (mu_d while it slides, so a sliding contact holds no
/// torque).
double torsion_limit_n_m(const SoftFingerSettings& settings, const FrictionPair& friction, const TorsionContact& contact);

/// One tick of the torsional proxy and the torque it puts on the object about the normal.
struct TorsionTorque {
  double proxy_angle_rad;  ///< theta_p after the tick
  double torque_n_m;       ///< the torque on the object about the normal, damping included
  bool slipping;           ///< the torsional proxy slides
};

/// What one tick of the torsional proxy starts from, named (five numbers of one kind).
struct TorsionTwist {
  double proxy_angle_rad = 0.0;            ///< theta_p before the tick
  double relative_angle_rad = 0.0;         ///< theta_rel, the object's turn about the normal relative to the finger
  double twist_rate_rad_per_s = 0.0;       ///< d theta_rel / dt this tick
  double last_twist_rate_rad_per_s = 0.0;  ///< the same, the last tick
  double max_torque_n_m = 0.0;             ///< tau_max (torsion_limit_n_m)
};

/// torsion_step, plus the damping on the object's twist rate relative to the finger while it
/// sticks; friction bounds the whole torque by tau_max. Where that bound cuts the damping, the
/// proxy angle gives way by the torque cut, so that the damping stays passive through the clamp;
/// it counts as slipping only if the twist rate has not dropped in magnitude since the last tick
/// (last_twist_rate): a twist that the static limit is stopping stays stuck.
TorsionTorque torsion_torque(const SoftFingerSettings& settings, const TorsionTwist& twist);

}  // namespace graspsim::contact
