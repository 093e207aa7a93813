#pragma once
// A soft constraint (internal header): the contact's push-out as an implicit spring-damper of
// natural frequency f and damping ratio zeta per unit effective mass, folded into the
// impulse update of a velocity row (Catto, "Soft constraints", GDC 2011; Box2D v3's
// b2MakeSoft). With omega = 2 pi f and sub-step h, integrating the spring implicitly gives
//   lambda += -mass_scale * m_eff * (v + bias_rate * C) - impulse_scale * lambda_accumulated,
//   bias_rate = omega / (2 zeta + h omega),  mass_scale = h omega (2 zeta + h omega) / (1 + h omega (2 zeta + h omega)),
//   impulse_scale = 1 / (1 + h omega (2 zeta + h omega)),
// stable for any stiffness and mass: the frequency sets how fast an error is taken back, in
// time, whatever the masses (a 10 g box under a 1 kg one is as stiff, in time, as the reverse).
#include <cmath>
#include <numbers>

namespace graspsim::sim {

struct Softness {
  double bias_rate = 0.0;      ///< 1/s: the push-out speed per metre of error
  double mass_scale = 1.0;     ///< of the row's effective mass
  double impulse_scale = 0.0;  ///< of the accumulated impulse, taken off each pass
};

/// The soft row of frequency `hertz` and damping ratio `zeta` over a sub-step h (s).
inline Softness make_soft(double hertz, double zeta, double h) {
  const double omega = 2.0 * std::numbers::pi * hertz;
  const double a1 = 2.0 * zeta + h * omega;
  const double a2 = h * omega * a1;
  const double a3 = 1.0 / (1.0 + a2);
  return {omega / a1, a2 * a3, a3};
}

}  // namespace graspsim::sim
