// A body's response over the coming step, as integrate_velocities gives it (see mobility.hpp):
// v += dt (g + F / m), w += dt I^-1 tau, each then scaled by the step's implicit damping.
#include "sim/mobility.hpp"

#include "sim/math.hpp"

namespace graspsim::sim {

Mobility mobility(const Model& model, const State& state, BodyId body) {
  const Body& b = model.bodies[body];
  Mobility m;
  m.linear_m_per_s = m.free_linear_m_per_s = state.linear_velocity_m_per_s[body];
  m.angular_rad_per_s = m.free_angular_rad_per_s = state.angular_velocity_rad_per_s[body];
  if (b.motion != MotionType::dynamic) return m;
  const WorldSettings& ws = model.settings;
  const double dt = ws.dt_s;
  const double linear_keep = ws.linear_damping_per_s > 0.0 ? 1.0 / (1.0 + dt * ws.linear_damping_per_s) : 1.0;
  const double angular_keep = ws.angular_damping_per_s > 0.0 ? 1.0 / (1.0 + dt * ws.angular_damping_per_s) : 1.0;
  const glm::dmat3 inverse_inertia = rotate_diagonal(state.orientation[body], b.inverse_inertia_per_kg_m2);
  m.inverse_mass_per_kg = linear_keep * b.inverse_mass_per_kg;
  m.inverse_inertia_world = angular_keep * inverse_inertia;
  m.free_linear_m_per_s =
      linear_keep * (m.free_linear_m_per_s + dt * (ws.gravity_m_per_s2 + b.inverse_mass_per_kg * state.external_force_n[body]));
  m.free_angular_rad_per_s =
      angular_keep * (m.free_angular_rad_per_s + dt * (inverse_inertia * state.external_torque_n_m[body]));
  return m;
}

}  // namespace graspsim::sim
