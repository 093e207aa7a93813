// A torque stepped on (not ramped) about the grasp axis of a held object, below the soft fingers'
// static limit sum(gamma f_n) (Barbagli et al. 2004): rigid Coulomb friction holds it without
// moving, so the compliant contact must hold it too, the object turning by the torsional springs'
// elastic twist and settling. With mu_d / mu_s = 0.875 < 0.9 a slip started by the transient can
// never stop, so the step at 0.9 tells a contact that slips on its own overshoot from one that
// holds. A cube and a sphere, each in the air between two fingers under gravity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "contact/contact.hpp"
#include "contact/soft_finger.hpp"
#include "sim/sim.hpp"
#include "helpers.hpp"
#include "sim_rig.hpp"

namespace graspsim::contact {
namespace {

constexpr double kMuS = 0.8, kMuD = 0.7;
constexpr double kSqueeze = 1.0;  // N per finger
constexpr double kPatch = 0.005;  // m
constexpr double kTorsionStiffness = 0.05;
constexpr double kStiffness = 1000.0, kFingerRadius = 0.008;

// sum(gamma f_n) of the two fingers with mu_s, gamma = (2/3) mu_s a
double static_limit_n_m() { return 2.0 * (2.0 / 3.0) * kMuS * kPatch * kSqueeze; }

// half_m: the sphere's radius or the cube's half edge; torsional damping as most scenes have it
// (0.0002 N m s/rad: a damping ratio of 0.16 on the cube, 0.22 on the sphere)
sim::BodySettings held_body(bool cube, double mass_kg, double half_m) {
  sim::BodySettings body;
  if (cube) {
    body.shape = sim::BoxSettings{glm::dvec3(half_m)};
  } else {
    body.shape = sim::SphereSettings{half_m};
  }
  body.mass_kg = mass_kg;
  body.material = {kMuS, kMuD, 0.0};
  return body;
}

FingerSettings soft_finger(double mass_kg) {
  FingerSettings f = test::finger(kFingerRadius, kStiffness, std::sqrt(2.0 * kStiffness * mass_kg));
  f.soft.patch_coefficient = kPatch;
  f.soft.torsional_stiffness_n_m_per_rad = kTorsionStiffness;
  f.soft.torsional_damping_n_m_s_per_rad = 0.0002;
  return f;
}

// 0.5 s to settle, then the torque stepped on for 2 s: the largest turn about the grasp axis
// from the step on, the turn at the end, and how much of it came in the last 0.5 s.
struct Turn {
  double largest_rad = 0.0, final_rad = 0.0, last_half_second_rad = 0.0;
};
Turn stepped_turn(bool cube, double fraction) {
  const double mass = cube ? 0.06 : 0.05, half = 0.02;
  test::SimRig h(held_body(cube, mass, half), {soft_finger(mass), soft_finger(mass)}, Material{kMuS, kMuD});
  const glm::dvec3 axis(1.0, 0.0, 0.0);
  const glm::dvec3 devices[2] = {axis * (half + kFingerRadius - kSqueeze / kStiffness),
                                 -axis * (half + kFingerRadius - kSqueeze / kStiffness)};
  h.state->place_proxy(0, axis * (half + kFingerRadius + 2e-5));
  h.state->place_proxy(1, -axis * (half + kFingerRadius + 2e-5));
  double angle = 0.0, at_two_s = 0.0;
  Turn t;
  for (int i = 0; i < 2500; ++i) {
    h.tick(devices, glm::dvec3(0.0), glm::dvec3(i >= 500 ? fraction * static_limit_n_m() : 0.0, 0, 0));
    if (i >= 500) angle += h.sim_state.angular_velocity_rad_per_s[0].x * 1e-3;
    if (i == 1999) at_two_s = angle;
    t.largest_rad = std::max(t.largest_rad, std::abs(angle));
  }
  t.final_rad = angle;
  t.last_half_second_rad = angle - at_two_s;
  test::print_state_hash(cube ? "torsion step, cube" : "torsion step, sphere", h.state->hash());
  return t;
}

// Held: the object comes to rest (it turned spinning 20 to 30 rad in these 2 s before the fix,
// when the clamp cut the damping near the limit and the spring's overshoot slipped into mu_d).
// The springs are underdamped (ratio 0.2), so the transient gives way a little beyond their
// elastic twist before the static limit stops it.
TEST(TorsionStep, NineTenthsOfTheStaticLimitSteppedOnIsHeldByCubeAndSphere) {
  for (const bool cube : {true, false}) {
    const Turn t = stepped_turn(cube, 0.9);
    const double elastic = 0.9 * static_limit_n_m() / (2.0 * kTorsionStiffness);
    std::printf("%s, step at 0.9: turns %.5f rad at most, %.5f rad at the end, %.2e rad in the last 0.5 s "
                "(elastic %.5f)\n",
                cube ? "cube" : "sphere", t.largest_rad, t.final_rad, t.last_half_second_rad, elastic);
    EXPECT_LT(std::abs(t.last_half_second_rad), 1e-5) << (cube ? "cube" : "sphere");
    EXPECT_GT(t.final_rad, elastic) << (cube ? "cube" : "sphere");
    EXPECT_LT(t.largest_rad, 5.0 * elastic) << (cube ? "cube" : "sphere");
  }
}

// Where tau_max cuts the damped torque, the torsional proxy gives way by the cut: the spring is
// left holding tau_max less the damper's share, and the torque passed is tau_max. A twist whose
// rate is falling stays stuck; one that is not slips.
TEST(TorsionStep, WhereTheLimitCutsTheDampingTheProxyGivesWayByTheCut) {
  SoftFingerSettings s;
  s.torsional_stiffness_n_m_per_rad = 0.1;
  s.torsional_damping_n_m_s_per_rad = 0.01;
  // the proxy at 0, the object turned by `relative`, against a limit of 0.002
  const auto twist = [](double relative, double rate, double last_rate) {
    return TorsionTwist{.proxy_angle_rad = 0.0,
                        .relative_angle_rad = relative,
                        .twist_rate_rad_per_s = rate,
                        .last_twist_rate_rad_per_s = last_rate,
                        .max_torque_n_m = 0.002};
  };
  // spring k_r (0 - 0.015) = -0.0015, damping -0.01 * 0.1 = -0.001: -0.0025 against a limit of 0.002
  const TorsionTorque stopping = torsion_torque(s, twist(0.015, 0.1, 0.2));
  EXPECT_DOUBLE_EQ(stopping.torque_n_m, -0.002);
  EXPECT_NEAR(stopping.proxy_angle_rad, 0.005, 1e-15);
  EXPECT_NEAR(0.1 * (stopping.proxy_angle_rad - 0.015) - 0.001, -0.002, 1e-15);
  EXPECT_FALSE(stopping.slipping);
  EXPECT_TRUE(torsion_torque(s, twist(0.015, 0.1, 0.05)).slipping);
  EXPECT_TRUE(torsion_torque(s, twist(0.015, 0.1, 0.1)).slipping);
  // within the limit nothing gives way
  const TorsionTorque held = torsion_torque(s, twist(0.005, 0.1, 0.05));
  EXPECT_NEAR(held.torque_n_m, -0.0005 - 0.001, 1e-18);
  EXPECT_EQ(held.proxy_angle_rad, 0.0);
  EXPECT_FALSE(held.slipping);
}

TEST(TorsionStep, ATenthAboveTheStaticLimitSpinsBoth) {
  for (const bool cube : {true, false}) {
    const Turn t = stepped_turn(cube, 1.1);
    EXPECT_GT(t.final_rad, 1.0) << (cube ? "cube" : "sphere");
  }
}

}  // namespace
}  // namespace graspsim::contact
