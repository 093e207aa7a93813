// Free fall against semi-implicit Euler's exact discrete solution; a constant spin against the
// closed-form rotation; F = m a; I^-1 tau.
#include <gtest/gtest.h>

#include "tests/sim/measured.hpp"
#include "tests/sim/sim_scenes.hpp"

namespace graspsim::sim {
namespace {

TEST(FreeBody, FreeFallMatchesDiscreteSemiImplicitEuler) {
  ModelBuilder builder;
  BodySettings s;
  s.shape = SphereSettings{0.1};
  s.pose.position_m = glm::dvec3(0.0, 0.0, 2.0);
  s.linear_velocity_m_per_s = glm::dvec3(0.3, 0.0, 1.5);
  const BodyId id = builder.add_body(s);
  const Model model = builder.build();
  State state = make_state(model);
  const double dt = model.settings.dt_s, g = -9.81;
  const int n = 1000;  // 1 s
  scenes::run(model, state, n);
  // v_k = v0 + k g dt; x_n = x0 + dt sum_{k=1..n} v_k = x0 + n dt v0 + g dt^2 n (n + 1) / 2
  const double z = 2.0 + n * dt * 1.5 + g * dt * dt * n * (n + 1) / 2.0;
  print_measured("free fall |z - z_discrete| m", std::abs(state.position_m[id].z - z));
  EXPECT_NEAR(state.position_m[id].z, z, 1e-12);
  EXPECT_NEAR(state.position_m[id].x, 0.3 * n * dt, 1e-12);
  EXPECT_NEAR(state.linear_velocity_m_per_s[id].z, 1.5 + n * g * dt, 1e-12);
  // the continuous answer differs by g dt t / 2 (about 5 mm): the test can tell them apart
  EXPECT_GT(std::abs(state.position_m[id].z - (2.0 + 1.5 + 0.5 * g)), 1e-3);
}

// Distance between two unit quaternions as rotations (q and -q are the same rotation).
double rotation_distance(const glm::dquat& a, const glm::dquat& b) {
  return std::min(glm::length(glm::dvec4(a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z)),
                  glm::length(glm::dvec4(a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z)));
}

TEST(FreeBody, ConstantSpinTurnsByTheClosedFormRotation) {
  WorldSettings world;
  world.gravity_m_per_s2 = glm::dvec3(0.0);
  ModelBuilder builder(world);
  BodySettings s;
  s.shape = BoxSettings{glm::dvec3(0.01, 0.02, 0.03)};  // three different moments
  s.pose.orientation = glm::angleAxis(0.7, glm::normalize(glm::dvec3(1.0, 2.0, 3.0)));
  // 161 rad/s about a skew axis: a 2 cm ball rolling at 3.2 m/s
  s.angular_velocity_rad_per_s = glm::dvec3(40.0, -100.0, 120.0);
  const BodyId id = builder.add_body(s);
  const Model model = builder.build();
  State state = make_state(model);
  const glm::dquat q0 = state.orientation[id];
  const glm::dvec3 w = state.angular_velocity_rad_per_s[id];
  const double dt = model.settings.dt_s;
  const int n = 1000;  // 1 s, 161 rad
  scenes::run(model, state, n);
  // without torque or gyroscopic term w stays; the rotation is then exactly exp(t w) q0
  ASSERT_EQ(state.angular_velocity_rad_per_s[id], w);
  const glm::dvec3 axis = glm::normalize(w);
  const glm::dquat exact = glm::angleAxis(n * dt * glm::length(w), axis) * q0;
  print_measured("constant spin |q - exp(t w) q0|", rotation_distance(state.orientation[id], exact));
  EXPECT_LT(rotation_distance(state.orientation[id], exact), 1e-12);
  // first order, q + (dt/2) (0, w) q renormalised turns 2 atan(|w| dt / 2) a step, (|w| dt)^3 / 12
  // short: 0.35 rad in this second. The test can tell the two apart.
  const glm::dquat first_order = glm::angleAxis(2.0 * n * std::atan(0.5 * dt * glm::length(w)), axis) * q0;
  EXPECT_GT(rotation_distance(first_order, exact), 0.1);
  // a slow spin (the series branch of sin(h) / h) is exact as well
  State slow = make_state(model);
  slow.angular_velocity_rad_per_s[id] = 1e-3 * w;
  scenes::run(model, slow, n);
  const glm::dquat slow_exact = glm::angleAxis(n * dt * glm::length(1e-3 * w), axis) * q0;
  print_measured("slow spin |q - exp(t w) q0|", rotation_distance(slow.orientation[id], slow_exact));
  EXPECT_LT(rotation_distance(slow.orientation[id], slow_exact), 1e-14);
}

TEST(FreeBody, ForceGivesAccelerationFOverM) {
  WorldSettings world;
  world.gravity_m_per_s2 = glm::dvec3(0.0);
  ModelBuilder builder(world);
  BodySettings s;
  s.shape = BoxSettings{glm::dvec3(0.1, 0.2, 0.3)};
  s.mass_kg = 2.5;
  const BodyId id = builder.add_body(s);
  const Model model = builder.build();
  State state = make_state(model);
  const glm::dvec3 force(1.0, -2.0, 0.5);
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(apply_force(model, state, id, force), WrenchStatus::applied);
    step(model, state);
  }
  const glm::dvec3 a = state.linear_velocity_m_per_s[id] / (100 * model.settings.dt_s);
  print_measured("F = m a: |a - F/m| m/s^2", glm::length(a - force / 2.5));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], force[k] / 2.5, 1e-12);
  EXPECT_NEAR(glm::length(state.angular_velocity_rad_per_s[id]), 0.0, 1e-15);  // through the centre
}

