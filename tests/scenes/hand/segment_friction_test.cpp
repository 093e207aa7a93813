// Friction at a segment contact against closed forms: a body pressed on a still segment on a
// slope of angle theta sticks while tan(theta) < mu and slides with a = g (sin theta - mu cos theta)
// above it, the force never leaving the cone (and on it while sliding, where the unclamped
// deadbeat force would be larger); a 10 g body squeezed between two segments loses its motion
// and gains no energy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "scenes/hand/segment_friction.hpp"
#include "sim/sim.hpp"

namespace graspsim::scenes {
namespace {

constexpr double kG = 9.81;

// A sphere alone in a world whose gravity is tilted by theta from -z: the same as a slope of
// angle theta under a segment whose contact normal is -z (the segment below the body).
struct Slope {
  sim::Model world;
  sim::State state;
  sim::BodyId body = 0;
  double mass = 0.0;
};

Slope slope(double theta, double mass_kg) {
  sim::WorldSettings settings;
  settings.gravity_m_per_s2 = {kG * std::sin(theta), 0.0, -kG * std::cos(theta)};
  sim::ModelBuilder builder(settings);
  sim::BodySettings s;
  s.shape = sim::SphereSettings{0.02};
  s.mass_kg = mass_kg;
  const sim::BodyId id = builder.add_body(s);
  sim::Model world = builder.build();
  sim::State state = sim::make_state(world);
  return {std::move(world), std::move(state), id, mass_kg};
}

// One tick: the segment's contact at the body's start (through its centre of mass, so that the
// closed form has no turning), pushing m g cos(theta) along +z; returns the friction force.
glm::dvec3 tick(Slope& s, double mu, double theta, FrictionAnchors& anchors) {
  const double fn = s.mass * kG * std::cos(theta);
  const FrictionContact c{0, s.body, glm::dvec3(0.0), {0.0, 0.0, -1.0}, fn};
  glm::dvec3 friction(0.0);
  segment_friction(s.world, s.state, mu, std::span<const FrictionContact>(&c, 1), anchors, std::span<glm::dvec3>(&friction, 1));
  sim::apply_force_at_point(s.world, s.state, s.body, glm::dvec3(0.0, 0.0, fn) + friction, s.state.position_m[s.body]);
  sim::step(s.world, s.state);
  return friction;
}

TEST(SegmentFriction, HoldsOnASlopeBelowTheFrictionAngle) {
  const double mu = 0.6, theta = std::atan(0.9 * mu);  // tan(theta) = 0.54 < mu
  Slope s = slope(theta, 0.3);
  FrictionAnchors anchors;
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const glm::dvec3 f = tick(s, mu, theta, anchors);
    worst = std::max(worst, glm::length(f) / (mu * s.mass * kG * std::cos(theta)));
  }
  const double moved = glm::length(s.state.position_m[s.body]);
  std::printf("[ measured ] held 2 s at tan(theta) = 0.9 mu: moved %.3g m, |F_t| / (mu F_n) at most %.6f\n", moved, worst);
  // the deadbeat force balances gravity's pull from the first tick: no drift to round-off
  EXPECT_LT(moved, 1e-12);
  EXPECT_LT(worst, 1.0);
  // held by the force that balances the slope's pull, m g sin(theta)
  const glm::dvec3 f = tick(s, mu, theta, anchors);
  EXPECT_NEAR(glm::length(f), s.mass * kG * std::sin(theta), 1e-9);
}

TEST(SegmentFriction, SlidesAboveTheFrictionAngleWithTheForceOnTheCone) {
  const double mu = 0.6, theta = std::atan(1.2 * mu);  // tan(theta) = 0.72 > mu
  Slope s = slope(theta, 0.3);
  FrictionAnchors anchors;
  const double limit = mu * s.mass * kG * std::cos(theta);
  double worst = 0.0;
  int on_cone = 0;
  const int n = 1000;
  for (int k = 0; k < n; ++k) {
    const glm::dvec3 f = tick(s, mu, theta, anchors);
    worst = std::max(worst, glm::length(f) / limit);
    on_cone += std::abs(glm::length(f) - limit) < 1e-12 * limit ? 1 : 0;
  }
  // on the cone from the first tick (gravity's pull is in the deadbeat force): semi-implicit
  // Euler's x_n = a dt^2 n (n + 1) / 2
  const double dt = s.world.settings.dt_s, a = kG * (std::sin(theta) - mu * std::cos(theta));
  const double x = a * dt * dt * n * (n + 1) / 2.0;
  std::printf("[ measured ] slid 1 s at tan(theta) = 1.2 mu: x %.6f m, closed form %.6f m; |F_t| / (mu F_n) at most %.15f\n",
              s.state.position_m[s.body].x, x, worst);
  EXPECT_NEAR(s.state.position_m[s.body].x, x, 1e-9);
  EXPECT_LE(worst, 1.0 + 1e-12);  // the deadbeat force asks m g sin(theta) = 1.2 mu F_n: clamped
  EXPECT_EQ(on_cone, n);
}

TEST(SegmentFriction, ALightBodySqueezedBetweenTwoSegmentsStopsWithoutGainingEnergy) {
  // 10 g, squeezed with 0.5 N from either side along x (the friction holds 0.6 N, its weight is
  // 0.098 N), thrown along y and z and spun about y and z; the segments stay still
  sim::ModelBuilder builder;
  sim::BodySettings b;
  const double r = 0.015, m = 0.01, fn = 0.5, mu = 0.6;
  b.shape = sim::SphereSettings{r};
  b.mass_kg = m;
  b.linear_velocity_m_per_s = {0.0, 0.05, 0.2};
  b.angular_velocity_rad_per_s = {0.0, -2.0, 0.5};  // not about x: two points on the x axis cannot stop that
  const sim::BodyId id = builder.add_body(b);
  const sim::Model world = builder.build();
  sim::State state = sim::make_state(world);
  const double inertia = 0.4 * m * r * r;
  const auto energy = [&] {
    const glm::dvec3 v = state.linear_velocity_m_per_s[id], w = state.angular_velocity_rad_per_s[id];
    return 0.5 * m * glm::dot(v, v) + 0.5 * inertia * glm::dot(w, w) + m * kG * state.position_m[id].z;
  };
  const std::array<FrictionContact, 2> contacts = {{{0, id, {r, 0.0, 0.0}, {1.0, 0.0, 0.0}, fn}, {1, id, {-r, 0.0, 0.0}, {-1.0, 0.0, 0.0}, fn}}};
  FrictionAnchors anchors;
  std::array<glm::dvec3, 2> friction{};
  const double start = energy();
  double highest = start, worst_gain = 0.0, last = start, cone = 0.0;
  for (int k = 0; k < 1000; ++k) {
    segment_friction(world, state, mu, contacts, anchors, friction);
    for (std::size_t i = 0; i < 2; ++i) {
      cone = std::max(cone, glm::length(friction[i]) / (mu * fn));
      sim::apply_force_at_point(world, state, id, -fn * contacts[i].normal + friction[i], contacts[i].point_m);
    }
    sim::step(world, state);
    const double e = energy();
    highest = std::max(highest, e);
    worst_gain = std::max(worst_gain, e - last);
    last = e;
  }
  // the contacts stick: their points do not move (the ball may still swing about the line
  // through them, which two point contacts cannot resist; its energy is counted above)
  const double speed = std::max(glm::length(state.point_velocity(id, contacts[0].point_m)), glm::length(state.point_velocity(id, contacts[1].point_m)));
  std::printf("[ measured ] 10 g squeezed: energy %.3e J at the start, at most %.3e above it, largest gain a tick %.3e J, "
              "the contact points' final speed %.3e m/s, |F_t| / (mu F_n) at most %.6f\n",
              start, highest - start, worst_gain, speed, cone);
  // the sag the deadbeat anchor allows, one step's fall m g (g dt^2), bounds any rise
  const double dt = world.settings.dt_s, sag = m * kG * kG * dt * dt;
  EXPECT_LE(highest - start, sag);
  EXPECT_LE(worst_gain, sag);
  EXPECT_LT(speed, 1e-5);  // far under one step's fall speed, g dt = 1 cm/s
  EXPECT_LE(cone, 1.0 + 1e-12);
}

// A body held in the air mostly by another force already on it for the step (the proxies'
// reactions, here a constant external force carrying 0.8 of its weight) and touched by one
// segment whose cone holds 0.5 m g: the friction takes only the rest, 0.2 m g, inside its cone,
// and the body stays where it is, to round-off. Friction that saw gravity alone asked the segment
// for the whole weight, took its cone (0.5 m g) and threw the body up, then pulled it back by
// its anchor: 7.9 um off after 1 s (in the paper demo, on the cone every tick, a ring).
TEST(SegmentFriction, TakesOnlyWhatTheForcesAlreadyOnTheBodyLeave) {
  sim::ModelBuilder builder;
  sim::BodySettings b;
  const double m = 0.05, mu = 0.6, share = 0.8;
  b.shape = sim::SphereSettings{0.02};
  b.mass_kg = m;
  const sim::BodyId id = builder.add_body(b);
  const sim::Model world = builder.build();
  sim::State state = sim::make_state(world);
  const double fn = 0.5 * m * kG / mu;  // the cone holds half the weight
  // the segment pushing along +x, its contact taken at the centre of mass so that the closed form
  // has no turning (as on the slope above)
  const FrictionContact c{0, id, glm::dvec3(0.0), {-1.0, 0.0, 0.0}, fn};
  FrictionAnchors anchors;
  glm::dvec3 friction(0.0);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    // what the others put on the body for this step, then the segment's normal push balanced by
    // a push from the other side (a pinch), so the body is carried only by the segment's friction
    sim::apply_force_at_point(world, state, id, {-fn, 0.0, share * m * kG}, state.position_m[id]);
    segment_friction(world, state, mu, std::span<const FrictionContact>(&c, 1), anchors, std::span<glm::dvec3>(&friction, 1));
    worst = std::max(worst, std::abs(glm::length(friction) - (1.0 - share) * m * kG));
    sim::apply_force_at_point(world, state, id, -fn * c.normal + friction, c.point_m);
    sim::step(world, state);
  }
  std::printf("[ measured ] carried 0.8 m g by another force: moved %.3g m in 1 s, friction %.9f N (0.2 m g = %.9f N)\n",
              glm::length(state.position_m[id]), glm::length(friction), (1.0 - share) * m * kG);
  EXPECT_LT(glm::length(state.position_m[id]), 1e-12);
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(friction.z, (1.0 - share) * m * kG, 1e-12);
}

}  // namespace
}  // namespace graspsim::scenes
