// The fingers' coupling against light, heavy and stiffly held bodies (issue 27): a sphere held in
// the air by N stuck fingers in a horizontal ring, with sim. The coupling (k, b) is solved with the
// body's response (contact/README.md, "Coupling"), so the grasp is steady whatever the mass, the
// inertia, the stiffness and the damping: no period-2 motion, forces steady to 1e-6 N, the
// closed-form slip threshold N mu F_n = m g within 1 %, no creep from 1 g to 10 kg.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

#include "contact/contact.hpp"
#include "sim/sim.hpp"
#include "helpers.hpp"

namespace graspsim::contact {
namespace {

constexpr double kG = 9.81, kMu = 0.8;

struct Spec {
  double mass_kg = 0.03;
  double radius_m = 0.03;
  int fingers = 3;
  double stiffness_n_per_m = 1000.0;
  double damping_ns_per_m = 8.0;
  double finger_radius_m = 0.008;
  double squeeze_n = 1.0;  // each finger's k * depth
};

// The squeeze at which N fingers just hold the weight: N mu F_n = m g.
double threshold_n(const Spec& s) { return s.mass_kg * kG / (s.fingers * kMu); }

// A sphere at the origin held by s.fingers fingers at equal angles in the horizontal plane; the
// surface has a vertex on every finger's axis (60 segments: 3, 4, 5 and 6 fingers), so the
// squeeze is felt exactly. Device points are fixed: the operator holds still.
struct RingGrasp {
  Spec spec;
  sim::Model sim_model;
  sim::State sim_state;
  std::unique_ptr<ContactModel> model;
  std::unique_ptr<ContactState> state;
  std::unique_ptr<SimContact> bridge;
  std::vector<glm::dvec3> devices;

  explicit RingGrasp(const Spec& s) : spec(s) {
    sim_model = test::ball_model(s.radius_m, s.mass_kg, kMu);
    sim_state = sim::make_state(sim_model);
    FingerSettings f;
    f.radius_m = s.finger_radius_m;
    f.stiffness_n_per_m = s.stiffness_n_per_m;
    f.damping_ns_per_m = s.damping_ns_per_m;
    f.soft.torsional_stiffness_n_m_per_rad = 0.0;
    ContactModelSettings settings =
        contact_settings_from_sim(sim_model, std::vector<FingerSettings>(static_cast<std::size_t>(s.fingers), f),
                                  {Material{kMu, kMu}});
    TriangleMesh fine = sphere_mesh(s.radius_m, 32, 60);
    for (glm::dvec3& v : fine.vertices_m) v = sim_model.body(0).shape_in_body.orientation * v;
    settings.meshes[0] = fine;
    settings.round_surfaces.clear();  // that mesh, not the exact sphere
    model = std::make_unique<ContactModel>(settings);
    state = std::make_unique<ContactState>(*model);
    bridge = std::make_unique<SimContact>(*model);
    const double depth = s.squeeze_n / s.stiffness_n_per_m;
    for (int i = 0; i < s.fingers; ++i) {
      const double a = 2.0 * std::numbers::pi * i / s.fingers;
      const glm::dvec3 axis(std::cos(a), std::sin(a), 0.0);
      devices.push_back(axis * (s.radius_m + s.finger_radius_m - depth));
      state->place_proxy(static_cast<std::size_t>(i), axis * (s.radius_m + s.finger_radius_m + 1.5e-10));
    }
  }

