// Incline: stick below tan(angle) = mu, slide with a = g (sin - mu cos) above it; a sphere rolls
// without slipping with a = (5/7) g sin; a ball rolling on a plane turns by distance / radius.
#include <gtest/gtest.h>

#include "tests/sim/measured.hpp"
#include "tests/sim/sim_scenes.hpp"

namespace graspsim::sim {
namespace {

constexpr double g = 9.81;

struct Incline {
  Model model;
  BodyId body = 0;
  glm::dvec3 downhill{0.0};
};

// A half-space tilted by `angle` about x and a shape resting on it, centre `height` above it.
Incline make_incline(double angle, const ShapeSettings& shape, double height, double mu) {
  ModelBuilder builder;
  const glm::dquat tilt = glm::angleAxis(angle, glm::dvec3(1.0, 0.0, 0.0));
  Material material{mu, mu, 0.0};
  BodySettings plane = scenes::ground(material, tilt);
  builder.add_body(plane);
  BodySettings body;
  body.shape = shape;
  body.material = material;
  body.pose.orientation = tilt;
  body.pose.position_m = tilt * glm::dvec3(0.0, 0.0, height);
  Incline incline;
  incline.body = builder.add_body(body);
  incline.model = builder.build();
  incline.downhill = tilt * glm::dvec3(0.0, -1.0, 0.0);  // R_x(angle) tips +y upward
  return incline;
}

double downhill_speed(const Incline& in, const State& s) { return glm::dot(s.linear_velocity_m_per_s[in.body], in.downhill); }

TEST(Incline, BoxSticksWhenTanAngleIsBelowMu) {
  for (double mu : {0.2, 0.5, 0.8}) {
    SCOPED_TRACE(mu);
    const Incline in = make_incline(std::atan(mu - 0.011), BoxSettings{glm::dvec3(0.05, 0.05, 0.03)}, 0.03, mu);
    ASSERT_GT(glm::dot(in.downhill, glm::dvec3(0.0, 0.0, -1.0)), 0.0);
    State state = make_state(in.model);
    const glm::dvec3 start = state.position_m[in.body];
    scenes::run(in.model, state, 3000);
    print_measured("incline stick mu=" + std::to_string(mu) + " drift over 3 s m",
                   glm::length(state.position_m[in.body] - start));
    EXPECT_LT(glm::length(state.position_m[in.body] - start), 1e-5);
    EXPECT_LT(std::abs(downhill_speed(in, state)), 1e-6);
  }
}

TEST(Incline, BoxSlidesWithCoulombAccelerationWhenTanAngleIsAboveMu) {
  for (double mu : {0.2, 0.5, 0.8}) {
    SCOPED_TRACE(mu);
    const double angle = std::atan(mu + 0.011);
    const Incline in = make_incline(angle, BoxSettings{glm::dvec3(0.05, 0.05, 0.03)}, 0.03, mu);
    State state = make_state(in.model);
    scenes::run(in.model, state, 100);
    const double v0 = downhill_speed(in, state);
    scenes::run(in.model, state, 1000);
    const double a = (downhill_speed(in, state) - v0) / 1.0;
    const double expected = g * (std::sin(angle) - mu * std::cos(angle));
    print_measured("incline slide mu=" + std::to_string(mu) + " a / g(sin - mu cos) - 1", a / expected - 1.0);
    EXPECT_GT(a, 0.0);
    EXPECT_NEAR(a, expected, 0.01 * expected);
  }
}

TEST(Incline, DynamicFrictionIsUsedOnceSliding) {
  // mu_s holds it at rest; pushed into sliding, mu_d < tan(angle) keeps it sliding
  const double angle = 0.35;  // tan = 0.365
  ModelBuilder builder;
  const glm::dquat tilt = glm::angleAxis(angle, glm::dvec3(1.0, 0.0, 0.0));
  const Material material{0.5, 0.25, 0.0};
  BodySettings plane = scenes::ground(material, tilt);
  builder.add_body(plane);
  BodySettings box;
  box.shape = BoxSettings{glm::dvec3(0.05, 0.05, 0.03)};
  box.material = material;
  box.pose.orientation = tilt;
  box.pose.position_m = tilt * glm::dvec3(0.0, 0.0, 0.03);
  const BodyId id = builder.add_body(box);
  const Model model = builder.build();
  const glm::dvec3 downhill = tilt * glm::dvec3(0.0, -1.0, 0.0);
  State state = make_state(model);
  scenes::run(model, state, 500);
  EXPECT_LT(glm::length(state.linear_velocity_m_per_s[id]), 1e-6);
  state.linear_velocity_m_per_s[id] = 0.2 * downhill;  // a kick
  scenes::run(model, state, 100);
  const double v0 = glm::dot(state.linear_velocity_m_per_s[id], downhill);
  scenes::run(model, state, 500);
  const double a = (glm::dot(state.linear_velocity_m_per_s[id], downhill) - v0) / 0.5;
  const double expected = g * (std::sin(angle) - 0.25 * std::cos(angle));
  print_measured("incline mu_d slide a / g(sin - mu_d cos) - 1", a / expected - 1.0);
  EXPECT_NEAR(a, expected, 0.01 * expected);
}

TEST(Incline, SphereRollsWithoutSlipping) {
  const double angle = 0.35, r = 0.05;
  const Incline in = make_incline(angle, SphereSettings{r}, r, 1.0);
  State state = make_state(in.model);
  scenes::run(in.model, state, 50);
  const double v0 = downhill_speed(in, state);
  scenes::run(in.model, state, 1000);
  const double v1 = downhill_speed(in, state);
  const double a = (v1 - v0) / 1.0;
  const double expected = 5.0 / 7.0 * g * std::sin(angle);
  print_measured("rolling sphere a / (5/7 g sin) - 1", a / expected - 1.0);
  EXPECT_NEAR(a, expected, 0.02 * expected);
  // rolling: the contact point is at rest, v = w x r
  const glm::dvec3 n = glm::dvec3(0.0, -std::sin(angle), std::cos(angle));
  const glm::dvec3 contact_velocity = state.linear_velocity_m_per_s[in.body] +
                                      glm::cross(state.angular_velocity_rad_per_s[in.body], -r * n);
  EXPECT_LT(glm::length(contact_velocity), 1e-3 * v1);
}

TEST(Rolling, BallOnAPlaneTurnsByDistanceOverRadius) {
  // 163 rad/s: a first-order rotation would turn (w dt)^2 / 12 = 0.22 % less than v / r
  const double r = 0.02, v = 3.26;
  ModelBuilder builder;
  builder.add_body(scenes::ground());
  BodySettings ball;
  ball.shape = SphereSettings{r};
  ball.pose.position_m = glm::dvec3(0.0, 0.0, r);
  ball.linear_velocity_m_per_s = glm::dvec3(v, 0.0, 0.0);
  ball.angular_velocity_rad_per_s = glm::dvec3(0.0, v / r, 0.0);  // rolling: no slip at the contact
  const BodyId id = builder.add_body(ball);
  const Model model = builder.build();
  State state = make_state(model);
  const double x0 = state.position_m[id].x;
  double turned = 0.0;  // about y, summed step by step (it passes many turns)
  for (int i = 0; i < 500; ++i) {
    const glm::dquat before = state.orientation[id];
    step(model, state);
    glm::dquat d = state.orientation[id] * glm::conjugate(before);
    if (d.w < 0.0) d = -d;
    turned += 2.0 * std::atan2(d.y, d.w);
  }
  const double rolled = (state.position_m[id].x - x0) / r;
  print_measured("rolling ball angle / (distance / r) - 1", turned / rolled - 1.0);
  EXPECT_NEAR(turned / rolled, 1.0, 1e-4);
  EXPECT_NEAR(rolled, 0.5 * v / r, 1e-4 * 0.5 * v / r);  // and it keeps its speed
}

TEST(Incline, TallBoxTipsOnlyWhenItsCentreOfMassPassesTheEdge) {
  // with friction enough not to slide, a box of half width w and half height h tips over the
  // downhill edge iff tan(angle) > w / h
  const double w = 0.05, h = 0.15, tip = std::atan(w / h);
  for (double angle : {tip - 0.02, tip + 0.02}) {
    SCOPED_TRACE(angle);
    const Incline in = make_incline(angle, BoxSettings{glm::dvec3(w, w, h)}, h, 1.5);
    State state = make_state(in.model);
    const glm::dquat start = state.orientation[in.body];
    scenes::run(in.model, state, 1500);
    const glm::dquat d = glm::conjugate(start) * state.orientation[in.body];
    const double turned = 2.0 * std::atan2(glm::length(glm::dvec3(d.x, d.y, d.z)), std::abs(d.w));
    print_measured(std::string(angle < tip ? "below" : "above") + " tipping angle: rotation after 1.5 s rad", turned);
    if (angle < tip) EXPECT_LT(turned, 1e-4);
    else EXPECT_GT(turned, 0.3);
  }
}

TEST(PushedBox, HoldsBelowStaticFrictionAndSlidesWithFMinusMuDOverM) {
  // a haptic push through the centre of mass: F < mu_s m g holds; F > mu_s m g breaks it
  // loose and it slides against mu_d with a = (F - mu_d m g) / m
  const Material material{0.6, 0.4, 0.0};
  for (double ratio : {0.9, 1.2}) {
    SCOPED_TRACE(ratio);
    ModelBuilder builder;
    builder.add_body(scenes::ground(material));
    BodySettings box;
    box.shape = BoxSettings{glm::dvec3(0.05, 0.05, 0.02)};
    box.material = material;
    box.pose.position_m = glm::dvec3(0.0, 0.0, 0.02);
    const BodyId id = builder.add_body(box);
    const Model model = builder.build();
    State state = make_state(model);
    const double m = model.bodies[id].mass_kg;
    const double force = ratio * 0.6 * m * g;
    auto push = [&](int steps) {
      for (int i = 0; i < steps; ++i) {
        apply_force(model, state, id, glm::dvec3(force, 0.0, 0.0));
        step(model, state);
      }
    };
    push(100);
    const double x0 = state.position_m[id].x, v0 = state.linear_velocity_m_per_s[id].x;
    push(500);
    if (ratio < 1.0) {
      print_measured("pushed at 0.9 mu_s m g: drift over 0.5 s m", std::abs(state.position_m[id].x - x0));
      EXPECT_LT(std::abs(state.position_m[id].x - x0), 1e-6);
      EXPECT_NEAR(state.contact_force_n[id].x, -force, 1e-6 * force);  // friction balances the push
    } else {
      const double a = (state.linear_velocity_m_per_s[id].x - v0) / 0.5;
      const double expected = (force - 0.4 * m * g) / m;
      print_measured("pushed at 1.2 mu_s m g: a / ((F - mu_d m g) / m) - 1", a / expected - 1.0);
      EXPECT_NEAR(a, expected, 0.01 * expected);
    }
  }
}

TEST(Resistance, RollingFrictionDeceleratesARollingSphere) {
  // energy: d/dt (7/10 m v^2) = -(c m g) v / r, so a = -(5/7) c g / r
  const double r = 0.05, c = 2e-3;
  ModelBuilder builder;
  const Material material{1.0, 1.0, 0.0, c, 0.0};
  builder.add_body(scenes::ground(material));
  BodySettings ball;
  ball.shape = SphereSettings{r};
  ball.material = material;
  ball.pose.position_m = glm::dvec3(0.0, 0.0, r);
  ball.linear_velocity_m_per_s = glm::dvec3(1.0, 0.0, 0.0);
  ball.angular_velocity_rad_per_s = glm::dvec3(0.0, 1.0 / r, 0.0);  // rolling
  const BodyId id = builder.add_body(ball);
  const Model model = builder.build();
  State state = make_state(model);
  scenes::run(model, state, 10);
  const double v0 = state.linear_velocity_m_per_s[id].x;
  scenes::run(model, state, 500);
  const double a = (state.linear_velocity_m_per_s[id].x - v0) / 0.5;
  const double expected = -5.0 / 7.0 * c * g / r;
  print_measured("rolling resistance a / (-(5/7) c g / r) - 1", a / expected - 1.0);
  EXPECT_NEAR(a, expected, 0.02 * std::abs(expected));
}

TEST(Resistance, TorsionalFrictionSlowsASpinningBox) {
  // frictionless patch, so only the torsional row acts: alpha = -c m g / I_zz
  const double c = 5e-3, h = 0.05;
  ModelBuilder builder;
  const Material material{0.0, 0.0, 0.0, 0.0, c};
  builder.add_body(scenes::ground(material));
  BodySettings box;
  box.shape = BoxSettings{glm::dvec3(h)};
  box.material = material;
  box.pose.position_m = glm::dvec3(0.0, 0.0, h);
  box.angular_velocity_rad_per_s = glm::dvec3(0.0, 0.0, 5.0);
  const BodyId id = builder.add_body(box);
  const Model model = builder.build();
  State state = make_state(model);
  scenes::run(model, state, 10);
  const double w0 = state.angular_velocity_rad_per_s[id].z;
  scenes::run(model, state, 100);  // it stops after about 0.17 s
  const double alpha = (state.angular_velocity_rad_per_s[id].z - w0) / 0.1;
  const Body& b = model.bodies[id];
  const double expected = -c * b.mass_kg * g / b.principal_inertia_kg_m2.z;
  print_measured("torsional resistance alpha / (-c m g / I) - 1", alpha / expected - 1.0);
  EXPECT_NEAR(alpha, expected, 0.02 * std::abs(expected));
}

}  // namespace
}  // namespace graspsim::sim
