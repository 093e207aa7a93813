// Semi-implicit (symplectic) Euler: v += dt a, then x += dt v with the new v; the orientation
// turns by the exact exponential map of w dt (the rotation a constant w makes in dt). The gyroscopic
// term w x (I w) is left out, as Box2D and Jolt do by default: explicit, it gains energy on
// tumbling bodies; without it a free body keeps its angular velocity.
#include <cmath>

#include "sim/math.hpp"
#include "sim/stages.hpp"

namespace graspsim::sim {

glm::dquat rotation_exp(const glm::dvec3& w, double dt) {
  // exp((dt / 2) (0, w)) = (cos(h), sin(h) w / |w|) with h = |w| dt / 2: the rotation by the
  // angle |w| dt about w, exactly (the first-order q + (dt / 2) (0, w) q, renormalised, turns
  // 2 atan(h), short by (|w| dt)^3 / 12 a step). sin(h) / |w| is written as (dt / 2) sin(h) / h,
  // by its series where h is small, so a slow spin loses no digits.
  const double speed = glm::length(w);
  const double h = 0.5 * dt * speed;
  const double h2 = h * h;
  // below 1e-3 the series' next term, h^6 / 5040, is under 2e-22
  const double sinc = h < 1e-3 ? 1.0 - h2 / 6.0 * (1.0 - h2 / 20.0) : std::sin(h) / h;
  const double k = 0.5 * dt * sinc;
  return {std::cos(h), k * w.x, k * w.y, k * w.z};
}

void integrate_velocities(const Model& model, State& s, double dt) {
  const WorldSettings& ws = model.settings;
  // damping as dv/dt = -c v, integrated implicitly (never reverses the velocity)
  const double linear_keep = 1.0 / (1.0 + dt * ws.linear_damping_per_s);
  const double angular_keep = 1.0 / (1.0 + dt * ws.angular_damping_per_s);
  for (std::size_t i = 0; i < model.body_count(); ++i) {
    const Body& b = model.bodies[i];
    if (b.motion != MotionType::dynamic) continue;  // kinematic bodies keep their velocity
    glm::dvec3& v = s.linear_velocity_m_per_s[i];
    glm::dvec3& w = s.angular_velocity_rad_per_s[i];
    v += dt * (ws.gravity_m_per_s2 + b.inverse_mass_per_kg * s.external_force_n[i]);
    w += dt * (s.scratch.inverse_inertia_world[i] * s.external_torque_n_m[i]);
    if (ws.linear_damping_per_s > 0.0) v *= linear_keep;
    if (ws.angular_damping_per_s > 0.0) w *= angular_keep;
  }
}

void integrate_positions(const Model& model, State& s, StepReport& report, double dt, bool last) {
  StepScratch& scratch = s.scratch;
  scratch.elapsed_s += dt;
  for (std::size_t i = 0; i < model.body_count(); ++i) {
    if (model.bodies[i].motion == MotionType::static_body) continue;
    if (s.kinematic_target_set[i]) {
      // within the step the rows see it move at its velocity (fixed speeds); its pose is the target's
      if (!last) continue;
      // the velocities reach the target; landing on it exactly keeps rounding out of the path
      s.position_m[i] = s.kinematic_target[i].position_m;
      s.orientation[i] = s.kinematic_target[i].orientation;
      s.kinematic_target_set[i] = 0;
      continue;
    }
    glm::dvec3& v = s.linear_velocity_m_per_s[i];
    glm::dvec3& w = s.angular_velocity_rad_per_s[i];
    if (!is_finite(v) || !is_finite(w)) {
      v = w = glm::dvec3(0.0);  // fail safe: stop the body rather than spread NaN
      record_stopped(report, static_cast<BodyId>(i), BodyFault::non_finite_velocity);
    }
    const glm::dvec3 move = v + scratch.pseudo_linear_m_per_s[i];
    const glm::dvec3 spin = w + scratch.pseudo_angular_rad_per_s[i];
    if (!is_finite(move) || !is_finite(spin)) continue;
    s.position_m[i] += dt * move;
    // renormalised so rounding cannot walk |q| away from 1 over a long run
    s.orientation[i] = glm::normalize(rotation_exp(spin, dt) * s.orientation[i]);
    scratch.moved_m[i] += dt * move;
    scratch.turned_rad[i] += dt * spin;
  }
}

}  // namespace graspsim::sim