  // One tick; `support`: an upward force on the ball (the weight taken up gradually).
  void tick(double support_n = 0.0) {
    // as the session does: what else acts on the body first, then the fingers
    if (support_n != 0.0) sim::apply_force(sim_model, sim_state, 0, glm::dvec3(0.0, 0.0, support_n));
    ASSERT_EQ(bridge->update(sim_model, sim_state, devices, 1e-3, *state), ContactStatus::ok);
    ASSERT_EQ(bridge->apply(sim_model, sim_state), ContactStatus::ok);
    sim::step(sim_model, sim_state);
  }
  // The weight handed over from a support to the fingers over the first 0.5 s (quasi-static).
  void tick_loading(int i) { tick(spec.mass_kg * kG * std::max(0.0, 1.0 - i / 500.0)); }
  glm::dvec3 ball() const { return sim_state.position_m[0]; }
  const ProxyRecord& record(int f) const { return state->proxies[static_cast<std::size_t>(f)].record; }
};

// What a hold did from 1 s to 1.5 s: the largest change of any finger's force from one tick to
// the next, how far the ball moved, whether every finger stayed stuck.
struct Hold {
  double largest_force_step_n = 0.0;
  double creep_m = 0.0;
  double largest_force_n = 0.0;
  bool all_stuck = true;
  bool held = false;
};

Hold hold(const Spec& s, int ticks = 1500) {
  RingGrasp g(s);
  Hold h;
  std::vector<glm::dvec3> last(static_cast<std::size_t>(s.fingers));
  glm::dvec3 settled(0.0);
  const int from = ticks - 500;
  for (int i = 0; i < ticks; ++i) {
    g.tick_loading(i);
    if (i == from) settled = g.ball();
    for (int f = 0; f < s.fingers; ++f) {
      const ProxyRecord& r = g.record(f);
      if (i > from) {
        h.largest_force_step_n = std::max(h.largest_force_step_n, glm::length(r.force_n - last[static_cast<std::size_t>(f)]));
        h.all_stuck = h.all_stuck && r.in_contact && !r.slipping;
        h.largest_force_n = std::max(h.largest_force_n, glm::length(r.force_n));
      }
      last[static_cast<std::size_t>(f)] = r.force_n;
    }
    if (i > from) h.creep_m = std::max(h.creep_m, glm::length(g.ball() - settled));
  }
  h.held = g.ball().z > -0.005 && std::isfinite(g.ball().z);
  return h;
}

// Held, every finger stuck, and no finger's force changed by more than step_n from a tick to the
// next (no period-2 motion).
void expect_steady(const Hold& h, double step_n) {
  EXPECT_TRUE(h.held);
  EXPECT_TRUE(h.all_stuck);
  EXPECT_LT(h.largest_force_step_n, step_n);
}

// The regression pinch's geometry: two fingers on a sphere of radius 2 cm.
Spec regression_pinch(double mass_kg) {
  Spec s;
  s.mass_kg = mass_kg;
  s.radius_m = 0.02;
  s.fingers = 2;
  return s;
}

// N stuck fingers on a 30 g sphere of radius 3 cm (k 1000 N/m, b 8 N s/m each): its turning mode
// has 3 b dt / (I / R^2) = 2 for three fingers, the explicit coupling's limit, and beyond it for
// four and five. Held at twice the slip squeeze the grasp is steady: no period-2 motion.
class LightUnderStuckFingers : public ::testing::TestWithParam<int> {};

TEST_P(LightUnderStuckFingers, NoPeriodTwoMotionForcesSteadyToAMicronewton) {
  Spec s;
  s.fingers = GetParam();
  s.squeeze_n = 2.0 * threshold_n(s);
  const Hold h = hold(s);
  std::printf("%d fingers on 30 g: largest force step %.3e N, creep %.3e m, largest |F| %.4f N\n", s.fingers,
              h.largest_force_step_n, h.creep_m, h.largest_force_n);
  expect_steady(h, 1e-6);
  EXPECT_LT(h.creep_m, 1e-7);
}

// The squeeze factor at which the grasp turns from slipping out to holding (test::bisect_threshold
// over [0.8, 1.2], to 0.1 %).
double found_threshold(Spec s) {
  const double unit = threshold_n(s);
  return test::bisect_threshold([&](double factor) {
    s.squeeze_n = factor * unit;
    return hold(s).held;
  });
}

TEST_P(LightUnderStuckFingers, SlipThresholdWithinOnePercentOfClosedForm) {
  Spec s;
  s.fingers = GetParam();
  const double found = found_threshold(s);
  std::printf("%d fingers on 30 g: holds from %.4f x m g / (N mu)\n", s.fingers, found);
  EXPECT_NEAR(found, 1.0, 0.01);
}

INSTANTIATE_TEST_SUITE_P(ThreeToFive, LightUnderStuckFingers, ::testing::Values(3, 4, 5));

// The regression pinch (two fingers of radius 8 mm, k 1000 N/m, b 8 N s/m, on a 2 cm sphere,
// mu 0.8) from 1 g to 10 kg: 1.5 times the slip squeeze, at least 1 N; past 1 N the coupling is
// stiffened so that the fingers press 1 mm deep, and damped at least critically (b = sqrt(2 k m)
// per finger: 8 N s/m would leave a 10 kg ball ringing on its springs for seconds, as physics
// says). Held, steady, and without creep.
class PinchAnyMass : public ::testing::TestWithParam<double> {};

TEST_P(PinchAnyMass, HeldWithoutCreep) {
  Spec s = regression_pinch(GetParam());
  s.squeeze_n = std::max(1.0, 1.5 * threshold_n(s));
  s.stiffness_n_per_m = std::max(1000.0, s.squeeze_n / 1e-3);
  s.damping_ns_per_m = std::max(8.0, std::sqrt(2.0 * s.stiffness_n_per_m * s.mass_kg));
  const Hold h = hold(s, 2000);
  std::printf("pinch %.4f kg (k %.0f N/m, b %.1f N s/m): largest force step %.3e N, creep in 0.5 s %.3e m\n", s.mass_kg,
              s.stiffness_n_per_m, s.damping_ns_per_m, h.largest_force_step_n, h.creep_m);
  expect_steady(h, 1e-6 * std::max(1.0, s.squeeze_n));
  EXPECT_LT(h.creep_m, 1e-7);
}

INSTANTIATE_TEST_SUITE_P(OneGramToTenKilograms, PinchAnyMass,
                         ::testing::Values(0.001, 0.0027, 0.005, 0.05, 0.5, 10.0));

// A stiff coupling on an ordinary object: the regression pinch's 50 g ball held with k 1e5 N/m
// (1 N each, 10 um deep) and b 8 or 50 N s/m; explicitly, sqrt(2 k / m) dt = 2 threw it out.
class StiffCoupling : public ::testing::TestWithParam<double> {};

TEST_P(StiffCoupling, HoldsTheFiftyGramBall) {
  Spec s = regression_pinch(0.05);
  s.stiffness_n_per_m = 1e5;
  s.damping_ns_per_m = GetParam();
  s.squeeze_n = 1.0;
  const Hold h = hold(s);
  std::printf("k 1e5, b %.0f: largest force step %.3e N, creep %.3e m, largest |F| %.4f N\n", s.damping_ns_per_m,
              h.largest_force_step_n, h.creep_m, h.largest_force_n);
  expect_steady(h, 1e-6);
  EXPECT_LT(h.largest_force_n, 1.1);
}

INSTANTIATE_TEST_SUITE_P(DampingEightAndFifty, StiffCoupling, ::testing::Values(8.0, 50.0));

}  // namespace
}  // namespace graspsim::contact