TEST(FreeBody, TorqueGivesAngularAccelerationInverseInertiaTau) {
  WorldSettings world;
  world.gravity_m_per_s2 = glm::dvec3(0.0);
  ModelBuilder builder(world);
  BodySettings s;
  const glm::dvec3 h(0.1, 0.2, 0.3);
  s.shape = BoxSettings{h};
  s.mass_kg = 3.0;
  // rotated, so the world inverse inertia is a full matrix
  s.pose.orientation = glm::angleAxis(0.7, glm::normalize(glm::dvec3(1.0, 2.0, 3.0)));
  const BodyId id = builder.add_body(s);
  const Model model = builder.build();
  State state = make_state(model);
  const glm::dvec3 tau(0.2, -0.1, 0.05);
  ASSERT_EQ(apply_torque(model, state, id, tau), WrenchStatus::applied);
  step(model, state);
  // closed form: I_body = m/3 diag(hy^2 + hz^2, ...), alpha = R I^-1 R^T tau
  const double m = 3.0;
  const glm::dvec3 inertia(m / 3 * (h.y * h.y + h.z * h.z), m / 3 * (h.x * h.x + h.z * h.z), m / 3 * (h.x * h.x + h.y * h.y));
  const glm::dquat q = s.pose.orientation;
  const glm::dvec3 alpha = q * ((glm::conjugate(q) * tau) / inertia);
  const glm::dvec3 w = state.angular_velocity_rad_per_s[id] / model.settings.dt_s;
  print_measured("torque: |alpha - I^-1 tau| / |alpha|", glm::length(w - alpha) / glm::length(alpha));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(w[k], alpha[k], 1e-9 * glm::length(alpha));
  // a force off the centre gives the same torque r x F
  State other = make_state(model);
  const glm::dvec3 r(0.0, 0.0, 0.1), f = glm::cross(glm::dvec3(0.0, 0.0, 10.0), tau) / 1.0;
  apply_force_at_point(model, other, id, f, other.position_m[id] + r);
  EXPECT_NEAR(glm::length(other.external_torque_n_m[id] - glm::cross(r, f)), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(other.external_force_n[id] - f), 0.0, 1e-15);
}

TEST(FreeBody, WrenchInputIsCheckedAndClearedAfterTheStep) {
  ModelBuilder builder;
  builder.add_body(scenes::ground());
  BodySettings s;
  const BodyId id = builder.add_body(s);
  const Model model = builder.build();
  State state = make_state(model);
  EXPECT_EQ(apply_force(model, state, 0, glm::dvec3(1.0)), WrenchStatus::ignored_static_body);
  EXPECT_EQ(apply_force(model, state, 7, glm::dvec3(1.0)), WrenchStatus::rejected_bad_body);
  EXPECT_EQ(apply_torque(model, state, id, glm::dvec3(NAN, 0.0, 0.0)), WrenchStatus::rejected_non_finite);
  EXPECT_EQ(apply_force_at_point(model, state, id, glm::dvec3(1.0), glm::dvec3(INFINITY)), WrenchStatus::rejected_non_finite);
  EXPECT_EQ(glm::length(state.external_torque_n_m[id]), 0.0);
  EXPECT_EQ(apply_force(model, state, id, glm::dvec3(1.0)), WrenchStatus::applied);
  step(model, state);
  EXPECT_EQ(glm::length(state.external_force_n[id]), 0.0);
}

}  // namespace
}  // namespace graspsim::sim
